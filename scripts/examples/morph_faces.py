"""Morphs between two photographs (thesis §5.1–5.3, figures 5.1–5.3): Chelsea the cat into the
face of astronaut Eileen Collins, by one Morph Images call with seven corresponding points
(eyes, nose, mouth, cheeks, forehead). A thin-plate spline (TPS) or Beier–Neely feature
lines (FEATURE) carry the mesh grid from the cat's features to the astronaut's while the two
pictures cross-fade, drawn in the style asked for.

    blender -b --factory-startup --python scripts/examples/morph_faces.py -- --out DIR \\
        [--deformer TPS|FEATURE] [--style SKETCHY|MOSAIC|HALFTONE|BRUSH|DOTS|...] [--overlay yes|no]

The photographs are scikit-image's sample data as Debian's python3-skimage ships it:
chelsea.png (CC0, Stefan van der Walt) and astronaut.png (NASA, public domain), the latter
cropped here to the face, in the cat picture's 3 : 2 shape (a morph lays B over A's rectangle).
"""
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import example_kit as kit  # noqa: E402

DATA = "/usr/lib/python3/dist-packages/skimage/data"
FACE_BOX = (135, 55, 315, 175)  # the astronaut's face in astronaut.png: left, top, right, bottom (pixels)
# Corresponding points, in pixels from the top-left corner of each picture as one reads them
# off an image viewer (converted to Blender's bottom-left origin below): left eye, right eye,
# nose, mouth, left cheek, right cheek, forehead. (No chin: both chins lie on the bottom edge,
# beside the border pin there, and two close handles moving apart make a thin-plate spline
# overshoot into a spike.)
CAT = [(170, 115), (318, 135), (262, 240), (258, 268), (60, 210), (400, 200), (245, 40)]
ASTRONAUT = [(202.5, 101), (246, 104), (224, 127.5), (224, 145), (184, 125), (270, 125), (224, 75)]
# FEATURE: the lines between those points that carry the warp (indices into the lists above);
# the border pins Morph Images adds (points 7 … 14, around the picture) are joined in a ring.
FEATURE_LINES = [(0, 1), (2, 3), (4, 5), (6, 2)] + [(7 + i, 7 + (i + 1) % 8) for i in range(8)]

# The cat held, the morph, the astronaut held. Linear timing: the thesis's Ease In-Out
# ({(1,0),(0,1)}) is so steep in the middle that the morph would read as a quick switch.
FRAMES, MORPH_START, MORPH_END = 48, 9, 40


def astronaut_face():
    """The face cropped out of astronaut.png as a packed image."""
    full = kit.load_image(os.path.join(DATA, "astronaut.png"))
    w, h = full.size
    px = np.empty(w * h * 4, np.float32)
    full.pixels.foreach_get(px)
    rows = px.reshape(h, w, 4)[::-1]  # row 0 at the top, as the box is given
    left, top, right, bottom = FACE_BOX
    face = kit.image_from_array("AstronautFace", rows[top:bottom, left:right])
    face.colorspace_settings.name = full.colorspace_settings.name
    bpy.data.images.remove(full)
    return face


def bottom_left(points, height):
    return [{"name": "", "co": (x, height - y)} for x, y in points]


def build(deformer="TPS", style="SKETCHY", overlay=False):
    scene = kit.new_scene(frame_end=FRAMES)
    cat = kit.load_image(os.path.join(DATA, "chelsea.png"))
    face = astronaut_face()
    bpy.context.scene.cursor.location = (0.0, 0.0, 0.0)
    result = bpy.ops.livecanvas.morph_images(
        image_a=cat.name, image_b=face.name, points_a=bottom_left(CAT, cat.size[1]),
        points_b=bottom_left([(x - FACE_BOX[0], y - FACE_BOX[1]) for x, y in ASTRONAUT], face.size[1]),
        frame_start=MORPH_START, frame_end=MORPH_END, deformer=deformer, timing="LINEAR", columns=48, size=13.0)
    assert result == {"FINISHED"}, result
    region = bpy.context.active_object
    s = region.livecanvas
    if deformer == "FEATURE":
        s.feature_a, s.feature_b, s.feature_p = 0.5, 1.5, 0.5
        for start, end in FEATURE_LINES:
            line = s.feature_lines.add()
            line.start, line.end = start, end
    s.style = style
    s.show_mesh_overlay = overlay  # figs. 5.1a and 5.3a: the deformed grid, the handles in red
    stroke = s.stroke
    counts = {"SKETCHY": 9000, "BRUSH": 7000, "HALFTONE": 6000, "SAND": 12000, "DOTS": 8000, "STIPPLE": 6000}
    if style in counts:
        kit.particles(region, counts[style], seed=7)
    if style == "SKETCHY":
        stroke.length, stroke.width, stroke.follow_reference = 0.35, 0.03, True
    elif style == "BRUSH":
        stroke.brush, stroke.size, stroke.aspect, stroke.follow_reference = "FLAT", 0.3, 2.2, True
    elif style == "DOTS":
        s.dot_size, s.dot_size_jitter = 0.05, 0.2
    elif style == "HALFTONE":
        stroke.dot_size, stroke.threshold = 0.16, 0.0
    elif style == "MOSAIC":
        stroke.tile_size, stroke.plan_resolution = 0.16, 512
    return region


if __name__ == "__main__":
    args = kit.options(extra={"--deformer": "TPS", "--style": "SKETCHY", "--overlay": "no"})
    build(args.deformer, args.style, args.overlay == "yes")
    kit.finish("morph_faces", args)

"""The Cheshire cat of thesis figure 4.4, in any style: a striped cat made of regions — head,
ears, body, tail, eyes, nose, a grinning mouth and teeth — whose mouth is a Region Boolean
difference of two ellipses and whose teeth are the intersection of that mouth with a sawtooth
(the thesis's binary region operations). The tail swishes (two ARAP handles, cycled), the grin
widens, and the cat fades away from the tail up until only its grin and eyes are left.

    blender -b --factory-startup --python scripts/examples/cheshire_cat.py -- --out DIR \\
        [--style MESH|SKETCHY|BRUSH|MOSAIC|SAND|PAINTERLY|...]
"""
import math
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import example_kit as kit  # noqa: E402

FRAMES = 48
FADE = (22, 42)  # frames over which the cat vanishes, leaving the grin


def stripes_image(size=256):
    """The Cheshire coat: pink and purple stripes that curve round the cat, over the whole cat's box."""
    y, x = (np.mgrid[0:size, 0:size] + 0.5) / size
    phase = (x * 7.0 + 0.6 * np.sin(y * 5.0)) % 1.0
    pink, purple = np.array([0.93, 0.52, 0.72]), np.array([0.45, 0.20, 0.52])
    stripe = np.clip((np.abs(phase - 0.5) - 0.18) * 8.0, 0, 1)[..., None]
    rgb = pink * stripe + purple * (1 - stripe)
    return kit.image_from_array("CheshireStripes", np.concatenate([rgb, np.ones((size, size, 1))], axis=2))


def sawtooth(x0, x1, y_top, y_tip, teeth):
    """A band from y_top down to a row of points at y_tip: intersected with the mouth, the teeth."""
    xs = np.linspace(x0, x1, 2 * teeth + 1)
    bottom = [(x, y_tip if i % 2 else y_top - 0.05) for i, x in enumerate(xs)]
    return np.array(bottom + [(x1, y_top + 1.0), (x0, y_top + 1.0)])


def triangle(a, b, c):
    return np.array([a, b, c], float)


def colour(obj, rgba):
    """A solid-colour reference (the colour strokes take) and the same colour for MESH."""
    kit.select_only(obj)
    assert bpy.ops.livecanvas.reference_add(kind="COLOR") == {"FINISHED"}
    obj.livecanvas.references[-1].color = rgba
    obj.livecanvas.color = rgba


def build(style="SKETCHY"):
    scene = kit.new_scene(frame_end=FRAMES, ortho_scale=14.0, paper=(0.95, 0.93, 0.88))
    scene.camera.location.x = 1.4  # the cat and its tail centred
    cat = {}
    cat["Body"] = kit.region("Body", kit.ellipse(0.0, -2.3, 2.6, 1.5, n=80), vertex_budget=600, seed=1)
    cat["Head"] = kit.region("Head", kit.ellipse(0.0, 0.9, 2.3, 1.9, n=96), vertex_budget=800, seed=2, z=0.1)
    cat["EarLeft"] = kit.region("EarLeft", triangle((-2.1, 1.6), (-1.7, 3.7), (-0.6, 2.6)), vertex_budget=150, seed=3)
    cat["EarRight"] = kit.region("EarRight", triangle((2.1, 1.6), (1.7, 3.7), (0.6, 2.6)), vertex_budget=150, seed=4)
    t = np.linspace(0, 1, 30)
    spine = np.stack([2.2 + 3.0 * t, -2.8 + 2.2 * np.sin(t * 2.2)], axis=1)
    width = 0.32 * (1 - t) + 0.12 * t
    normal = np.gradient(spine, axis=0)[:, ::-1] * [-1, 1]
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    cat["Tail"] = kit.region("Tail", np.vstack([spine + normal * width[:, None], (spine - normal * width[:, None])[::-1]]),
                             vertex_budget=300, seed=5)
    for name, x in (("EyeLeft", -0.85), ("EyeRight", 0.85)):
        cat[name] = kit.region(name, kit.ellipse(x, 1.35, 0.5, 0.38), vertex_budget=120, seed=6)
        cat[name + "Pupil"] = kit.region(name + "Pupil", kit.ellipse(x, 1.35, 0.1, 0.33), vertex_budget=60, seed=7)
    cat["Nose"] = kit.region("Nose", triangle((-0.25, 0.75), (0.25, 0.75), (0.0, 0.45)), vertex_budget=60, seed=8)
    # The grin: a crescent, an ellipse minus the same ellipse raised (Region Boolean DIFFERENCE),
    # and the teeth: the crescent intersected with a sawtooth band (INTERSECTION).
    cat["Mouth"] = kit.boolean_region("Mouth", kit.ellipse(0.0, 0.25, 1.6, 0.85), kit.ellipse(0.0, 0.75, 1.8, 0.8),
                                      "DIFFERENCE", vertex_budget=400, seed=9)
    band = kit.outline("TeethBand", sawtooth(-1.7, 1.7, 0.0, -0.45, 9))
    kit.select_only(cat["Mouth"], band)
    result = bpy.ops.livecanvas.region_boolean(operation="INTERSECTION", method="BUDGET", vertex_budget=400, seed=10)
    assert result == {"FINISHED"}, result
    cat["Teeth"] = bpy.context.active_object
    cat["Teeth"].name = "Teeth"
    cat["Teeth"].livecanvas.particle_passes.clear()
    band.hide_render = band.hide_viewport = True

    order = {"Tail": -2, "EarLeft": -1, "EarRight": -1, "Body": 0, "Head": 1, "EyeLeft": 2, "EyeRight": 2,
             "EyeLeftPupil": 3, "EyeRightPupil": 3, "Nose": 2, "Mouth": 2, "Teeth": 3}
    head = cat["Head"]
    for name, part in cat.items():
        part.livecanvas.order_offset = order[name]
        part.livecanvas.hide_behind = name not in ("Tail", "EarLeft", "EarRight")  # cut-outs: no coat through the eyes
        if name not in ("Head", "Body", "Tail"):
            kit.parent(part, head)

    # The coat: one striped picture over head, ears, body and tail.
    kit.select_only(head, cat["Body"], cat["EarLeft"], cat["EarRight"], cat["Tail"])
    assert bpy.ops.livecanvas.reference_add(kind="IMAGE", image=stripes_image().name, projection="SHARED",
                                            alignment="STRETCH") == {"FINISHED"}
    for name in ("Head", "Body", "EarLeft", "EarRight", "Tail"):
        cat[name].livecanvas.color = (0.8, 0.4, 0.65, 1.0)
    for name in ("EyeLeft", "EyeRight"):
        colour(cat[name], (0.75, 0.85, 0.15, 1.0))
    for name in ("EyeLeftPupil", "EyeRightPupil", "Nose"):
        colour(cat[name], (0.08, 0.05, 0.08, 1.0))
    colour(cat["Mouth"], (0.35, 0.05, 0.12, 1.0))
    colour(cat["Teeth"], (0.98, 0.97, 0.92, 1.0))

    # The tail swishes on two handles, cycled; the grin widens.
    tail = cat["Tail"]
    tail.livecanvas.deformer, tail.livecanvas.fold_free = "ARAP", True
    kit.add_handle(tail, lambda p: np.hypot(p[:, 0] - 2.2, p[:, 1] + 2.8) < 0.5)
    tip = kit.add_handle(tail, lambda p: np.hypot(p[:, 0] - 5.2, p[:, 1] - 2.2 * math.sin(2.2) + 2.8) < 0.35)
    y0 = tip.location.y
    kit.key_cycle(tip, "location", [y0, y0 - 0.9, y0], [1, 13, 25], index=1)
    kit.key_cycle(tip, "rotation_euler", [0.0, -0.5, 0.0], [1, 13, 25], index=2)
    for part in (cat["Mouth"], cat["Teeth"]):
        for frame, sx in ((1, 1.0), (20, 1.25), (FRAMES, 1.25)):
            part.scale.x = sx
            part.keyframe_insert("scale", index=0, frame=frame)
        part.scale.x = 1.0

    # The vanishing: the coat and its parts fade (stroke opacity; colour alpha for MESH), the
    # tail first, the head last; eyes, nose and grin stay.
    for i, name in enumerate(("Tail", "Body", "EarLeft", "EarRight", "Head")):
        part = cat[name]
        start = FADE[0] + 3 * i
        for frame, alpha in ((start, 1.0), (min(start + 12, FADE[1]), 0.0)):
            part.livecanvas.stroke.opacity = alpha
            part.keyframe_insert("livecanvas.stroke.opacity", frame=frame)
            part.livecanvas.color[3] = alpha
            part.keyframe_insert("livecanvas.color", index=3, frame=frame)

    counts = {"Head": 3000, "Body": 2500, "Tail": 500, "EarLeft": 250, "EarRight": 250, "EyeLeft": 150,
              "EyeRight": 150, "EyeLeftPupil": 40, "EyeRightPupil": 40, "Nose": 40, "Mouth": 300, "Teeth": 200}
    for i, (name, part) in enumerate(cat.items()):
        s = part.livecanvas
        s.style = style
        if style not in ("MESH", "MOSAIC", "PAINTERLY"):
            kit.particles(part, counts[name] * (3 if style == "SAND" else 1), seed=20 + i)
        if style == "SKETCHY":
            s.stroke.length, s.stroke.width = 0.3, 0.025
        elif style == "BRUSH":
            s.stroke.size, s.stroke.aspect, s.stroke.follow_reference = 0.16, 1.8, True
        elif style == "SAND":
            s.stroke.size, s.stroke.threshold = 0.09, 0.5
        elif style == "MOSAIC":
            s.stroke.tile_size = 0.09 if name in ("Head", "Body", "Tail") else 0.05
        elif style == "PAINTERLY":
            s.stroke.brush_radii = (0.3, 0.14, 0.06)
        elif style == "MESH":
            s.line_width = 1.0
    return cat


if __name__ == "__main__":
    args = kit.options(extra={"--style": "SKETCHY"})
    build(args.style)
    kit.finish("cheshire_cat", args)

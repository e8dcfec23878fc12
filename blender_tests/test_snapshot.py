"""One frame, one path: an F12 render and the pure pipeline's render of the snapshot that render
saved (LIVECANVAS_SAVE_SNAPSHOT) are the same bytes, in every style, with a deformation, a
reference image and paper grain."""
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import character  # noqa: E402
import harness  # noqa: E402

STYLES = ("FACES", "MESH", "DOTS", "SKETCHY", "BRUSH", "MOSAIC", "HALFTONE", "SAND", "PAINTERLY", "STIPPLE",
          "CONTOUR")


def render_with_snapshot(name):
    folder = os.path.join(harness.tmp_dir(), name)
    os.environ["LIVECANVAS_SAVE_SNAPSHOT"] = folder
    try:
        pixels = harness.render_exr(os.path.join(folder, "frame.exr"))
    finally:
        del os.environ["LIVECANVAS_SAVE_SNAPSHOT"]
    return pixels, os.path.join(folder, f"frame_{bpy.context.scene.frame_current:04d}.npz")


def posed(style):
    obj, tail = character.build(style)
    scene = bpy.context.scene
    scene.livecanvas.paper_texture = "GRAIN"
    scene.livecanvas.paper_strength = 0.4
    tail.location.y += 0.4
    tail.rotation_euler.z = 0.3
    return obj


def test_the_pure_render_of_a_saved_snapshot_is_the_blender_render_in_every_style():
    from livecanvas.frame import cache, render, snapshot_file

    for style in STYLES:
        harness.fresh_scene()
        posed(style)
        rendered, path = render_with_snapshot(style.lower())
        snapshot = snapshot_file.load(path)
        assert snapshot.objects and snapshot.objects[0].deformation is not None
        cache.clear_all()  # nothing kept from the render: the snapshot alone makes the frame
        again = render.render_pixels(snapshot)
        assert again.shape == rendered.shape, style
        assert np.array_equal(again, rendered), (
            f"{style}: the snapshot's render differs from Blender's in {int((again != rendered).any(axis=2).sum())} "
            "pixels")


def test_a_snapshot_keeps_what_the_frame_reads():
    from livecanvas.frame import snapshot_file

    obj = posed("BRUSH")
    _, path = render_with_snapshot("brush_contents")
    snapshot = snapshot_file.load(path)
    (item,) = snapshot.objects
    assert item.name == obj.name and item.settings.style == "BRUSH"
    assert item.settings.references[0].image == "FishPicture"
    assert snapshot.images["FishPicture"].pixels.shape == (256, 256, 4)
    assert len(item.deformation.handle_sets) == 2 and item.deformation.affines.shape == (2, 2, 3)
    assert snapshot.paper.paper_texture == "GRAIN" and (snapshot.width, snapshot.height) == character.SIZE


harness.run(globals())

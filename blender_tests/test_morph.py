"""Morphing in one operator (issue 14 §1): morph_images builds the thesis's morph workflow."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402
import numpy as np  # noqa: E402
import harness  # noqa: E402
from harness import expect_error  # noqa: E402

W, H = 64, 48


def square_image(name, x0, y0, side=16):
    """A bright square on a dark background, row 0 at the bottom."""
    rgba = np.zeros((H, W, 4), dtype=np.float32)
    rgba[:, :, :3], rgba[:, :, 3] = 0.05, 1.0
    rgba[y0:y0 + side, x0:x0 + side, :3] = (0.9, 0.8, 0.2)
    image = bpy.data.images.new(name, W, H, float_buffer=True)
    image.pixels.foreach_set(rgba.ravel())
    return image, rgba


def corners(x0, y0, side=16):
    return [{"name": "", "co": c} for c in ((x0, y0), (x0 + side, y0), (x0 + side, y0 + side), (x0, y0 + side))]


def morph(**kwargs):
    arguments = dict(image_a="A", image_b="B", points_a=corners(12, 16), points_b=corners(36, 16),
                     frame_start=1, frame_end=11)
    arguments.update(kwargs)
    return bpy.ops.livecanvas.morph_images(**arguments)


def test_points_picked_on_the_scene_make_the_same_morph():
    # The interactive path: the Image Editor's Pick Points stores the clicks on the scene's morph
    # setup; Morph Images there runs morph_images with them and the panel's settings.
    square_image("A", 12, 16)
    square_image("B", 36, 16)
    setup = bpy.context.scene.livecanvas.morph
    setup.image_a, setup.image_b = bpy.data.images["A"], bpy.data.images["B"]
    setup.frame_start, setup.frame_end, setup.deformer = 1, 11, "TPS"
    for p in corners(12, 16):
        setup.points_a.add().co = p["co"]
    for p in corners(36, 16)[:3]:
        setup.points_b.add().co = p["co"]
    before = set(bpy.data.objects)
    expect_error("image A has 4 points and image B 3", bpy.ops.livecanvas.morph_points_run)
    assert set(bpy.data.objects) == before  # nothing made
    setup.points_b.add().co = corners(36, 16)[3]["co"]
    assert bpy.ops.livecanvas.morph_points_run() == {"FINISHED"}
    picked = bpy.context.active_object
    assert len(picked.livecanvas.handles) == 4 + 8 and picked.livecanvas.deformer == "TPS"
    poses = {}
    for frame in (1, 6, 11):
        bpy.context.scene.frame_set(frame)
        poses[frame] = harness.positions(picked)
    assert not np.allclose(poses[1], poses[11])  # it morphs
    # The same as calling morph_images with those points.
    harness.fresh_scene()
    square_image("A", 12, 16)
    square_image("B", 36, 16)
    assert morph() == {"FINISHED"}
    called = bpy.context.active_object
    for frame, pose in poses.items():
        bpy.context.scene.frame_set(frame)
        assert np.allclose(harness.positions(called), pose, atol=1e-6), frame


def correlation(a, b):
    a, b = a[:, :, :3].ravel() - a[:, :, :3].mean(), b[:, :, :3].ravel() - b[:, :, :3].mean()
    return float(a @ b / np.sqrt((a @ a) * (b @ b)))


def test_a_morph_starts_on_image_a_and_ends_on_image_b():
    _, pixels_a = square_image("A", 12, 16)
    _, pixels_b = square_image("B", 36, 16)
    assert morph() == {"FINISHED"}
    region = bpy.context.active_object
    s = region.livecanvas
    assert len(s.handles) == 4 + 8 and s.deformer == "TPS"  # the four points and the pinned border
    assert [r.image.name for r in s.references] == ["A", "B"]
    # Drawn in dots coloured by the references, dense enough to cover the paper.
    s.style, s.dot_size, s.dot_size_jitter = "DOTS", 0.04, 0.0
    s.particle_passes[0].count = 6000
    harness.ortho_camera(2.0, size=(W, H))  # the grid spans 2 x 1.5 units: one render pixel per image pixel
    scene = bpy.context.scene
    scene.livecanvas.samples = "1"
    frames = {}
    for frame in (1, 6, 11):
        scene.frame_set(frame)
        frames[frame] = harness.render_exr(os.path.join(harness.tmp_dir(), f"morph_{frame}.exr"))
    start = (correlation(frames[1], pixels_a), correlation(frames[1], pixels_b))
    middle = (correlation(frames[6], pixels_a), correlation(frames[6], pixels_b))
    end = (correlation(frames[11], pixels_a), correlation(frames[11], pixels_b))
    assert start[0] > 0.8 and start[0] > start[1] + 0.5, (start, middle, end)
    assert end[1] > 0.8 and end[1] > end[0] + 0.5, (start, middle, end)
    assert start[0] > middle[0] > end[0] and start[1] < middle[1] < end[1], (start, middle, end)
    # Eased: the index moves slowly at both ends.
    scene.frame_set(2)
    early = region.livecanvas.reference_index
    scene.frame_set(6)
    assert early < 0.1 and abs(region.livecanvas.reference_index - 0.5) < 0.05


def test_feature_lines_and_arap_morphs_are_built_too():
    square_image("A", 12, 16)
    square_image("B", 36, 16)
    for deformer in ("FEATURE", "ARAP"):
        assert morph(deformer=deformer, timing="LINEAR") == {"FINISHED"}
        region = bpy.context.active_object
        bpy.context.scene.frame_set(11)
        bpy.context.view_layer.update()
        from livecanvas.blender import live_deform
        assert live_deform.last_error(region) is None


def test_bad_input_says_what_is_wrong_and_creates_nothing():
    square_image("A", 12, 16)
    square_image("B", 36, 16)
    before = set(bpy.data.objects.keys())
    expect_error("no image named 'Nope' (image B)", morph, image_b="Nope")
    expect_error("image A has 4 points and image B 3", morph, points_b=corners(40, 16)[:3])
    expect_error("TPS needs at least 3 pairs of points, got 2", morph, points_a=corners(8, 16)[:2],
                 points_b=corners(40, 16)[:2])
    outside = corners(40, 16)
    outside[2] = {"name": "", "co": (70.0, 30.0)}
    expect_error("point 3 of image B at (70, 30) is outside it (0 … 64 by 0 … 48 pixels)", morph, points_b=outside)
    line = [{"name": "", "co": (8 + 4 * i, 16 + 2 * i)} for i in range(4)]
    expect_error("the points of image A lie on one line", morph, points_a=line)
    expect_error("the end frame (1) must come after the start frame (1)", morph, frame_end=1)
    close = corners(8, 16)
    close[1] = {"name": "", "co": (8.2, 16.1)}
    expect_error("fall on the same grid vertex: use more columns", morph, points_a=close)
    assert set(bpy.data.objects.keys()) == before


def test_every_style_morphs_without_a_jump():
    # The drawing holds still (B's points are A's) while its colours turn from A's into B's at a
    # constant rate (linear timing): every frame changes as much, and a style that swaps its plan
    # halfway shows as one frame-to-frame change far above the others. (With the drawing moving,
    # every stroke's motion would change more pixels than a swap.)
    square_image("A", 12, 16)
    square_image("B", 36, 16)
    assert morph(timing="LINEAR", frame_end=13, points_b=corners(12, 16)) == {"FINISHED"}
    region = bpy.context.active_object
    s = region.livecanvas
    s.particle_passes[0].count = 3000
    s.stroke.tile_size, s.stroke.plan_resolution = 0.08, 128
    harness.ortho_camera(2.0, size=(W * 2, H * 2))
    scene = bpy.context.scene
    scene.livecanvas.samples = "1"
    styles = [item.identifier for item in s.bl_rna.properties["style"].enum_items]
    jumps = {}
    for style in styles:
        s.style = style
        frames = []
        for frame in range(1, 14):
            scene.frame_set(frame)
            frames.append(harness.render_exr(os.path.join(harness.tmp_dir(), f"jump_{style}_{frame}.exr")))
        changes = np.array([np.abs(b[:, :, :3] - a[:, :, :3]).mean() for a, b in zip(frames, frames[1:])])
        jumps[style] = (float(changes.max()), float(np.median(changes)))
    worst = {style: m / max(med, 1e-9) for style, (m, med) in jumps.items()}
    assert all(ratio <= 2.0 for ratio in worst.values()), worst


if __name__ == "__main__":
    harness.run(globals())

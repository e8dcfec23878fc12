"""The stroke styles (issue 5): each renders the test character, and each is coherent: the
change from one frame to the next that the mesh's motion does not explain is far smaller than
with boil = 1 (re-seeding every frame, the shower-door baseline)."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402
import numpy as np  # noqa: E402
import character  # noqa: E402
import harness  # noqa: E402
from harness import render_exr  # noqa: E402

# What each style needs besides the character's defaults (see docs/styles.md).
SETUP = {
    "SKETCHY": dict(length=0.22, width=0.012),
    "BRUSH": dict(size=0.1, aspect=2.2),
    "MOSAIC": dict(tile_size=0.1, plan_resolution=256),
    "HALFTONE": dict(dot_size=0.045, threshold=0.05),
    "SAND": dict(size=0.09, threshold=0.45),
    "PAINTERLY": dict(brush_radii=(0.12, 0.06, 0.03), plan_resolution=256),
    "STIPPLE": dict(dot_size=0.02),
    "CONTOUR": dict(width=0.02, wobble=0.02, length=0.2),
}
DISTRIBUTION = {"STIPPLE": "STIPPLE", "HALFTONE": "BLUE_NOISE"}
MIN_RATIO = 5.0


def styled(style):
    obj, tail = character.build(style, count=2500 if style != "STIPPLE" else 1200,
                                distribution=DISTRIBUTION.get(style, "BLUE_NOISE"))
    for name, value in SETUP.get(style, {}).items():
        setattr(obj.livecanvas.stroke, name, value)
    bpy.context.scene.render.film_transparent = True
    return obj, tail


def frame_pixels(obj):
    """The mesh's vertices in pixels at the current frame, as the render projects them."""
    w, h = character.SIZE
    (item,) = [i for i in harness.draw_items(w, h) if i.name == obj.name]
    return item.pixels


def render_step(obj, tail, boil, name):
    """Frames 1 and 2 of a small tail swing, rendered: (frame 1, frame 2, pixels 1, pixels 2)."""
    obj.livecanvas.stroke.boil = boil
    shots = []
    for frame, amount in ((1, 0.10), (2, 0.16)):
        bpy.context.scene.frame_set(frame)
        character.bend(tail, amount)
        bpy.context.view_layer.update()
        shots.append((render_exr(os.path.join(harness.tmp_dir(), f"{name}_{boil}_{frame}.exr")), frame_pixels(obj)))
    return shots[0][0], shots[1][0], shots[0][1], shots[1][1]


def coherence_ratio(style, with_errors=False):
    from livecanvas import native
    from livecanvas.blender.snapshot import rest_mesh
    from livecanvas.core.coherence import unexplained_change

    obj, tail = styled(style)
    triangles = rest_mesh(obj.data, ()).triangles
    errors = {}
    for boil in (0, 1):
        a, b, pa, pb = render_step(obj, tail, boil, style.lower())
        assert b[:, :, 3].sum() > 500, f"{style} drew almost nothing"
        errors[boil] = unexplained_change(native.module(), a, b, pa, pb, triangles)
    ratio = errors[1] / max(errors[0], 1e-12)
    print(f"COHERENCE {style:10} unexplained change {errors[0]:.5f} (boil 0) vs {errors[1]:.5f} (boil 1): "
          f"ratio {ratio:.1f}")
    return (ratio, errors) if with_errors else ratio


def make_test(style):
    def test():
        ratio = coherence_ratio(style)
        assert ratio >= MIN_RATIO, f"{style}: boil 1 changes only {ratio:.1f}x more than riding the mesh"
    test.__name__ = f"test_{style.lower()}_renders_and_rides_the_mesh"
    return test


for _style in ("DOTS", "SKETCHY", "BRUSH", "MOSAIC", "HALFTONE", "SAND", "PAINTERLY", "STIPPLE", "CONTOUR"):
    globals()[f"test_{_style.lower()}_renders_and_rides_the_mesh"] = make_test(_style)


def test_brush_can_stamp_any_blender_image_and_says_when_none_is_chosen():
    obj, _ = styled("BRUSH")
    stroke = obj.livecanvas.stroke
    stroke.brush = "IMAGE"
    message = harness.expect_error("no brush image is chosen", render_exr,
                                   os.path.join(harness.tmp_dir(), "nobrush.exr"))
    assert "LiveCanvas" in message
    square = bpy.data.images.new("SquareBrush", 16, 16, alpha=True, float_buffer=True)
    px = np.zeros((16, 16, 4), np.float32)
    px[4:12, 4:12] = 1.0
    square.pixels.foreach_set(px.ravel())
    stroke.brush_image = square
    stroke.use_reference_color = False
    stroke.pencil_color = (0.0, 1.0, 0.0, 1.0)
    stroke.color_jitter = 0.0
    img = render_exr(os.path.join(harness.tmp_dir(), "squarebrush.exr"))
    covered = img[:, :, 3] > 0.05
    assert covered.sum() > 500
    assert np.allclose(img[covered][:, [0, 2]], 0.0, atol=1e-6), "the image brush is not tinted by the pencil colour"


def test_stroke_opacity_fades_every_stroke_style_away():
    # Keyed to zero, a region vanishes whatever its style (the Cheshire cat example fades so):
    # its strokes, and the MOSAIC's grout under its tiles too.
    for style in SETUP:
        harness.fresh_scene()
        obj, _ = styled(style)
        full = render_exr(os.path.join(harness.tmp_dir(), f"opaque_{style}.exr"))[:, :, 3]
        obj.livecanvas.stroke.opacity = 0.25
        faded = render_exr(os.path.join(harness.tmp_dir(), f"faded_{style}.exr"))[:, :, 3]
        obj.livecanvas.stroke.opacity = 0.0
        gone = render_exr(os.path.join(harness.tmp_dir(), f"gone_{style}.exr"))[:, :, 3]
        assert full.max() > 0.5 and gone.max() < 1e-3, (style, full.max(), gone.max())
        # Partly faded covers less (overlapping strokes add up, so not in proportion).
        assert faded.mean() < 0.9 * full.mean(), (style, faded.mean(), full.mean())


def test_paper_texture_grains_the_paper_only():
    obj, _ = styled("DOTS")
    scene = bpy.context.scene
    scene.render.film_transparent = False
    flat = render_exr(os.path.join(harness.tmp_dir(), "paper_flat.exr"))
    scene.livecanvas.paper_texture = "GRAIN"
    scene.livecanvas.paper_strength = 0.6
    grained = render_exr(os.path.join(harness.tmp_dir(), "paper_grain.exr"))
    paper = np.all(np.abs(flat[:, :, :3] - flat[0, 0, :3]) < 1e-7, axis=2)  # pixels with paper only
    assert paper.sum() > 0.3 * paper.size
    assert grained[paper][:, 0].std() > 0.005, "the paper texture shows no grain"
    assert abs(grained[paper][:, 0].mean() - flat[0, 0, 0]) < 0.03, "the grain shifts the paper colour"
    strokes = ~paper & (np.abs(flat[:, :, 0] - flat[0, 0, 0]) > 0.2)  # strokes in solid colours
    assert np.abs(grained[strokes] - flat[strokes]).max() < 0.2, "the grain shows through opaque strokes"


if __name__ == "__main__":  # also imported by scripts/make_style_gallery.py
    harness.run(globals())

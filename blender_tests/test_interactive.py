"""The interactive loop (issue 16): dragging a handle or stepping the timeline with the Rendered
viewport open redoes only what the motion changes. Counted here, with the viewport's own
preview path (blender/viewport.preview_frame) in background mode: no PAINTERLY, MOSAIC or
CONTOUR re-plan, no image read or re-hash (a painted image is read, but hashed only when its
pixels changed), no reference re-sampled, no particles made again,
no paper or brush texture rebuilt, no deformer re-bound. The texture upload of view_draw needs
a window: the last test drives Blender's real window under Xvfb (viewport_case.py)."""
import json
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402
import numpy as np  # noqa: E402

import character  # noqa: E402
import harness  # noqa: E402

STYLES = ("BRUSH", "PAINTERLY", "MOSAIC", "CONTOUR", "STIPPLE", "HALFTONE")
SETUP = {"PAINTERLY": dict(brush_radii=(0.12, 0.06, 0.03), plan_resolution=256),
         "MOSAIC": dict(tile_size=0.1, plan_resolution=256), "STIPPLE": dict(dot_size=0.02),
         "CONTOUR": dict(width=0.02, wobble=0.02, length=0.2)}
DISTRIBUTION = {"STIPPLE": "STIPPLE", "HALFTONE": "BLUE_NOISE"}


def preview():
    """The Rendered viewport's picture through the scene camera, as view_draw computes it."""
    from livecanvas.blender.snapshot import camera_matrices
    from livecanvas.blender.viewport import preview_pixels

    depsgraph = bpy.context.evaluated_depsgraph_get()
    w, h = character.SIZE
    view, projection = camera_matrices(depsgraph, bpy.context.scene.camera.evaluated_get(depsgraph), w, h)
    return preview_pixels(depsgraph, view, projection, w, h)


def scene_with_every_cache(style):
    obj, tail = character.build(style, count=1200, distribution=DISTRIBUTION.get(style, "BLUE_NOISE"))
    for name, value in SETUP.get(style, {}).items():
        setattr(obj.livecanvas.stroke, name, value)
    scene = bpy.context.scene
    scene.livecanvas.paper_texture = "GRAIN"
    return obj, tail


def counted(steps):
    """{step: count} of the expensive steps that running steps() took."""
    from livecanvas.core import work_counts

    work_counts.reset()
    steps()
    return work_counts.counts()


def check_drag(style):
    obj, tail = scene_with_every_cache(style)
    character.bend(tail, 0.05)
    bpy.context.view_layer.update()
    first = preview()  # the first picture plans, samples and loads: once per shot
    pictures = []

    def drag():
        for step in range(1, 6):
            character.bend(tail, 0.05 + 0.04 * step)
            bpy.context.view_layer.update()
            pictures.append(preview())

    work = counted(drag)
    assert work == {}, f"{style}: a drag redid {work}"
    assert np.abs(pictures[-1] - first).max() > 0.05, f"{style}: the drag did not change the picture"
    return obj, tail


def check_scrub(style):
    obj, tail = scene_with_every_cache(style)
    scene = bpy.context.scene
    for frame, amount in ((1, 0.0), (12, 0.5)):
        scene.frame_set(frame)
        character.bend(tail, amount)
        tail.keyframe_insert("rotation_euler", frame=frame)
        tail.keyframe_insert("location", frame=frame)
    scene.frame_set(1)
    first = preview()
    pictures = []

    def scrub():
        for frame in range(2, 7):
            scene.frame_set(frame)
            pictures.append(preview())

    work = counted(scrub)
    assert work == {}, f"{style}: scrubbing redid {work}"
    assert np.abs(pictures[-1] - first).max() > 0.05, f"{style}: scrubbing did not change the picture"


def test_a_drag_redoes_no_planning_reading_sampling_or_binding_in_any_style():
    for style in STYLES:
        harness.fresh_scene()
        check_drag(style)


def test_a_scrub_redoes_no_planning_reading_sampling_or_binding_in_any_style():
    for style in STYLES:
        harness.fresh_scene()
        check_scrub(style)


def check_painted_reference(byte_image):
    # A painted (dirty) image has no change counter: each picture reads it again, and only a
    # read that differs from the last one makes a new digest (and new colours); a byte image
    # is decoded from sRGB only then too.
    obj, tail = scene_with_every_cache("PAINTERLY")
    image = obj.livecanvas.references[0].image
    if byte_image:  # what Image > New makes by default: 8-bit, sRGB
        float_image, image = image, bpy.data.images.new("PaintedBytes", *image.size)
        px = np.empty(len(float_image.pixels), np.float32)
        float_image.pixels.foreach_get(px)
        image.pixels.foreach_set(px)
        obj.livecanvas.references[0].image = image
        bpy.context.view_layer.update()
    px = np.empty(len(image.pixels), np.float32)
    image.pixels.foreach_get(px)
    px.reshape(-1, 4)[:, 0] *= 0.5  # painted over: the image is dirty from now on
    image.pixels.foreach_set(px)
    image.update()
    assert image.is_dirty, "writing pixels should leave the image dirty"
    first = preview()

    def drag():
        for step in range(1, 4):
            character.bend(tail, 0.04 * step)
            bpy.context.view_layer.update()
            preview()

    work = counted(drag)
    assert work == {"read image": 3}, f"a drag over an unchanged painted reference redid {work}"
    px.reshape(-1, 4)[:, 1] = 1.0  # painted again
    image.pixels.foreach_set(px)
    image.update()
    pictures = []
    work = counted(lambda: pictures.append(preview()))
    assert work.get("hash image") == 1 and work.get("sample reference", 0) >= 1, f"the new paint was not seen: {work}"
    assert work.get("decode image", 0) == (1 if byte_image else 0), f"decoded from sRGB: {work}"
    assert np.abs(pictures[0] - first).max() > 0.05, "the painted reference did not show"


def test_a_painted_reference_is_read_each_picture_but_hashed_only_when_its_pixels_change():
    check_painted_reference(byte_image=False)


def test_a_painted_byte_reference_is_decoded_only_when_its_pixels_change():
    check_painted_reference(byte_image=True)


def test_the_counts_see_a_real_change():
    # The counters are not blind: a new reference image, a re-planned style and a re-bind show.
    obj, tail = scene_with_every_cache("PAINTERLY")
    preview()

    def change_everything():
        obj.livecanvas.references[0].image = character.reference_image("Other")
        obj.livecanvas.stroke.plan_resolution = 200
        obj.livecanvas.fold_free = not obj.livecanvas.fold_free
        bpy.context.view_layer.update()
        preview()

    work = counted(change_everything)
    for step in ("read image", "plan PAINTERLY", "sample reference", "precompute deformer"):
        assert work.get(step, 0) >= 1, f"{step} not counted: {work}"


def test_brush_stamps_kept_between_pictures_follow_every_change_they_are_made_of():
    # BRUSH keeps its stamps' rest-space sizes, turns and colours between pictures (a drag
    # leaves them as they are); any setting, reference or pencil colour they come from makes
    # them again, and setting it back gives the first picture's bits.
    obj, tail = scene_with_every_cache("BRUSH")
    s = obj.livecanvas.stroke
    first = preview()
    changes = (("opacity", 0.4), ("size_jitter", 0.9), ("angle_jitter", 1.2), ("color_jitter", 0.9), ("size", 0.05),
               ("aspect", 0.7), ("angle", 1.0), ("use_reference_color", False))
    for name, value in changes:
        before = getattr(s, name)
        setattr(s, name, value)
        bpy.context.view_layer.update()
        pictures = []
        work = counted(lambda: pictures.append(preview()))
        assert work.get("brush stamps at rest", 0) == 1, f"{name}: {work}"
        changed = pictures[0]
        assert np.abs(changed - first).max() > 0.02, f"changing {name} did not change the picture"
        setattr(s, name, before)
        bpy.context.view_layer.update()
        assert np.array_equal(preview(), first), f"{name} set back did not give the first picture"
    s.use_reference_color = False
    bpy.context.view_layer.update()
    pencil = preview()
    s.pencil_color = (0.9, 0.1, 0.1, 1.0)
    bpy.context.view_layer.update()
    assert np.abs(preview() - pencil).max() > 0.05, "a new pencil colour did not show"
    s.use_reference_color = True
    image = obj.livecanvas.references[0].image
    px = np.empty(len(image.pixels), np.float32)
    image.pixels.foreach_get(px)
    px.reshape(-1, 4)[:, :3] = 1.0 - px.reshape(-1, 4)[:, :3]  # the picture painted over
    image.pixels.foreach_set(px)
    image.update()
    bpy.context.view_layer.update()
    assert np.abs(preview() - first).max() > 0.05, "the reference painted over did not show"


def test_the_rendered_viewport_draws_coarse_while_dragging_and_in_full_when_let_go():
    if not bpy.app.binary_path:
        harness.skip("the viewport needs Blender's window; the bpy module has none")
    if shutil.which("xvfb-run") is None:
        harness.skip("xvfb-run is not installed (scripts/setup.sh installs it)")
    out = os.path.join(harness.tmp_dir(), "viewport.json")
    here = os.path.dirname(os.path.abspath(__file__))
    proc = subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 1280x900x24", bpy.app.binary_path, "--factory-startup",
                           "--python", os.path.join(here, "viewport_case.py"), "--", out],
                          capture_output=True, text=True, timeout=300)
    assert os.path.exists(out), (proc.stdout + proc.stderr)[-3000:]
    log = json.load(open(out))
    assert log["error"] is None, log["error"]
    moments = {m["label"]: m for m in log["moments"]}
    drags = [moments[f"drag {n}"] for n in range(1, 9)]
    print(f"  divisors while dragging: {[m['divisor'] for m in drags]}; 1280x720 upload: "
          f"{min(log['upload_16f_ms']):.1f} ms as RGBA16F, {min(log['upload_32f_ms']):.1f} ms as RGBA32F")
    # The first move after a pause shows the full picture; a move drawn within SETTLE_S of the
    # one before (a drag, as the schedule sees it) is coarse. On a machine so loaded that each
    # picture takes longer than that, the moves are separate clicks to the schedule too.
    from livecanvas.core.preview_schedule import SETTLE_S

    assert drags[0]["divisor"] == 1, drags
    gaps = [(m, m["changed_at"] - prev["changed_at"]) for prev, m in zip(drags, drags[1:])]
    in_drag = [m for m, gap in gaps if 0.0 < gap < SETTLE_S]
    if not in_drag:
        harness.skip(f"every move was drawn {min(g for _, g in gaps):.2f} s or more after the one before "
                     f"(more than {SETTLE_S} s): this machine is too loaded to drag")
    assert all(m["divisor"] >= 2 for m in in_drag), [(m["label"], m["divisor"], round(g, 3)) for m, g in gaps]
    # One upload per move: each changed picture is uploaded once.
    uploads = [moments["at rest"]["uploads"]] + [m["uploads"] for m in drags]
    assert drags[-1]["uploads"] - drags[0]["uploads"] == 7, uploads
    # Let go: drawn in full by itself, one upload; then a redraw of nothing new uploads nothing.
    assert moments["settled"]["divisor"] == 1 and moments["settled"]["uploads"] == drags[-1]["uploads"] + 1, moments
    assert moments["redrawn unchanged"]["uploads"] == moments["settled"]["uploads"], moments


if __name__ == "__main__":
    harness.run(globals())

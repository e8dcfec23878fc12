import glob
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402
import numpy as np  # noqa: E402
import harness  # noqa: E402
from harness import circle_curve, make_active, mesh_area, ortho_camera, render_exr  # noqa: E402

PX_PER_UNIT = 50.0  # ortho scale 4 over 200 px


def region(name, radius=1.0, location=(0.0, 0.0, 0.0), color=(0.2, 0.5, 0.8, 1.0), n=96):
    src = circle_curve(name + "_src", radius, splines=[(0, 0, radius, n)])
    make_active(src)
    bpy.ops.livecanvas.mesh_from_region(density=80)
    obj = bpy.context.active_object
    obj.name = name
    obj.location = location
    obj.livecanvas.color = color
    src.hide_render = True
    return obj


def test_faces_fill_the_disc_with_the_object_colour():
    ortho_camera(4.0)
    bpy.context.scene.render.film_transparent = True
    obj = region("Disc")
    px = render_exr(os.path.join(harness.tmp_dir(), "disc.exr"))
    assert px.shape == (200, 200, 4)
    coverage = px[:, :, 3].sum()
    expected = mesh_area(obj) * PX_PER_UNIT ** 2
    assert abs(coverage - expected) < 0.003 * expected, (coverage, expected)
    y, x = np.mgrid[0:200, 0:200] + 0.5
    r = np.hypot(x - 100, y - 100)
    inside, outside = r < PX_PER_UNIT - 1.5, r > PX_PER_UNIT + 1.5
    assert np.allclose(px[inside], [0.2, 0.5, 0.8, 1.0], atol=1e-6), "interior not flat-filled (seams?)"
    assert not px[outside].any()


def test_paper_colour_and_resolution_percentage():
    ortho_camera(4.0)
    scene = bpy.context.scene
    scene.render.resolution_percentage = 50
    scene.livecanvas.paper_color = (0.9, 0.1, 0.3)
    region("Disc")
    px = render_exr(os.path.join(harness.tmp_dir(), "paper.exr"))
    assert px.shape == (100, 100, 4)
    assert np.allclose(px[0, 0], [0.9, 0.1, 0.3, 1.0], atol=1e-6)
    assert np.allclose(px[50, 50], [0.2, 0.5, 0.8, 1.0], atol=1e-6)
    # The paper and the frame buffers are kept between renders: a new colour must still show,
    # and a new size must not reuse the old frame.
    scene.livecanvas.paper_color = (0.1, 0.7, 0.2)
    scene.render.resolution_percentage = 40
    px = render_exr(os.path.join(harness.tmp_dir(), "paper2.exr"))
    assert px.shape == (80, 80, 4)
    assert np.allclose(px[0, 0], [0.1, 0.7, 0.2, 1.0], atol=1e-6)
    assert np.allclose(px[40, 40], [0.2, 0.5, 0.8, 1.0], atol=1e-6)


def test_kept_frames_are_given_back_after_a_render_and_rebuilt_on_the_next():
    from livecanvas.blender import memory, render as render_frame, render_state
    from livecanvas.frame import paper

    ortho_camera(4.0)
    region("Disc")
    first = render_exr(os.path.join(harness.tmp_dir(), "kept1.exr"))
    assert render_frame._buffers._arrays, "a render keeps its frame buffers for the next frame"
    # The main thread's timer (it runs in an interactive session only) gives them back once
    # the last render ended RELEASE_AFTER_S ago, not sooner.
    assert bpy.app.timers.is_registered(memory._release_when_idle)
    memory._release_when_idle()
    assert render_frame._buffers._arrays, "released right after the render"
    render_state._state["ended"] -= memory.RELEASE_AFTER_S
    memory._release_when_idle()
    assert not render_frame._buffers._arrays and not len(paper._papers)
    again = render_exr(os.path.join(harness.tmp_dir(), "kept2.exr"))
    assert np.array_equal(first, again)


def _faults_of_a_zeroed_frame(pages):
    """Page faults taken by a np.zeros block (Blender's calloc) of `pages` 4 KB pages being
    checked and filled: what a render result pass (or a numpy temporary) goes through each
    frame."""
    import resource

    before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    block = np.zeros(pages * 1024, np.float32)
    assert not block.any(), "a reused block must still read as zeros"
    block.fill(1.0)
    faults = resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before
    del block
    return faults


def _resident_growth_of_a_zeroed_frame(pages):
    """How many 4 KB pages the process's resident memory grows by while a np.zeros block of
    `pages` pages is made and filled: about all of them where the block's memory had gone back
    to the OS, none where it was kept. (Counted in resident memory, not faults: memory numpy once
    advised for huge pages faults back in per 2 MB. Counted from before np.zeros: where glibc's
    self-adjusting mmap threshold had risen above the block's size before it was fixed, the block
    comes from the heap, and calloc clears it there, faulting trimmed pages back in itself.)"""
    def resident():
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") // 4096

    before = resident()
    block = np.zeros(pages * 1024, np.float32)
    block.fill(1.0)
    growth = resident() - before
    del block
    return growth


def test_a_render_keeps_freed_memory_warm_until_the_kept_frames_go_back():
    import ctypes

    from livecanvas import native
    from livecanvas.blender import memory, render_state

    # Debian's Blender links jemalloc; the bpy module (and numpy in an official Blender, whose
    # jemalloc is linked in hidden) allocates with glibc's malloc.
    allocator = "jemalloc" if hasattr(ctypes.CDLL(None), "mallctl") else "glibc"
    ortho_camera(4.0)
    region("Disc")
    render_exr(os.path.join(harness.tmp_dir(), "blocks.exr"))
    state = native.module().freed_memory_state()
    assert state["active"] and state["allocator"].startswith(allocator + " "), state
    sizes = (12288, 256)  # a 48 MB render result pass, a 1 MB numpy temporary
    for pages in sizes:
        for _ in range(2):  # the first blocks of a size may come fresh (what earlier tests left varies)
            _faults_of_a_zeroed_frame(pages)
        warm = [_faults_of_a_zeroed_frame(pages) for _ in range(3)]
        assert max(warm) < pages / 20, f"kept blocks of {pages} pages should come back without page faults: {warm}"
    # Given back with the kept frames, by the main thread's timer.
    render_state._state["ended"] -= memory.RELEASE_AFTER_S
    memory._release_when_idle()
    assert not native.module().freed_memory_state()["active"]
    for pages in sizes:
        got = _resident_growth_of_a_zeroed_frame(pages)
        assert got > pages / 2, f"released blocks of {pages} pages go back to the OS (resident growth {got})"
    # The preference turns it off: the next render keeps nothing.
    prefs = bpy.context.preferences.addons["livecanvas"].preferences
    prefs.reuse_frame_memory = False
    try:
        render_exr(os.path.join(harness.tmp_dir(), "blocks2.exr"))
        assert not native.module().freed_memory_state()["active"]
    finally:
        prefs.reuse_frame_memory = True


def test_standard_view_is_one_click_away():
    scene = bpy.context.scene
    available = [i.identifier for i in scene.view_settings.bl_rna.properties["view_transform"].enum_items]
    scene.view_settings.view_transform = "AgX" if "AgX" in available else "Filmic"  # 4.0+ / 3.x default
    assert bpy.ops.livecanvas.use_standard_view() == {"FINISHED"}
    assert scene.view_settings.view_transform == "Standard"


def test_draw_order_depth_and_order_offset():
    ortho_camera(4.0)
    region("Far", location=(-0.3, 0, -1), color=(1, 0, 0, 1))
    near = region("Near", location=(0.3, 0, 0), color=(0, 1, 0, 1))
    path = os.path.join(harness.tmp_dir(), "order.exr")
    px = render_exr(path)
    assert np.allclose(px[100, 100, :3], [0, 1, 0], atol=1e-6), "the nearer object must be on top"
    near.livecanvas.order_offset = -1
    px = render_exr(path)
    assert np.allclose(px[100, 100, :3], [1, 0, 0], atol=1e-6), "a lower order offset draws underneath"


def test_hide_behind_keeps_an_overlapped_part_from_showing_through():
    # A see-through front part (half transparent) over a red part: by default the red shows
    # through where they overlap; with Hide Behind only the front part's own colour is there,
    # over the paper, and where it does not cover the red part is untouched.
    ortho_camera(4.0)
    bpy.context.scene.render.film_transparent = True
    region("Back", 0.8, (-0.5, 0.0, 0.0), (1.0, 0.0, 0.0, 1.0))
    front = region("Front", 0.8, (0.5, 0.0, 0.0), (0.0, 0.0, 1.0, 0.5))
    front.livecanvas.order_offset = 1
    overlap, back_only = (100, 100), (100, 60)  # (row, column): x = 0 and x = -0.8
    seen = render_exr(os.path.join(harness.tmp_dir(), "through.exr"))
    assert seen[overlap][0] > 0.4, seen[overlap]  # red under half-transparent blue
    front.livecanvas.hide_behind = True
    hidden = render_exr(os.path.join(harness.tmp_dir(), "hidden.exr"))
    assert np.allclose(hidden[overlap], [0.0, 0.0, 0.5, 0.5], atol=1e-4), hidden[overlap]
    assert np.allclose(hidden[back_only], seen[back_only], atol=1e-6)
    assert np.allclose(hidden[back_only], [1.0, 0.0, 0.0, 1.0], atol=1e-4)


def test_perspective_camera_centres_the_disc():
    cam = ortho_camera(4.0)
    cam.data.type = "PERSP"
    bpy.context.scene.render.film_transparent = True
    region("Disc")
    px = render_exr(os.path.join(harness.tmp_dir(), "persp.exr"))
    alpha = px[:, :, 3]
    y, x = np.mgrid[0:200, 0:200] + 0.5
    cx, cy = (alpha * x).sum() / alpha.sum(), (alpha * y).sum() / alpha.sum()
    assert abs(cx - 100) < 0.05 and abs(cy - 100) < 0.05
    # 50 mm lens on a 36 mm sensor, 10 units away: radius 1 → 1 / 10 * 50 / 36 * 200 px
    radius = 50 / 36 * 200 / 10
    assert abs(alpha.sum() - math.pi * radius ** 2) < 0.01 * math.pi * radius ** 2


def test_a_perspective_close_up_renders_its_huge_brush_stamps():
    # A close-up: the camera 0.02 units from a drawing in brush strokes 0.4 units wide, so each
    # stamp is some 5500 px across (0.4 / 0.02 · 50 mm / 36 mm · 200 px). It must render, not
    # refuse the frame (it did beyond 4096 px).
    cam = ortho_camera(4.0, location=(0.0, 0.0, 0.02))
    cam.data.type, cam.data.clip_start = "PERSP", 0.001
    bpy.context.scene.render.film_transparent = True
    disc = region("Disc")
    disc.livecanvas.style = "BRUSH"
    disc.livecanvas.stroke.size, disc.livecanvas.stroke.size_jitter = 0.4, 0.0
    make_active(disc)
    assert bpy.ops.livecanvas.particle_pass_add(count=400, seed=1) == {"FINISHED"}
    px = render_exr(os.path.join(harness.tmp_dir(), "closeup.exr"))
    assert px[:, :, 3].min() > 0.5, px[:, :, 3].min()  # strokes cover the whole close-up


def test_animated_colour_is_rendered_at_each_frame():
    ortho_camera(4.0)
    obj = region("Disc")
    for frame, color in ((1, (1.0, 0.0, 0.0, 1.0)), (11, (0.0, 0.0, 1.0, 1.0))):
        obj.livecanvas.color = color
        obj.keyframe_insert('livecanvas.color', frame=frame)
    for fc in harness.animated_fcurves(obj):
        for key in fc.keyframe_points:
            key.interpolation = "LINEAR"
    path = os.path.join(harness.tmp_dir(), "anim.exr")
    for frame, expected in ((1, [1.0, 0.0, 0.0]), (6, [0.5, 0.0, 0.5]), (11, [0.0, 0.0, 1.0])):
        bpy.context.scene.frame_set(frame)
        px = render_exr(path)
        assert np.allclose(px[100, 100, :3], expected, atol=1e-5), (frame, px[100, 100])


def _save_animation(directory, nan=False):
    ortho_camera(4.0)
    scene = bpy.context.scene
    scene.render.film_transparent = True
    obj = region("Ball", radius=0.5)
    for frame, x in ((1, -1.0), (3, 1.0)):
        obj.location.x = x
        obj.keyframe_insert("location", index=0, frame=frame)
    for fc in harness.animated_fcurves(obj):
        for key in fc.keyframe_points:
            key.interpolation = "LINEAR"
    if nan:
        co = np.empty(len(obj.data.vertices) * 3, np.float32)
        obj.data.vertices.foreach_get("co", co)
        co[4] = np.nan
        obj.data.vertices.foreach_set("co", co)
    scene.frame_start, scene.frame_end = 1, 3
    scene.render.image_settings.file_format = "OPEN_EXR"
    scene.render.filepath = os.path.join(directory, "frame_")
    path = os.path.join(directory, "shot.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    return path


def test_blender_b_animation_writes_frames_that_follow_keyframes():
    directory = harness.tmp_dir()
    blend = _save_animation(directory)
    proc = subprocess.run(harness.blender_command() + ["-b", blend, "-a"], env=harness.farm_env(),
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    frames = sorted(glob.glob(os.path.join(directory, "frame_*.exr")))
    assert [os.path.basename(f) for f in frames] == ["frame_0001.exr", "frame_0002.exr", "frame_0003.exr"]
    y, x = np.mgrid[0:200, 0:200] + 0.5
    for path, expected_x in zip(frames, (-1.0, 0.0, 1.0)):
        image = bpy.data.images.load(path)
        px = np.empty(200 * 200 * 4, np.float32)
        image.pixels.foreach_get(px)
        alpha = px.reshape(200, 200, 4)[:, :, 3]
        cx = (alpha * x).sum() / alpha.sum()
        assert abs(cx - (100 + PX_PER_UNIT * expected_x)) < 0.05, (path, cx)


def test_fatal_error_fails_blender_b_and_saves_no_frame():
    directory = harness.tmp_dir()
    blend = _save_animation(directory, nan=True)
    proc = subprocess.run(harness.blender_command() + ["-b", blend, "-f", "2"], env=harness.farm_env(),
                          capture_output=True, text=True)
    assert proc.returncode == 1, proc.returncode
    assert "LiveCanvas: object 'Ball': vertex" in proc.stdout + proc.stderr
    assert not glob.glob(os.path.join(directory, "frame_*")), "a failed frame must not be saved"


def test_a_region_left_in_edit_mode_says_so_in_renders_and_is_left_out_of_the_viewport():
    directory = harness.tmp_dir()
    ortho_camera(4.0)
    scene = bpy.context.scene
    region("Other", 0.5, (-1.0, 0.0, 0.0))
    disc = region("Disc", 0.6, (0.8, 0.0, 0.0))
    disc.livecanvas.style = "DOTS"
    make_active(disc)
    assert bpy.ops.livecanvas.particle_pass_add(count=300) == {"FINISHED"}
    image = bpy.data.images.new("Ref", 4, 4)
    image.pack()
    assert bpy.ops.livecanvas.reference_add(kind="IMAGE", image="Ref") == {"FINISHED"}
    bpy.ops.object.mode_set(mode="EDIT")
    scene.render.image_settings.file_format = "PNG"
    scene.render.filepath = os.path.join(directory, "edit_")
    blend = os.path.join(directory, "edit.blend")
    bpy.ops.wm.save_as_mainfile(filepath=blend)
    # The viewport draws the rest and says why the region is missing.
    from livecanvas.blender import viewport
    depsgraph = bpy.context.evaluated_depsgraph_get()
    from livecanvas.blender.snapshot import camera_matrices
    view, projection = camera_matrices(depsgraph, scene.camera.evaluated_get(depsgraph), 64, 64)
    pixels, warnings = viewport.preview_frame(depsgraph, view, projection, 64, 64)
    assert any("'Disc' is in Edit Mode" in w and "leave Edit Mode (Tab)" in w for w in warnings), warnings
    assert pixels[:, :, 3].max() > 0.5  # 'Other' is drawn
    bpy.ops.object.mode_set(mode="OBJECT")
    # A farm render of the file saved in Edit Mode fails with the sentence, and saves no frame.
    proc = subprocess.run(harness.blender_command() + ["-b", blend, "-f", "1"], env=harness.farm_env(),
                          capture_output=True, text=True)
    assert proc.returncode == 1, (proc.returncode, proc.stdout[-1500:])
    assert "object 'Disc' is in Edit Mode, where its mesh cannot be read: leave Edit Mode (Tab)" in proc.stdout + proc.stderr
    assert "Traceback" not in proc.stdout + proc.stderr
    assert not glob.glob(os.path.join(directory, "edit_*"))


def test_a_region_scaled_to_zero_renders_nothing_and_raises_nothing():
    # Animators pop things on and off by scaling them to zero.
    ortho_camera(4.0)
    bpy.context.scene.render.film_transparent = True
    disc = region("Disc")
    make_active(disc)
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="SELECT")
    assert bpy.ops.livecanvas.add_handle() == {"FINISHED"}
    bpy.ops.object.mode_set(mode="OBJECT")
    for scale in ((0.0, 0.0, 0.0), (1.0, 0.0, 1.0)):
        disc.scale = scale
        bpy.context.view_layer.update()  # the live handler: no traceback, the shape key kept
        px = render_exr(os.path.join(harness.tmp_dir(), "zero.exr"))
        assert px[:, :, 3].max() == 0.0, scale
    disc.scale = (1.0, 1.0, 0.0)  # flat in Z is still drawn: a 2D region needs no depth
    px = render_exr(os.path.join(harness.tmp_dir(), "flat.exr"))
    assert px[:, :, 3].max() > 0.5


def test_work_too_large_for_memory_is_refused_at_once_with_the_limit():
    # Estimated before anything is allocated: a refusal in words, not a killed process or a
    # MemoryError after a minute and a half of work. The limit is set small for the test.
    import time
    ortho_camera(4.0)
    disc = region("Disc")
    os.environ["LIVECANVAS_MEMORY_LIMIT_GB"] = "4"
    try:
        scene = bpy.context.scene
        scene.render.resolution_x = scene.render.resolution_y = 16384
        harness.expect_error("a 16384 x 16384 render would need about 24.0 GiB of memory, more than LiveCanvas may "
                             "take (4.0 GiB: LIVECANVAS_MEMORY_LIMIT_GB=4); render it smaller", render_exr,
                             os.path.join(harness.tmp_dir(), "huge.exr"))
        scene.render.resolution_x = scene.render.resolution_y = 200
        disc.livecanvas.style = "BRUSH"
        disc.livecanvas.particle_passes.clear()
        make_active(disc)
        assert bpy.ops.livecanvas.particle_pass_add(count=50_000_000) == {"FINISHED"}
        started = time.monotonic()
        harness.expect_error("object 'Disc': particle pass 1's 50,000,000 particles would need about 47.7 GiB",
                             render_exr, os.path.join(harness.tmp_dir(), "many.exr"))
        assert time.monotonic() - started < 10.0  # refused before the work, not after it
        disc.livecanvas.particle_passes[0].count = 2000
        assert render_exr(os.path.join(harness.tmp_dir(), "fine.exr"))[:, :, 3].max() > 0.5
    finally:
        del os.environ["LIVECANVAS_MEMORY_LIMIT_GB"]


harness.run(globals())

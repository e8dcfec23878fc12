"""A small test harness for code that must run inside Blender.

A test file defines `test_*` functions and ends with `harness.run(globals())`. Each test gets a
fresh empty scene with the add-on enabled; a failing assert is reported with its traceback and
makes Blender exit with status 1 (the runner passes --python-exit-code 1). A test that cannot
run in this Blender calls `skip(reason)`; the reason is printed in the version's summary.

The same files run in Debian's `blender -b` and in Blender as a Python module (the bpy wheel,
through scripts/bpy_blender.py): `blender_command()` starts another Blender of the same kind.
"""
import os
import subprocess
import sys
import tempfile
import traceback

import addon_utils
import bpy
import numpy as np


def fresh_scene():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    addon_utils.enable("livecanvas", default_set=True, handle_error=_raise)


def _raise(error):
    raise error


class Skipped(Exception):
    """Raised by skip(): the test cannot run in this Blender, for the reason given."""


def skip(reason):
    raise Skipped(reason)


def blender_command():
    """The argv prefix that starts another Blender like this one: the binary of `blender -b`, or
    for the bpy module this Python with Blender's command line (scripts/bpy_blender.py)."""
    if bpy.app.binary_path:
        return [bpy.app.binary_path]
    here = os.path.dirname(os.path.abspath(__file__))
    return [sys.executable, os.path.join(os.path.dirname(here), "scripts", "bpy_blender.py")]


def version_label():
    return ("blender " if bpy.app.binary_path else "bpy ") + bpy.app.version_string


def tmp_dir():
    path = tempfile.mkdtemp(dir=os.environ.get("LIVECANVAS_TEST_TMP"))
    return path


def run(namespace):
    tests = [(name, fn) for name, fn in sorted(namespace.items()) if name.startswith("test_") and callable(fn)]
    passed = failed = skipped = 0
    for name, fn in tests:
        try:
            fresh_scene()
            fn()
        except Skipped as reason:
            skipped += 1
            print(f"SKIP {name} ({reason})")
        except Exception:
            failed += 1
            print(f"FAIL {name}")
            print("  " + traceback.format_exc().replace("\n", "\n  "))
        else:
            passed += 1
            print(f"PASS {name}")
    print(f"HARNESS {passed} passed, {failed} failed, {skipped} skipped", flush=True)
    sys.exit(1 if failed else 0)


def expect_error(fragment, fn, *args, **kwargs):
    """Calls an operator expecting an ERROR report containing `fragment` (bpy.ops raises
    RuntimeError for those); returns the message."""
    try:
        fn(*args, **kwargs)
    except RuntimeError as error:
        message = str(error)
        assert fragment in message, f"expected {fragment!r} in error, got {message!r}"
        return message
    raise AssertionError(f"expected an error containing {fragment!r}, the operator succeeded")


# --- scene builders ---------------------------------------------------------------------------

def circle_curve(name, radius, location=(0.0, 0.0, 0.0), splines=None):
    """A poly curve of one or more circles [(cx, cy, r, n), ...] (several splines = holes)."""
    curve = bpy.data.curves.new(name, "CURVE")
    curve.dimensions = "2D"
    for cx, cy, r, n in splines or [(0.0, 0.0, radius, 64)]:
        spline = curve.splines.new("POLY")
        spline.points.add(n - 1)
        t = np.arange(n) * 2 * np.pi / n
        co = np.stack([cx + r * np.cos(t), cy + r * np.sin(t), np.zeros(n), np.ones(n)], 1)
        spline.points.foreach_set("co", co.ravel())
        spline.use_cyclic_u = True
    obj = bpy.data.objects.new(name, curve)
    obj.location = location
    bpy.context.scene.collection.objects.link(obj)
    return obj


def grease_pencil_object(name, strokes):
    """A Grease Pencil object with one layer whose current frame holds `strokes`, each an
    (N, 3) list of local points: v2 data before Blender 4.3, v3 (GREASEPENCIL) after."""
    frame_number = bpy.context.scene.frame_current
    v3 = getattr(bpy.data, "grease_pencils_v3", None)  # 4.3 – 4.5; 5.0 made it bpy.data.grease_pencils
    if v3 is None and bpy.app.version < (5, 0, 0):
        gp = bpy.data.grease_pencils.new(name)
        frame = gp.layers.new("L").frames.new(frame_number)
        for points in strokes:
            stroke = frame.strokes.new()
            stroke.points.add(len(points))
            stroke.points.foreach_set("co", np.asarray(points, np.float32).ravel())
    else:
        gp = (v3 if v3 is not None else bpy.data.grease_pencils).new(name)
        drawing = gp.layers.new("L").frames.new(frame_number).drawing
        drawing.add_strokes([len(points) for points in strokes])
        co = np.concatenate([np.asarray(points, np.float32) for points in strokes])
        drawing.attributes["position"].data.foreach_set("vector", co.ravel())
    obj = bpy.data.objects.new(name, gp)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def add_grease_pencil_layer(obj, name, strokes):
    """Adds a layer (made active) to a Grease Pencil object made by grease_pencil_object, its
    current frame holding `strokes`."""
    frame_number = bpy.context.scene.frame_current
    gp = obj.data
    if obj.type == "GPENCIL":
        frame = gp.layers.new(name, set_active=True).frames.new(frame_number)
        for points in strokes:
            stroke = frame.strokes.new()
            stroke.points.add(len(points))
            stroke.points.foreach_set("co", np.asarray(points, np.float32).ravel())
    else:
        layer = gp.layers.new(name, set_active=True)
        drawing = layer.frames.new(frame_number).drawing
        drawing.add_strokes([len(points) for points in strokes])
        co = np.concatenate([np.asarray(points, np.float32) for points in strokes])
        drawing.attributes["position"].data.foreach_set("vector", co.ravel())


def map_stroke_points(obj, layer_name, fn):
    """Replaces every point p of a layer's current frame by fn(p) ((N, 3) arrays), keeping the
    point count: how an animator edits a drawn outline."""
    for layer in obj.data.layers:
        if (layer.info if obj.type == "GPENCIL" else layer.name) != layer_name:
            continue
        if obj.type == "GPENCIL":
            for stroke in layer.active_frame.strokes:
                co = np.empty(len(stroke.points) * 3, dtype=np.float32)
                stroke.points.foreach_get("co", co)
                stroke.points.foreach_set("co", np.asarray(fn(co.reshape(-1, 3)), np.float32).ravel())
        else:
            position = layer.current_frame().drawing.attributes["position"]
            co = np.empty(len(position.data) * 3, dtype=np.float32)
            position.data.foreach_get("vector", co)
            position.data.foreach_set("vector", np.asarray(fn(co.reshape(-1, 3)), np.float32).ravel())
    obj.data.update_tag()


def animated_fcurves(id_data):
    """The F-curves animating a data-block, through the add-on's compat helper (Blender 5.0 has
    no Action.fcurves)."""
    from livecanvas.blender.compat.fcurves import animated_fcurves as fcurves

    return fcurves(id_data)


def make_active(*objects):
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    for o in objects:
        o.select_set(True)
    bpy.context.view_layer.objects.active = objects[0]


def mesh_area(obj):
    mesh = obj.data
    co = np.empty(len(mesh.vertices) * 3)
    mesh.vertices.foreach_get("co", co)
    co = co.reshape(-1, 3)
    mesh.calc_loop_triangles()
    tri = np.empty(len(mesh.loop_triangles) * 3, dtype=np.int64)
    mesh.loop_triangles.foreach_get("vertices", tri)
    tri = tri.reshape(-1, 3)
    a, b, c = co[tri[:, 0]], co[tri[:, 1]], co[tri[:, 2]]
    return 0.5 * np.abs(np.cross(b - a, c - a)[:, 2]).sum()


def positions(obj, evaluated=True):
    depsgraph = bpy.context.evaluated_depsgraph_get()
    mesh = obj.evaluated_get(depsgraph).data if evaluated else obj.data
    co = np.empty(len(mesh.vertices) * 3)
    mesh.vertices.foreach_get("co", co)
    return co.reshape(-1, 3)


def add_handle(obj, mask):
    make_active(obj)
    sel = mask(positions(obj, evaluated=False))
    # Clear edge and face selection first, or edit mode would flush it back onto their vertices.
    # (Through the operator: Blender 5.0 crashes in foreach_set of edge selection.)
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="DESELECT")
    bpy.ops.object.mode_set(mode="OBJECT")
    obj.data.vertices.foreach_set("select", sel)
    bpy.ops.object.mode_set(mode="EDIT")
    assert bpy.ops.livecanvas.add_handle() == {"FINISHED"}
    bpy.ops.object.mode_set(mode="OBJECT")
    return obj.livecanvas.handles[-1].object, np.flatnonzero(sel)


def bar_region(deformer="ARAP"):
    """A 4 x 1 bar region (centred at the origin) with handles on both ends."""
    curve = circle_curve("Bar", 0, splines=[(0, 0, 1, 4)])
    spline = curve.data.splines[0]
    spline.points.foreach_set("co", [-2, -0.5, 0, 1, 2, -0.5, 0, 1, 2, 0.5, 0, 1, -2, 0.5, 0, 1])
    make_active(curve)
    assert bpy.ops.livecanvas.mesh_from_region(method="BUDGET", vertex_budget=600, seed=1) == {"FINISHED"}
    obj = bpy.context.active_object
    obj.livecanvas.deformer = deformer
    curve.hide_render = True
    return obj


def ortho_camera(scale, size=(200, 200), location=(0.0, 0.0, 10.0)):
    data = bpy.data.cameras.new("Camera")
    data.type = "ORTHO"
    data.ortho_scale = scale
    cam = bpy.data.objects.new("Camera", data)
    cam.location = location
    bpy.context.scene.collection.objects.link(cam)
    scene = bpy.context.scene
    scene.camera = cam
    scene.render.engine = "LIVECANVAS"
    scene.render.resolution_x, scene.render.resolution_y = size
    scene.render.resolution_percentage = 100
    scene.view_settings.view_transform = "Standard"
    return cam


def render_exr(path):
    """Renders the current frame to a float EXR and returns (H, W, 4) linear RGBA, bottom row first."""
    scene = bpy.context.scene
    scene.render.image_settings.file_format = "OPEN_EXR"
    scene.render.image_settings.color_depth = "32"
    scene.render.filepath = path
    bpy.ops.render.render(write_still=True)
    image = bpy.data.images.load(path)
    w, h = image.size
    px = np.empty(w * h * 4, dtype=np.float32)
    image.pixels.foreach_get(px)
    bpy.data.images.remove(image)
    return px.reshape(h, w, 4)


def frame_snapshot(width, height):
    """The FrameSnapshot of the current frame through the scene camera (as an F12 render of
    width x height reads it, but never strict about references)."""
    from livecanvas.blender.snapshot import camera_matrices, frame_snapshot as read

    depsgraph = bpy.context.evaluated_depsgraph_get()
    camera = bpy.context.scene.camera.evaluated_get(depsgraph)
    view, projection = camera_matrices(depsgraph, camera, width, height)
    return read(depsgraph, view, projection, width, height, 2, 2, strict_references=False)


def draw_items(width, height):
    """The frame's draw items (frame.render.draw_items), in draw order."""
    from livecanvas.frame.references import ReferenceProblem
    from livecanvas.frame.render import draw_items as items

    return items(frame_snapshot(width, height), ReferenceProblem(False))


def farm_env():
    """Environment for a separate `blender -b file.blend ...` process, as on a render farm:
    a user config in which the add-on is enabled (made once per test run)."""
    if not bpy.app.binary_path and bpy.app.version < (4, 5, 0):
        skip(f"bpy {bpy.app.version_string} module cannot read user preferences (wm.read_userpref crashes it), "
             "so a farm process cannot enable the add-on")
    config = os.path.join(os.environ["LIVECANVAS_TEST_TMP"], "farm-config")
    env = dict(os.environ, BLENDER_USER_CONFIG=config)
    if not os.path.exists(os.path.join(config, "userpref.blend")):
        os.makedirs(config, exist_ok=True)
        subprocess.run(blender_command() + ["-b", "--python-expr",
                        "import addon_utils, bpy; addon_utils.enable('livecanvas', default_set=True); "
                        "bpy.ops.wm.save_userpref()"], env=env, check=True, capture_output=True)
    return env

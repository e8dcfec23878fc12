"""The operator cases of the bad-input sweep: each operator of docs/scripting.md with bad
arguments and in bad conditions, on the base shot (common.build_base_scene), and the good
calls whose undo and redo are checked (blender_tests/sweep/undo_case.py).

expect: "refused: <words>"  the operator reports an error containing the words, and the scene
                            is unchanged (common.fingerprint before and after);
        "finished"          it runs, and the frame after it renders or refuses cleanly;
        "either"            a value at the edge of sense: refused as above, or finished as above.
An operator whose poll fails (Blender's "context is incorrect") counts as a refusal."""
from dataclasses import dataclass, field

import bpy
import numpy as np


@dataclass
class Case:
    name: str
    operator: str
    condition: str
    expect: str
    setup: object = None          # () -> None, before the call
    kwargs: dict = field(default_factory=dict)
    undo: bool = False            # a good call whose undo and redo are checked
    changes_frame: bool = True    # undo: the call changes the current frame (Bake and Key Pose keep
                                  # it, by design: their change is in the data)


# --- conditions -------------------------------------------------------------------------------

def _region(name="Brush"):
    return bpy.data.objects[name]


def _select(*objects, mode="OBJECT"):
    if bpy.context.object is not None and bpy.context.object.mode != "OBJECT":
        bpy.ops.object.mode_set(mode="OBJECT")
    for obj in bpy.context.view_layer.objects:
        obj.select_set(False)
    for obj in objects:
        obj.select_set(True)
    bpy.context.view_layer.objects.active = objects[0] if objects else None
    if objects and mode != "OBJECT":
        bpy.ops.object.mode_set(mode=mode)


def _curve(name, points, location=(0.0, 3.0, 0.0)):
    curve = bpy.data.curves.new(name, "CURVE")
    curve.dimensions = "3D"
    if points is not None:
        spline = curve.splines.new("POLY")
        spline.points.add(len(points) - 1)
        co = np.array([(x, y, z, 1.0) for x, y, z in points], dtype=np.float64)
        spline.points.foreach_set("co", co.ravel())
        spline.use_cyclic_u = True
    obj = bpy.data.objects.new(name, curve)
    obj.location = location
    bpy.context.scene.collection.objects.link(obj)
    _select(obj)
    return obj


def _square(size=1.0, z=0.0):
    return [(0, 0, 0), (size, 0, 0), (size, size, z), (0, size, 0)]


def _image(name, width, height, alpha=1.0, path=None, depth="8"):
    image = bpy.data.images.new(name, width, height, alpha=True, float_buffer=depth != "8")
    px = np.random.default_rng(2).random((height, width, 4)).astype(np.float32)
    px[:, :, 3] = alpha
    image.pixels.foreach_set(px.ravel())
    if path:
        settings = bpy.context.scene.render.image_settings
        settings.file_format, settings.color_depth, settings.color_mode = "PNG", depth, "RGBA"
        image.save_render(path)
        bpy.data.images.remove(image)
        image = bpy.data.images.load(path)
    else:
        image.pack()
    return image


def _work_file(name):
    import os
    return os.path.join(os.path.dirname(bpy.data.filepath), name)


def _missing_image(name):
    image = bpy.data.images.new(name, 4, 4)
    image.source = "FILE"
    image.filepath = "//does/not/exist.png"
    return image


def _garbage_png():
    path = _work_file("garbage.png")
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + bytes(range(256)) * 4)
    return path


def _edit_region_with(mask):
    obj = _region()
    _select(obj)
    co = np.empty(len(obj.data.vertices) * 3)
    obj.data.vertices.foreach_get("co", co)
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="DESELECT")
    bpy.ops.object.mode_set(mode="OBJECT")
    obj.data.vertices.foreach_set("select", mask(co.reshape(-1, 3)))
    bpy.ops.object.mode_set(mode="EDIT")


def _pixels(points):
    return [{"name": "", "co": p} for p in points]


def _two_images():
    _image("A", 32, 32)
    _image("B", 32, 32)


def _keyed_handles():
    obj = _region()
    _select(obj)
    for handle in obj.livecanvas.handles:
        handle.object.keyframe_insert("location", frame=1)
        handle.object.keyframe_insert("location", frame=5)


def _pose_to_key():
    """Handles keyed at frame 1; at frame 5 one handle moved, not yet keyed."""
    obj = _region()
    _select(obj)
    bpy.ops.livecanvas.key_pose()
    bpy.context.scene.frame_set(5)
    obj.livecanvas.handles[1].object.location.x += 0.4


def _delete_handle_objects():
    obj = _region()
    for handle in obj.livecanvas.handles:
        bpy.data.objects.remove(handle.object)
    _select(obj)


def _nan_handle():
    obj = _region()
    obj.livecanvas.handles[1].object.location.x = float("nan")
    _select(obj)


def _eight_uv_maps():
    obj = _region()
    while len(obj.data.uv_layers) < 8:
        obj.data.uv_layers.new(name=f"UV{len(obj.data.uv_layers)}")
    _select(obj)


def _no_camera():
    bpy.data.objects.remove(bpy.context.scene.camera)
    _select(_region())


def _deleted_source():
    src = _curve("Src", _square())
    assert bpy.ops.livecanvas.mesh_from_region() == {"FINISHED"}
    region = bpy.context.active_object
    bpy.data.objects.remove(src)
    _select(region)


def _figure_eight():
    _curve("Eight", [(0, 0, 0), (1, 1, 0), (1, 0, 0), (0, 1, 0)])


def _two_far_apart_discs():
    a = _region("Brush")
    b = _region("Faces")
    _select(a, b)
    bpy.context.view_layer.objects.active = a


def _gp_missing():
    _select(_region())


def _morph_setup():
    _two_images()
    setup = bpy.context.scene.livecanvas.morph
    setup.image_a, setup.image_b = bpy.data.images["A"], bpy.data.images["B"]


CASES = [
    # mesh_from_region
    Case("mesh_no_active", "mesh_from_region", "no active object", "refused: ", setup=lambda: _select()),
    Case("mesh_camera_active", "mesh_from_region", "the camera is active", "refused: ",
         setup=lambda: _select(bpy.context.scene.camera)),
    Case("mesh_nan_point", "mesh_from_region", "a curve point at NaN", "refused: ",
         setup=lambda: _curve("Nan", [(0, 0, 0), (1, 0, 0), (float("nan"), 1, 0), (0, 1, 0)])),
    Case("mesh_inf_point", "mesh_from_region", "a curve point at infinity", "refused: ",
         setup=lambda: _curve("Inf", [(0, 0, 0), (float("inf"), 0, 0), (1, 1, 0), (0, 1, 0)])),
    Case("mesh_huge_point", "mesh_from_region", "a curve point at 1e15", "refused: ",
         setup=lambda: _curve("Huge", [(0, 0, 0), (1e15, 0, 0), (1, 1, 0), (0, 1, 0)])),
    Case("mesh_zero_area", "mesh_from_region", "every point of the curve in one place", "refused: ",
         setup=lambda: _curve("Dot", [(0, 0, 0)] * 4)),
    Case("mesh_not_flat", "mesh_from_region", "a curve out of any plane", "refused: plane",
         setup=lambda: _curve("Bent", _square(z=0.5))),
    Case("mesh_empty_curve", "mesh_from_region", "a curve without splines", "refused: ",
         setup=lambda: _curve("Empty", None)),
    Case("mesh_budget_over_limit", "mesh_from_region", "vertex_budget 2,000,001", "refused: limit",
         setup=lambda: _curve("Sq", _square()), kwargs={"method": "BUDGET", "vertex_budget": 2000001}),
    Case("mesh_density_huge", "mesh_from_region", "density 1e30", "refused: limit",
         setup=lambda: _curve("Sq", _square()), kwargs={"density": 1e30}),
    Case("mesh_density_nan", "mesh_from_region", "density NaN", "either",
         setup=lambda: _curve("Sq", _square()), kwargs={"density": float("nan")}),
    Case("mesh_crossing_exact", "mesh_from_region", "a figure eight with fill_crossings off", "refused: ",
         setup=_figure_eight, kwargs={"fill_crossings": False}),
    Case("mesh_good", "mesh_from_region", "a unit square (good)", "finished",
         setup=lambda: _curve("Sq", _square()), undo=True),
    Case("mesh_unicode_name", "mesh_from_region", "a curve named 'Ünïcødé 鳥'", "finished",
         setup=lambda: _curve("Ünïcødé 鳥", _square())),
    # mesh_from_image
    Case("image_empty_name", "mesh_from_image", "image ''", "refused: ", kwargs={"image": ""}),
    Case("image_unknown", "mesh_from_image", "an image name that does not exist", "refused: ",
         kwargs={"image": "nope"}),
    Case("image_missing_file", "mesh_from_image", "an image whose file is missing", "refused: pixels",
         setup=lambda: _missing_image("missing.png"), kwargs={"image": "missing.png"}),
    Case("image_corrupt_file", "mesh_from_image", "a corrupt PNG file by filepath", "refused: ",
         setup=_garbage_png, kwargs={"filepath": "//garbage.png"}),
    Case("image_1x1_grid", "mesh_from_image", "a 1 x 1 image, GRID", "finished",
         setup=lambda: _image("One", 1, 1), kwargs={"image": "One"}),
    Case("image_1x1_silhouette", "mesh_from_image", "a 1 x 1 image, SILHOUETTE", "refused: ",
         setup=lambda: _image("One", 1, 1), kwargs={"image": "One", "mode": "SILHOUETTE"}),
    Case("image_transparent_silhouette", "mesh_from_image", "a fully transparent image, SILHOUETTE",
         "refused: ", setup=lambda: _image("Clear", 16, 16, alpha=0.0), kwargs={"image": "Clear", "mode": "SILHOUETTE"}),
    Case("image_16bit_png", "mesh_from_image", "a 16-bit PNG with a non-ASCII path", "finished",
         setup=lambda: _image("Deep", 20, 10, path=_work_file("tief 鳥.png"), depth="16"),
         kwargs={"image": "tief 鳥.png", "mode": "SILHOUETTE"}, undo=True),
    Case("image_huge_columns", "mesh_from_image", "columns 10,000,000", "refused: ",
         setup=lambda: _image("Sq", 16, 16), kwargs={"image": "Sq", "columns": 10000000}),
    Case("image_size_nan", "mesh_from_image", "size NaN", "either",
         setup=lambda: _image("Sq", 16, 16), kwargs={"image": "Sq", "size": float("nan")}),
    # scissors_region
    Case("scissors_one_seed", "scissors_region", "one seed", "refused: ",
         setup=lambda: _image("Scan", 32, 32), kwargs={"image": "Scan", "seeds": _pixels([(3, 3)])}),
    Case("scissors_seed_outside", "scissors_region", "a seed outside the image", "refused: ",
         setup=lambda: _image("Scan", 32, 32), kwargs={"image": "Scan", "seeds": _pixels([(3, 3), (99, 99)])}),
    Case("scissors_nan_seed", "scissors_region", "a seed at NaN", "refused: ",
         setup=lambda: _image("Scan", 32, 32), kwargs={"image": "Scan", "seeds": _pixels([(3, 3), (float("nan"), 5)])}),
    # morph_images
    Case("morph_counts_differ", "morph_images", "3 points on A, 2 on B", "refused: ", setup=_two_images,
         kwargs={"image_a": "A", "image_b": "B", "points_a": _pixels([(3, 3), (20, 5), (10, 25)]),
                 "points_b": _pixels([(3, 3), (20, 5)])}),
    Case("morph_reversed_frames", "morph_images", "frame_end before frame_start", "refused: ", setup=_two_images,
         kwargs={"image_a": "A", "image_b": "B", "points_a": _pixels([(3, 3), (20, 5), (10, 25)]),
                 "points_b": _pixels([(4, 3), (21, 5), (10, 26)]), "frame_start": 10, "frame_end": 2}),
    Case("morph_nan_point", "morph_images", "a point at NaN", "refused: ", setup=_two_images,
         kwargs={"image_a": "A", "image_b": "B", "points_a": _pixels([(3, 3), (20, 5), (float("nan"), 25)]),
                 "points_b": _pixels([(4, 3), (21, 5), (10, 26)])}),
    Case("morph_points_run_empty", "morph_points_run", "no picked points", "refused: ", setup=_morph_setup),
    # region_boolean
    Case("boolean_one_selected", "region_boolean", "one region selected", "refused: ",
         setup=lambda: _select(_region())),
    Case("boolean_camera", "region_boolean", "a region and the camera selected", "refused: ",
         setup=lambda: _select(_region(), bpy.context.scene.camera)),
    Case("boolean_empty_intersection", "region_boolean", "INTERSECTION of two regions far apart", "refused: empty",
         setup=_two_far_apart_discs, kwargs={"operation": "INTERSECTION"}),
    Case("boolean_union_good", "region_boolean", "UNION of two regions (good)", "finished",
         setup=_two_far_apart_discs, undo=True),
    # handles
    Case("handle_nothing_selected", "add_handle", "Edit Mode with nothing selected", "refused: ",
         setup=lambda: _edit_region_with(lambda p: np.zeros(len(p), bool))),
    Case("handle_already_in_handle", "add_handle", "a vertex that is already in a handle", "refused: ",
         setup=lambda: _edit_region_with(lambda p: p[:, 0] < -0.3)),
    Case("handle_object_mode", "add_handle", "Object Mode", "refused: ", setup=lambda: _select(_region())),
    Case("handle_good", "add_handle", "Edit Mode with the middle selected (good)", "finished",
         setup=lambda: _edit_region_with(lambda p: np.abs(p[:, 0]) < 0.1), undo=True),
    Case("remove_handle_99", "remove_handle", "index 99", "refused: ", setup=lambda: _select(_region()),
         kwargs={"index": 99}),
    Case("remove_handle_good", "remove_handle", "the active handle (good)", "finished",
         setup=lambda: _select(_region()), undo=True),
    Case("rebind_deleted_objects", "rebind_handle", "the handle objects deleted", "either",
         setup=_delete_handle_objects),
    Case("feature_line_same", "feature_line_add", "start = end", "refused: ", setup=lambda: _select(_region()),
         kwargs={"start": 1, "end": 1}),
    Case("feature_line_99", "feature_line_add", "a handle index that does not exist", "refused: ",
         setup=lambda: _select(_region()), kwargs={"start": 0, "end": 99}),
    Case("feature_line_remove_99", "feature_line_remove", "index 99", "refused: ",
         setup=lambda: _select(_region()), kwargs={"index": 99}),
    # timing and poses
    Case("timing_no_keys", "timing_preset", "no selected keys", "refused: ", setup=lambda: _select(_region())),
    Case("timing_nan", "timing_preset", "x1 NaN on keyed handles", "either", setup=_keyed_handles,
         kwargs={"preset": "BEZIER", "x1": float("nan")}),
    Case("key_pose_no_handles", "key_pose", "the active object is the camera", "refused: ",
         setup=lambda: _select(bpy.context.scene.camera)),
    Case("key_pose_good", "key_pose", "a moved handle at frame 5 (good)", "finished",
         setup=_pose_to_key, undo=True, changes_frame=False),
    Case("delete_pose_key_none", "delete_pose_key", "no pose key at the frame", "refused: ",
         setup=lambda: _select(_region())),
    # bake
    Case("bake_reversed", "bake_deformation", "frame_start 10, frame_end 2", "refused: ",
         setup=lambda: _select(_region()), kwargs={"frame_start": 10, "frame_end": 2}),
    Case("bake_nan_handle", "bake_deformation", "a handle at NaN", "refused: frame", setup=_nan_handle),
    Case("bake_deleted_handles", "bake_deformation", "the handle objects deleted", "either",
         setup=_delete_handle_objects),
    Case("bake_good", "bake_deformation", "frames 1-3 (good)", "finished", setup=lambda: _select(_region()),
         kwargs={"frame_start": 1, "frame_end": 3}, undo=True, changes_frame=False),
    # references and particles
    Case("reference_unknown_image", "reference_add", "an image name that does not exist", "refused: ",
         setup=lambda: _select(_region()), kwargs={"image": "nope"}),
    Case("reference_camera_missing", "reference_add", "CAMERA projection with no scene camera", "refused: camera",
         setup=_no_camera, kwargs={"kind": "LINEAR", "projection": "CAMERA"}),
    Case("reference_ninth_uv_map", "reference_add", "a mesh that already has 8 UV maps", "refused: ",
         setup=_eight_uv_maps, kwargs={"image": "Ref"}),
    Case("reference_good", "reference_add", "a linear gradient on a region without references (good)", "finished",
         setup=lambda: (_region().livecanvas.references.clear(), _select(_region())), kwargs={"kind": "LINEAR"},
         undo=True),
    Case("reference_remove_99", "reference_remove", "index 99", "refused: ", setup=lambda: _select(_region()),
         kwargs={"index": 99}),
    Case("reference_project_none", "reference_project", "a region without references", "refused: ",
         setup=lambda: (_region().livecanvas.references.clear(), _select(_region()))),
    Case("particles_zero", "particle_pass_add", "count 0", "either", setup=lambda: _select(_region()),
         kwargs={"count": 0}),
    Case("particles_max", "particle_pass_add", "count 50,000,000 (the property's maximum)", "either",
         setup=lambda: _select(_region()), kwargs={"count": 50000000}),
    Case("particles_good", "particle_pass_add", "count 300 (good)", "finished", setup=lambda: _select(_region()),
         kwargs={"count": 300}, undo=True),
    Case("particle_remove_99", "particle_pass_remove", "index 99", "refused: ", setup=lambda: _select(_region()),
         kwargs={"index": 99}),
    # sources
    Case("draw_region_not_gp", "draw_region", "a mesh is active", "refused: ", setup=_gp_missing),
    Case("remesh_no_source", "remesh_from_source", "a region made from an image (no source)", "refused: source",
         setup=lambda: (_image("Sq", 16, 16), bpy.ops.livecanvas.mesh_from_image(image="Sq"))),
    Case("remesh_deleted_source", "remesh_from_source", "its source curve deleted", "refused: source",
         setup=_deleted_source),
]

BY_NAME = {case.name: case for case in CASES}
assert len(BY_NAME) == len(CASES), "case names must be unique"


def problems(case, code, output, result):
    """What is wrong with a case's run (empty: it passed), seen from the test."""
    where = f"{case.operator} ({case.condition})"
    if result is None:
        return [f"{where}: the Blender process ended with {code} without a result: {output[-1500:]}"]
    if "Traceback" in output:
        return [f"{where}: a traceback was printed: {output[output.index('Traceback'):][:1500]}"]
    outcome = result["outcome"]
    found = []
    if outcome == "FAIL":
        return [f"{where}: {result['message']}"]
    if case.expect.startswith("refused") and outcome != "refused":
        found.append(f"{where}: expected a refusal, got {outcome} ({result.get('message')})")
    if case.expect == "finished" and outcome != "finished":
        found.append(f"{where}: expected it to finish, got {outcome}: {result.get('message')}")
    if outcome == "refused":
        words = case.expect.split(":", 1)[1].strip() if case.expect.startswith("refused:") else ""
        if words and words not in result["message"]:
            found.append(f"{where}: the message {result['message']!r} does not say {words!r}")
        if not result["message"].strip() and not result.get("poll"):
            found.append(f"{where}: refused without a message")
        if not result["unchanged"]:
            found.append(f"{where}: refused, but the scene changed")
    if outcome == "finished" and result["render"] not in ("ok", "refused"):
        found.append(f"{where}: after it, F12 {result['render']}: {result.get('render_message')}")
    if outcome == "finished" and result.get("viewport") != "ok":
        found.append(f"{where}: after it, the viewport failed: {result.get('viewport_problem')}")
    return found

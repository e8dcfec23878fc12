import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402
import numpy as np  # noqa: E402
from mathutils import Matrix  # noqa: E402
import harness  # noqa: E402
from harness import add_handle, bar_region, make_active, ortho_camera, positions, render_exr  # noqa: E402


def update():
    # The first update moves the handle and lets the handler write; the second evaluates it.
    bpy.context.view_layer.update()
    bpy.context.view_layer.update()


def test_add_handle_makes_group_empty_and_shape_keys():
    obj = bar_region()
    empty, verts = add_handle(obj, lambda p: p[:, 0] < -1.8)
    handle = obj.livecanvas.handles[0]
    assert handle.vertex_group in obj.vertex_groups
    assert empty.type == "EMPTY" and empty.parent == obj
    rest = positions(obj, evaluated=False)
    assert np.allclose(np.array(empty.matrix_world.translation)[:2], rest[verts, :2].mean(axis=0), atol=1e-6)
    assert obj.data.shape_keys.key_blocks.keys() == ["Basis", "LiveCanvas"]


def test_translating_all_handles_moves_the_mesh_exactly():
    for kind in ("ARAP", "TPS", "FEATURE"):
        harness.fresh_scene()
        obj = bar_region(kind)
        left, _ = add_handle(obj, lambda p: p[:, 0] < -1.8)
        right, _ = add_handle(obj, lambda p: (p[:, 0] > 1.8) & (p[:, 1] > 0))
        mid, _ = add_handle(obj, lambda p: np.abs(p[:, 0]) < 0.15)
        rest = positions(obj)
        for h in (left, right, mid):
            h.location.x += 0.5
            h.location.y -= 0.25
        update()
        moved = positions(obj)
        assert np.allclose(moved - rest, [0.5, -0.25, 0.0], atol=1e-5), (kind, np.abs(moved - rest - [0.5, -0.25, 0]).max())


def test_single_handle_rotation_turns_the_mesh_rigidly():
    obj = bar_region()
    handle, verts = add_handle(obj, lambda p: p[:, 0] < -1.8)
    rest = positions(obj)
    pivot = np.array(handle.matrix_world.translation)
    handle.rotation_euler.z = math.pi / 2
    update()
    moved = positions(obj)
    expected = (rest - pivot) @ np.array([[0, 1, 0], [-1, 0, 0], [0, 0, 1]]) + pivot
    assert np.allclose(moved, expected, atol=1e-5)


def test_keyed_rotation_is_rigid_mid_tween_and_equals_the_solve():
    obj = bar_region()
    left, _ = add_handle(obj, lambda p: p[:, 0] < -1.8)
    right, rverts = add_handle(obj, lambda p: p[:, 0] > 1.8)
    for frame, angle in ((1, 0.0), (25, math.pi / 2)):
        right.rotation_euler.z = angle
        right.keyframe_insert("rotation_euler", index=2, frame=frame)
    scene = bpy.context.scene
    scene.frame_set(13)
    moved = positions(obj)
    rest = positions(obj, evaluated=False)
    # The right patch is turned by the interpolated angle, rigidly: its shape is kept.
    patch_rest, patch_now = rest[rverts, :2], moved[rverts, :2]
    d_rest = np.linalg.norm(patch_rest[:, None] - patch_rest[None], axis=2)
    d_now = np.linalg.norm(patch_now[:, None] - patch_now[None], axis=2)
    assert np.abs(d_rest - d_now).max() < 1e-5
    angle = right.matrix_world.to_euler().z
    assert 0.1 < angle < math.pi / 2 - 0.1
    # And the whole mesh equals a direct solve at the handle's frame-13 transform.
    from livecanvas import native
    from livecanvas.blender.mesh_data import handle_vertex_sets

    lc = native.module()
    mesh = obj.data
    mesh.calc_loop_triangles()
    tri = np.empty(len(mesh.loop_triangles) * 3, np.int32)
    mesh.loop_triangles.foreach_get("vertices", tri)
    d = lc.Deformer("ARAP", np.ascontiguousarray(rest[:, :2]), tri.reshape(-1, 3), handle_vertex_sets(obj))
    inv = obj.matrix_world.inverted()
    affines = []
    for h in obj.livecanvas.handles:
        t = (inv @ h.object.matrix_world) @ h.rest_matrix.inverted()
        affines.append([[t[0][0], t[0][1], t[0][3]], [t[1][0], t[1][1], t[1][3]]])
    expected = d.solve_transforms(np.array(affines))
    assert np.abs(moved[:, :2] - expected).max() < 1e-5


def test_broken_handles_report_and_keep_the_mesh():
    from livecanvas.blender import live_deform as deform
    from livecanvas.frame import deformation

    obj = bar_region()
    left, _ = add_handle(obj, lambda p: p[:, 0] < -1.8)
    right, _ = add_handle(obj, lambda p: p[:, 0] > 1.8)
    right.location.x += 1.0
    update()
    before = positions(obj)
    obj.vertex_groups.remove(obj.vertex_groups[obj.livecanvas.handles[1].vertex_group])
    right.location.x += 1.0
    update()
    assert "is missing" in deform.last_error(obj)
    assert np.allclose(positions(obj), before)  # nothing lost: the last good deformation stays
    bpy.data.objects.remove(left)
    update()
    assert "lost its handle object" in deform.last_error(obj)
    assert harness.expect_error  # the operator below reports in words too
    make_active(obj)
    obj.livecanvas.active_handle = 0
    assert bpy.ops.livecanvas.remove_handle() == {"FINISHED"}
    assert bpy.ops.livecanvas.remove_handle() == {"FINISHED"}
    update()
    rest = positions(obj, evaluated=False)
    assert np.allclose(positions(obj), rest)  # no handles: the mesh is at rest


def test_a_deleted_handle_empty_is_a_missing_handle_not_a_ghost():
    from livecanvas.blender import live_deform as deform

    ortho_camera(6.0)
    obj = bar_region()
    add_handle(obj, lambda p: p[:, 0] < -1.8)
    right, _ = add_handle(obj, lambda p: p[:, 0] > 1.8)
    right.location.x += 0.5
    update()
    make_active(right)
    assert bpy.ops.object.delete() == {"FINISHED"}  # the user deletes the Empty in the viewport
    update()
    assert "was deleted" in (deform.last_error(obj) or ""), deform.last_error(obj)
    harness.expect_error("was deleted", bpy.ops.render.render)


def test_feature_lines_choose_which_handles_drive_the_warp():
    from livecanvas.blender import live_deform as deform
    from livecanvas.frame import deformation

    obj = bar_region("FEATURE")
    add_handle(obj, lambda p: p[:, 0] < -1.8)
    mid, _ = add_handle(obj, lambda p: np.abs(p[:, 0]) < 0.15)
    right, _ = add_handle(obj, lambda p: p[:, 0] > 1.8)
    make_active(obj)
    harness.expect_error("two different handles", bpy.ops.livecanvas.feature_line_add, start=1, end=1)
    assert bpy.ops.livecanvas.feature_line_add(start=0, end=2) == {"FINISHED"}
    right.location.y += 0.5
    update()
    assert deform.last_error(obj) is None, deform.last_error(obj)
    assert deformation.cached(obj.as_pointer()).deformer.feature_lines == [(0, 2)]
    moved = positions(obj)
    assert moved[:, 1].max() > 0.9  # the right end rose with its handle
    assert bpy.ops.livecanvas.feature_line_remove() == {"FINISHED"}
    update()
    assert deformation.cached(obj.as_pointer()).deformer.feature_lines == [(0, 1), (1, 2)]


def test_edit_mode_leaves_the_mesh_alone_until_object_mode():
    obj = bar_region()
    left, _ = add_handle(obj, lambda p: p[:, 0] < -1.8)
    right, _ = add_handle(obj, lambda p: p[:, 0] > 1.8)
    make_active(obj)
    bpy.ops.object.mode_set(mode="EDIT")
    right.location.y += 0.5
    left.location.y += 0.5
    bpy.context.view_layer.update()
    bpy.ops.object.mode_set(mode="OBJECT")
    update()
    rest = positions(obj, evaluated=False)
    assert np.allclose(positions(obj) - rest, [0.0, 0.5, 0.0], atol=1e-5)  # caught up on leaving


def test_rest_pose_edits_are_picked_up_though_the_rest_is_cached():
    # The per-frame path keeps the rest pose it read; changing the Basis, from Edit Mode or a
    # script, must still reach the next solve.
    obj = bar_region()
    left, _ = add_handle(obj, lambda p: p[:, 0] < -1.8)
    right, _ = add_handle(obj, lambda p: p[:, 0] > 1.8)
    right.location.x += 0.3
    update()
    before = positions(obj)
    basis = obj.data.shape_keys.reference_key
    co = np.empty(len(basis.data) * 3, dtype=np.float32)
    basis.data.foreach_get("co", co)
    basis.data.foreach_set("co", (co.reshape(-1, 3) + [0.0, 1.0, 0.0]).ravel())
    obj.data.update()
    update()
    # Every vertex, handle ones included, rests 1 higher: the deformation moves up by 1.
    assert np.allclose(positions(obj) - before, [0.0, 1.0, 0.0], atol=1e-5)
    right.location.x += 0.3  # and the following drags solve from the new rest too
    update()
    moved = positions(obj)
    assert moved[:, 1].min() > before[:, 1].min() + 0.9


def test_vertex_in_two_handles_is_refused():
    obj = bar_region()
    add_handle(obj, lambda p: p[:, 0] < -1.8)
    make_active(obj)
    obj.data.vertices.foreach_set("select", positions(obj, evaluated=False)[:, 0] < -1.5)
    obj.data.polygons.foreach_set("select", np.zeros(len(obj.data.polygons), bool))
    bpy.ops.object.mode_set(mode="EDIT")
    harness.expect_error("already belongs to handle", bpy.ops.livecanvas.add_handle)
    bpy.ops.object.mode_set(mode="OBJECT")


def test_timing_presets_shape_the_tween():
    from livecanvas.core.timing import PRESETS, evaluate

    empty = bpy.data.objects.new("E", None)
    bpy.context.scene.collection.objects.link(empty)
    for frame, x in ((1, 0.0), (25, 10.0)):
        empty.location.x = x
        empty.keyframe_insert("location", index=0, frame=frame)
    make_active(empty)
    fc = harness.animated_fcurves(empty)[0]
    for k in fc.keyframe_points:
        k.select_control_point = True
    assert bpy.ops.livecanvas.timing_preset(preset="EASE_IN_OUT") == {"FINISHED"}
    x1, y1, x2, y2 = PRESETS["EASE_IN_OUT"]
    for frame in (4, 7, 13, 19):
        expected = 10 * evaluate(x1, y1, x2, y2, (frame - 1) / 24)
        assert abs(fc.evaluate(frame) - expected) < 0.02, (frame, fc.evaluate(frame), expected)
    assert bpy.ops.livecanvas.timing_preset(preset="CONSTANT") == {"FINISHED"}
    assert fc.evaluate(20) == 0.0
    assert bpy.ops.livecanvas.timing_preset(preset="LINEAR") == {"FINISHED"}
    assert abs(fc.evaluate(7) - 2.5) < 1e-6
    for k in fc.keyframe_points:
        k.select_control_point = False
    harness.expect_error("no selected keys", bpy.ops.livecanvas.timing_preset, preset="LINEAR")


def test_pose_keys_key_and_remove_every_handle_at_once():
    obj = bar_region()
    left, _ = add_handle(obj, lambda p: p[:, 0] < -1.8)
    right, _ = add_handle(obj, lambda p: p[:, 0] > 1.8)
    right.rotation_mode = "QUATERNION"
    make_active(obj)
    scene = bpy.context.scene
    scene.frame_set(1)
    assert bpy.ops.livecanvas.key_pose() == {"FINISHED"}
    scene.frame_set(11)
    x0 = right.location.x
    right.location.x += 1.0
    left.scale = (1.5, 1.5, 1.5)
    assert bpy.ops.livecanvas.key_pose() == {"FINISHED"}
    for handle, rotation in ((left, "rotation_euler"), (right, "rotation_quaternion")):
        curves = harness.animated_fcurves(handle)
        paths = {(c.data_path, c.array_index) for c in curves}
        expected = {(p, i) for p in ("location", "scale") for i in range(3)} | {
            (rotation, i) for i in range(4 if rotation == "rotation_quaternion" else 3)}
        assert paths == expected, paths
        assert all(sorted(k.co[0] for k in c.keyframe_points) == [1.0, 11.0] for c in curves)
        assert all(c.group is not None and c.group.name == obj.name for c in curves)
    scene.frame_set(6)
    update()
    assert 0.0 < right.location.x - x0 < 1.0, "the tween is between the two poses"
    scene.frame_set(11)
    assert bpy.ops.livecanvas.delete_pose_key() == {"FINISHED"}
    assert all(len(c.keyframe_points) == 1 for c in harness.animated_fcurves(right))
    harness.expect_error("has no pose key at frame 11", bpy.ops.livecanvas.delete_pose_key)
    bpy.context.view_layer.objects.active = left
    assert not bpy.ops.livecanvas.key_pose.poll(), "a handle Empty is not a region"


def test_bake_deformation_into_keyed_shape_keys():
    obj = bar_region()
    add_handle(obj, lambda p: p[:, 0] < -1.8)
    right, _ = add_handle(obj, lambda p: p[:, 0] > 1.8)
    for frame, y in ((1, 0.0), (3, 1.0)):
        right.location.y = y
        right.keyframe_insert("location", index=1, frame=frame)
    scene = bpy.context.scene
    scene.frame_set(2)
    live = positions(obj)
    make_active(obj)
    assert bpy.ops.livecanvas.bake_deformation(frame_start=1, frame_end=3) == {"FINISHED"}
    assert obj.livecanvas.deformer == "NONE"
    names = obj.data.shape_keys.key_blocks.keys()
    assert names == ["Basis", "LiveCanvas_0001", "LiveCanvas_0002", "LiveCanvas_0003"], names
    scene.frame_set(1)
    scene.frame_set(2)
    assert np.allclose(positions(obj), live, atol=1e-5)


def test_fold_free_unfolds_a_hard_bend_and_the_panel_counts_inverted_triangles():
    from livecanvas.blender import live_deform
    obj = bar_region()
    left, _ = add_handle(obj, lambda p: p[:, 0] < -1.8)
    right, _ = add_handle(obj, lambda p: p[:, 0] > 1.8)
    triangles = np.array([list(t.vertices) for t in obj.data.loop_triangles])

    def smallest_ratio():
        rest, now = positions(obj, evaluated=False), positions(obj)
        def area(p):
            a, b, c = p[triangles[:, 0], :2], p[triangles[:, 1], :2], p[triangles[:, 2], :2]
            return (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
        return (area(now) / area(rest)).min()

    # The bar's end swung round over its own middle: a joint bent past what the two steps hold.
    for x, y, turn in ((2.0, 1.0, 120), (1.0, 0.5, 90), (-1.0, 0.3, 180)):
        right.location.x, right.location.y, right.rotation_euler.z = x, y, math.radians(turn)
        obj.livecanvas.fold_free = False
        update()
        folded = live_deform.inverted_triangles(obj)
        assert folded > 0 and smallest_ratio() < 0, (x, y, turn, folded)
        # The viewport tints exactly those triangles.
        from livecanvas.blender import fold_overlay
        from livecanvas.frame import deformation
        assert len(fold_overlay.inverted_triangles(deformation.cached(obj.as_pointer()))) == folded
        obj.livecanvas.fold_free = True
        update()
        assert live_deform.inverted_triangles(obj) == 0 and smallest_ratio() > 0, (x, y, turn, smallest_ratio())
    # A render of the folded pose says so, once per object, with the fix.
    from livecanvas.frame import render as frame_render
    ortho_camera(8.0)
    obj.livecanvas.fold_free = False
    update()
    warnings = frame_render.render_layers(harness.frame_snapshot(64, 64)).warnings
    assert any("triangles turned inside out at frame 1; ARAP's Fold-Free" in w for w in warnings), warnings
    obj.livecanvas.fold_free = True
    update()
    assert not frame_render.render_layers(harness.frame_snapshot(64, 64)).warnings
    # A rigid move of both handles is still exact with fold-free on.
    right.location.x, right.location.y, right.rotation_euler.z = 2.0, 0.0, 0.0
    update()
    rest = positions(obj)
    for h in (left, right):
        h.location.x += 0.25
    update()
    assert np.allclose(positions(obj) - rest, [0.25, 0.0, 0.0], atol=1e-5)


def test_a_handle_carried_by_another_object_drives_the_region_live_and_in_renders():
    # A character's parts: the handle of one region parented to another object (a paw's handle
    # carried by a body, an arm), keeping where it is.
    from livecanvas.frame import deformation
    obj = bar_region()
    add_handle(obj, lambda p: p[:, 0] < -1.8)
    right, _ = add_handle(obj, lambda p: p[:, 0] > 1.8)
    carrier = bpy.data.objects.new("Carrier", None)
    bpy.context.scene.collection.objects.link(carrier)
    carrier.location = (1.0, 0.0, 0.0)
    update()
    world = right.matrix_world.copy()
    right.parent, right.matrix_parent_inverse = carrier, carrier.matrix_world.inverted()
    right.matrix_world = world
    update()
    rest = positions(obj)
    tip = rest[:, 0] > 1.8
    carrier.location.y += 0.5
    update()
    moved = positions(obj)
    assert np.allclose(moved[tip] - rest[tip], [0.0, 0.5, 0.0], atol=1e-5)
    # The region moved on its own: the carried handle stays where its carrier holds it.
    obj.location.x += 1.0
    update()
    live = positions(obj)
    assert np.allclose(live[tip] - rest[tip], [-1.0, 0.5, 0.0], atol=1e-5)
    # A render solves the same from its own snapshot.
    ortho_camera(8.0)
    snap = next(o for o in harness.frame_snapshot(64, 64).objects if o.name == obj.name)
    assert np.allclose(deformation.deformed_positions(snap), live, atol=1e-5)


def test_render_computes_deformation_from_the_frame_alone():
    directory = harness.tmp_dir()
    ortho_camera(8.0)
    scene = bpy.context.scene
    scene.render.film_transparent = True
    obj = bar_region()
    left, _ = add_handle(obj, lambda p: p[:, 0] < -1.8)
    right, _ = add_handle(obj, lambda p: p[:, 0] > 1.8)
    for h in (left, right):
        y0 = h.location.y  # the handle's rest position: keys move it up by 2 over the shot
        for frame, y in ((1, y0), (25, y0 + 2.0)):
            h.location.y = y
            h.keyframe_insert("location", index=1, frame=frame)
        for fc in harness.animated_fcurves(h):
            for k in fc.keyframe_points:
                k.interpolation = "LINEAR"
    scene.frame_set(1)  # the live shape key now holds frame 1
    scene.render.image_settings.file_format = "OPEN_EXR"
    scene.render.filepath = os.path.join(directory, "f_")
    blend = os.path.join(directory, "deform.blend")
    bpy.ops.wm.save_as_mainfile(filepath=blend)
    proc = subprocess.run(harness.blender_command() + ["-b", blend, "-f", "13"], env=harness.farm_env(), capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout[-2000:]
    image = bpy.data.images.load(os.path.join(directory, "f_0013.exr"))
    px = np.empty(200 * 200 * 4, np.float32)
    image.pixels.foreach_get(px)
    alpha = px.reshape(200, 200, 4)[:, :, 3]
    y = np.mgrid[0:200, 0:200][0] + 0.5
    cy = (alpha * y).sum() / alpha.sum()
    rows = np.flatnonzero(alpha.max(axis=1) > 0.5)
    assert abs(cy - (100 + 25 * 1.0)) < 0.1, (cy, rows.min(), rows.max(), alpha.sum())  # both ends up by 1 unit at frame 13 (25 px per unit)


harness.run(globals())

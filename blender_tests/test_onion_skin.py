"""Onion skinning: the handles' animation evaluated at other frames without changing the scene's
frame, to the bit, and ghosts that are the deformation a render of their frame uses."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402
import numpy as np  # noqa: E402
from mathutils import Quaternion  # noqa: E402

import harness  # noqa: E402
from harness import add_handle, bar_region, make_active, ortho_camera  # noqa: E402


def empty(name, rotation_mode="XYZ"):
    e = bpy.data.objects.new(name, None)
    bpy.context.scene.collection.objects.link(e)
    e.rotation_mode = rotation_mode
    return e


def key(obj, frame, location, angle, scale):
    obj.location = location
    if obj.rotation_mode == "QUATERNION":
        obj.rotation_quaternion = Quaternion((0.2, 0.3, 1.0), angle)
    elif obj.rotation_mode == "AXIS_ANGLE":
        obj.rotation_axis_angle = (angle, 0.2, 0.3, 1.0)
    else:
        obj.rotation_euler = (0.1, 0.2, angle)
    obj.scale = scale
    path = {"QUATERNION": "rotation_quaternion", "AXIS_ANGLE": "rotation_axis_angle"}.get(obj.rotation_mode,
                                                                                          "rotation_euler")
    for p in ("location", path, "scale"):
        obj.keyframe_insert(p, frame=frame)


def test_keyed_matrices_at_other_frames_are_blenders_to_the_bit():
    from livecanvas.blender import handle_animation
    from livecanvas.core.planar import matrix_array

    scene = bpy.context.scene
    root = empty("Root")
    key(root, 1, (0, 0, 0.1), 0.0, (1, 1, 1))
    key(root, 20, (3.3, 1.6, 0.1), 1.234, (1.7, 1.7, 1))
    objects = [root]
    for n, mode in enumerate(("ZXY", "QUATERNION", "AXIS_ANGLE", "YXZ")):
        obj = empty(f"H{n}", mode)
        scene.frame_set(1)
        obj.parent = objects[-1]
        obj.matrix_parent_inverse = objects[-1].matrix_world.inverted()
        obj.delta_location = (0.1 * n, 0.0, 0.0)
        obj.delta_scale = (1.0, 1.0 + 0.1 * n, 1.0)
        key(obj, 1, (1.0, 1.0, 0.0), 0.3 * n, (0.9, 1.1, 1.0))
        key(obj, 13, (-2.0, 0.5, 0.0), 2.1 - n, (1.2, 0.8, 1.0))
        objects.append(obj)
    scene.frame_set(7)
    mine = {f: [handle_animation.matrix_world_at(o, f) for o in objects] for f in range(0, 25)}
    assert scene.frame_current == 7, "evaluating other frames must not change the scene's frame"
    for f, matrices in mine.items():
        scene.frame_set(f)
        for obj, matrix in zip(objects, matrices):
            blender = matrix_array(obj.matrix_world)
            if obj.name in ("H2", "H3"):  # under an axis-angle rotation: to rounding, not to the bit
                assert np.allclose(matrix, blender, rtol=0, atol=1e-5), (f, obj.name)
            else:
                assert np.array_equal(matrix, blender), (f, obj.name)
    assert handle_animation.uncovered(objects[-1]) is None
    objects[2].constraints.new("COPY_LOCATION")
    assert handle_animation.uncovered(objects[-1]) == "a constraint on 'H1'"


def posed_bar():
    """A bar whose two handles are keyed at frames 1, 11 and 21 (pose keys)."""
    ortho_camera(6.0)
    obj = bar_region()
    left, _ = add_handle(obj, lambda p: p[:, 0] < -1.8)
    right, _ = add_handle(obj, lambda p: p[:, 0] > 1.8)
    make_active(obj)
    scene = bpy.context.scene
    for frame, (y, angle) in ((1, (0.0, 0.0)), (11, (0.6, 0.4)), (21, (-0.5, -0.3))):
        scene.frame_set(frame)
        right.location.y = y
        right.rotation_euler.z = angle
        assert bpy.ops.livecanvas.key_pose() == {"FINISHED"}
    return obj, right


def test_a_ghost_is_the_deformation_a_render_of_its_frame_uses():
    from livecanvas.blender import onion_skin
    from livecanvas.frame import deformation, snapshot_file

    obj, _ = posed_bar()
    scene = bpy.context.scene
    onion = scene.livecanvas.onion
    onion.use, onion.mode, onion.before, onion.after = True, "KEYFRAMES", 1, 1
    scene.frame_set(11)
    shown = onion_skin.ghosts(scene, obj)
    assert scene.frame_current == 11
    assert [(frame, before) for frame, before, *_ in shown] == [(1.0, True), (21.0, False)]
    local = {frame: onion_skin.ghost_positions(obj, frame) for frame, *_ in shown}
    for frame in (1, 21):
        scene.frame_set(frame)
        folder = os.path.join(harness.tmp_dir(), f"f{frame}")
        os.environ["LIVECANVAS_SAVE_SNAPSHOT"] = folder
        try:
            harness.render_exr(os.path.join(folder, "frame.exr"))
        finally:
            del os.environ["LIVECANVAS_SAVE_SNAPSHOT"]
        (item,) = snapshot_file.load(os.path.join(folder, f"frame_{frame:04d}.npz")).objects
        assert np.array_equal(deformation.deformed_positions(item), local[float(frame)]), frame
    assert not np.allclose(local[1.0], local[21.0])


def test_ghosts_are_kept_until_a_key_changes():
    from livecanvas.blender import onion_skin

    obj, right = posed_bar()
    scene = bpy.context.scene
    onion = scene.livecanvas.onion
    onion.use, onion.mode, onion.before, onion.after, onion.step = True, "FRAMES", 3, 3, 2
    scene.frame_set(11)
    first = onion_skin.ghosts(scene, obj)
    assert [frame for frame, *_ in first] == [9, 7, 5, 13, 15, 17]
    assert [round(o, 3) for _, _, o, _, _ in first[:3]] == [0.5, 0.333, 0.167], "further ghosts fade"
    again = onion_skin.ghosts(scene, obj)
    assert all(a[3] is b[3] for a, b in zip(first, again)), "a redraw reuses the kept ghosts"
    curve = [c for c in harness.animated_fcurves(right) if c.data_path == "location" and c.array_index == 1][0]
    curve.keyframe_points[2].co[1] += 0.5  # the key at frame 21 moves
    curve.update()
    moved = onion_skin.ghosts(scene, obj)
    assert not np.array_equal(moved[-1][3], first[-1][3]), "a changed key changes the ghosts"


def test_on_twos_pairs_of_frames_render_the_same_bytes():
    from livecanvas.blender import onion_skin

    obj, right = posed_bar()
    obj.livecanvas.style = "DOTS"
    assert bpy.ops.livecanvas.particle_pass_add(distribution="BLUE_NOISE", count=800, seed=2) == {"FINISHED"}
    obj.livecanvas.stroke.boil = 1  # boil too changes only on the hold
    obj.livecanvas.hold = 2
    scene = bpy.context.scene
    scene.frame_start = 1
    frames = {}
    for frame in (3, 4, 5):
        scene.frame_set(frame)
        frames[frame] = harness.render_exr(os.path.join(harness.tmp_dir(), f"hold{frame}.exr"))
        if frame == 4:
            live = harness.positions(obj)
    assert np.array_equal(frames[3], frames[4]), "frame 4 shows frame 3's drawing on twos"
    assert (frames[5] != frames[4]).any(axis=2).sum() > 50, "frame 5 is the next drawing"
    scene.frame_set(3)
    assert np.allclose(harness.positions(obj), live, atol=1e-6), "the live mesh holds too"
    assert np.array_equal(onion_skin.ghost_positions(obj, 4), onion_skin.ghost_positions(obj, 3))


harness.run(globals())

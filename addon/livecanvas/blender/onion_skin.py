"""Onion skinning (thesis §4.3): a 3D View overlay that draws each region as its handles deform
it at neighbouring frames, before and after the current one, the way Grease Pencil does.

A ghost comes from the handles' animation at its frame, evaluated without changing the scene's
frame (handle_animation.py: keyed transforms and parenting), solved by the same kept deformer
as renders (frame/deformation.py), so a ghost at frame f is the deformation a render of frame f
uses. Ghosts are kept until the animation, the handles, the deformer settings or the rest pose
change; only their drawing is repeated on a redraw.
"""
import hashlib

import bpy
import numpy as np

from ..core.errors import LiveCanvasError
from ..core.onion import ghost_frames, ghost_opacity
from ..core.timing import held_frame
from ..frame.cache import BoundedCache
from . import handle_animation, live_deform, mesh_data
from .compat import gpu_drawing
from .compat.fcurves import animated_fcurves

# (region pointer, frame, animation digest, deformer signature, rest digest) → (V, 3) float32
# world positions of the ghost.
_ghosts = BoundedCache("onion ghosts", max_bytes=256 << 20)
_batches = BoundedCache("onion batches", max_bytes=256 << 20, max_entries=64, size=lambda entry: entry[1])


def _animated_objects(region):
    """The region, its handle objects, and their parents: whatever moves a ghost."""
    objects, todo = [], [region] + [h.object for h in region.livecanvas.handles if h.object is not None]
    while todo:
        obj = todo.pop(0)
        if obj is not None and obj not in objects:
            objects.append(obj)
            todo.append(obj.parent)
    return objects


def _fcurve_bytes(digest, fcurve):
    digest.update(f"{fcurve.data_path}[{fcurve.array_index}] {fcurve.extrapolation} {fcurve.mute} "
                  f"{len(fcurve.modifiers)}".encode())
    points = fcurve.keyframe_points
    for name in ("co", "handle_left", "handle_right"):
        values = np.empty(len(points) * 2, np.float32)
        points.foreach_get(name, values)
        digest.update(values.tobytes())
    for name, kind in (("interpolation", np.int32), ("easing", np.int32), ("back", np.float32),
                       ("amplitude", np.float32), ("period", np.float32)):
        values = np.empty(len(points), kind)
        points.foreach_get(name, values)
        digest.update(values.tobytes())


def animation_digest(region):
    """What the ghosts' positions depend on besides the rest pose and the deformer: every key,
    and the fixed transforms, of the region, its handles and their parents."""
    digest = hashlib.blake2b(digest_size=16)
    for obj in _animated_objects(region):
        digest.update(obj.name.encode())
        for path in ("location", "rotation_euler", "rotation_quaternion", "rotation_axis_angle", "scale",
                     "delta_location", "delta_rotation_euler", "delta_rotation_quaternion", "delta_scale"):
            digest.update(np.asarray(getattr(obj, path), np.float32).tobytes())
        digest.update(obj.rotation_mode.encode())
        digest.update(np.asarray([list(r) for r in obj.matrix_parent_inverse], np.float32).tobytes())
        for fcurve in animated_fcurves(obj):
            _fcurve_bytes(digest, fcurve)
    for handle in region.livecanvas.handles:
        digest.update(np.asarray([list(r) for r in handle.rest_matrix], np.float32).tobytes())
    return digest.digest()


def keyframes(region, selected_only=False):
    """Sorted frames at which the region or its handles have a key (selected ones only)."""
    frames = set()
    for obj in _animated_objects(region):
        for fcurve in animated_fcurves(obj):
            frames.update(k.co[0] for k in fcurve.keyframe_points if k.select_control_point or not selected_only)
    return sorted(frames)


def ghost_positions(region, frame, signature=None, rest=None):
    """(V, 3) float64 local positions of the region as deformed at frame: what a render of that
    frame solves (on holds: of the frame whose drawing it shows). signature, rest: the region's,
    when the caller has read them already."""
    frame = held_frame(frame, bpy.context.scene.frame_start, region.livecanvas.hold)
    signature = mesh_data.deformer_signature(region) if signature is None else signature
    rest = mesh_data.rest_positions_f32(region.data) if rest is None else rest
    return live_deform.prepared_for(region, signature, rest).solve_f64(handle_animation.handle_affines_at(region, frame))


def ghosts(scene, region):
    """[(frame, before, opacity, (V, 3) float32 world positions)] of the region's ghosts."""
    onion = scene.livecanvas.onion
    keys = keyframes(region, onion.mode == "SELECTED") if onion.mode != "FRAMES" else []
    wanted = ghost_frames(scene.frame_current, onion.mode, onion.before, onion.after, onion.step, keys)
    if not wanted:
        return []
    signature = mesh_data.deformer_signature(region)
    rest = mesh_data.rest_positions_f32(region.data)
    base = (region.as_pointer(), animation_digest(region), signature,
            hashlib.blake2b(rest.tobytes(), digest_size=16).digest())
    out = []
    for frame, before, distance in wanted:
        key = base + (frame,)
        world = _ghosts.get(key)
        if world is None:
            local = ghost_positions(region, frame, signature, rest)
            matrix = handle_animation.matrix_world_at(region, held_frame(frame, scene.frame_start,
                                                                         region.livecanvas.hold))
            world = _ghosts.put(key, (local @ matrix[:3, :3].T + matrix[:3, 3]).astype(np.float32))
        count = onion.before if before else onion.after
        out.append((frame, before, ghost_opacity(onion.opacity, distance, count, onion.use_fade), world, key))
    return out


def _edges(region, outline):
    triangles = mesh_data.triangles(region.data)
    edges = np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]])
    edges.sort(axis=1)
    unique, counts = np.unique(edges, axis=0, return_counts=True)
    return triangles, (unique[counts == 1] if outline else unique)


def _draw_region(scene, region):
    onion = scene.livecanvas.onion
    try:
        shown = ghosts(scene, region)
    except (LiveCanvasError, ValueError):  # a broken handle: the live deformation says why
        return
    triangles = edges = None
    for frame, before, opacity, world, key in shown:
        colour = tuple(onion.color_before if before else onion.color_after)
        entry = _batches.get(key + (onion.draw,))
        if entry is None:
            if triangles is None:
                triangles, edges = _edges(region, onion.draw != "WIRE")
            entry = _batches.put(key + (onion.draw,), (gpu_drawing.batches(world, triangles, edges, onion.draw == "FILL"),
                                                       world.nbytes * 2))
        gpu_drawing.draw(entry[0], colour, opacity)


def draw_overlay():
    """The SpaceView3D draw handler (POST_VIEW): ghosts of every visible region that has them."""
    context = bpy.context
    scene = context.scene
    if scene is None or not scene.livecanvas.onion.use or context.mode != "OBJECT":
        return
    gpu_drawing.begin()
    try:
        for obj in context.visible_objects:
            if (obj.type == "MESH" and obj.livecanvas.is_region and obj.livecanvas.use_onion_skin
                    and mesh_data.has_deformation(obj)):
                _draw_region(scene, obj)
    finally:
        gpu_drawing.end()


_handle = []


def register():
    if not _handle and not bpy.app.background:
        _handle.append(bpy.types.SpaceView3D.draw_handler_add(draw_overlay, (), "WINDOW", "POST_VIEW"))


def unregister():
    while _handle:
        bpy.types.SpaceView3D.draw_handler_remove(_handle.pop(), "WINDOW")

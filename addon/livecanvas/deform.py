"""Live deformation: handle transforms → native deformer → the mesh's "LiveCanvas" shape key.

The rest mesh is the Basis shape key; the deformed positions go into a shape key named
"LiveCanvas" (value 1), so the evaluated mesh — viewport, Workbench, EEVEE, exporters — holds
the deformation after `scene.frame_set(f)` or while a handle is dragged. During a render
nothing is written: the render engine calls `deformed_positions` itself with the render's
depsgraph.

Precomputed deformers are cached per object and rebuilt only when the rest mesh, the handles
or the deformer settings change. Which vertices a handle's group holds is read when the
deformer is rebuilt: after reassigning group members, press Re-bind.
"""
import hashlib

import bpy
import numpy as np

from .core.errors import LiveCanvasError
from .core.handle_math import local_affine, stack_affines
from .engine import native
from .core.planar import matrix_array

SHAPE_KEY = "LiveCanvas"

_cache = {}        # original object pointer → _Prepared
_written = {}      # original object pointer → bytes of the last positions written
_errors = {}       # original object name → message of the last failure
_rendering = False
_just_written = set()  # pointers of the objects, meshes and keys our last write touched


def invalidate():
    _cache.clear()
    _written.clear()


def refresh(obj):
    """Forget precomputed deformers and re-evaluate obj, so a settings or handle change shows
    at once instead of at the next handle move."""
    invalidate()
    _just_written.clear()
    obj.update_tag()


def last_error(obj):
    return _errors.get(obj.name)


def has_deformation(obj):
    settings = obj.livecanvas
    return obj.type == "MESH" and settings.is_region and settings.deformer != "NONE" and len(settings.handles) > 0


def rest_positions(mesh):
    """(V, 3) rest positions: the Basis shape key when there is one, else the vertices."""
    source = mesh.shape_keys.reference_key.data if mesh.shape_keys else mesh.vertices
    co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)  # Blender's own type: a bulk copy
    source.foreach_get("co", co)
    return co.reshape(-1, 3).astype(np.float64)


def handle_vertex_sets(obj):
    """Vertex indices of each handle's group, in handle order (LiveCanvasError when broken)."""
    groups = {g.name: g.index for g in obj.vertex_groups}
    wanted = {}
    for i, handle in enumerate(obj.livecanvas.handles):
        if handle.object is None:
            raise LiveCanvasError(f"handle {i} ('{handle.vertex_group}') has lost its handle object; re-bind or remove it")
        if handle.vertex_group not in groups:
            raise LiveCanvasError(f"handle {i}: vertex group '{handle.vertex_group}' is missing (renamed or deleted?)")
        wanted[groups[handle.vertex_group]] = i
    members = [[] for _ in obj.livecanvas.handles]
    for v in obj.data.vertices:
        for g in v.groups:
            if g.group in wanted and g.weight > 0.0:
                members[wanted[g.group]].append(v.index)
    for i, m in enumerate(members):
        if not m:
            raise LiveCanvasError(f"handle {i} ('{obj.livecanvas.handles[i].vertex_group}') has no vertices")
    return [np.array(m, dtype=np.int32) for m in members]


def _triangles(mesh):
    mesh.calc_loop_triangles()
    tri = np.empty(len(mesh.loop_triangles) * 3, dtype=np.int32)
    mesh.loop_triangles.foreach_get("vertices", tri)
    return tri.reshape(-1, 3)


class _Prepared:
    """A precomputed deformer and what it was built from."""

    def __init__(self, signature, digest, deformer):
        self.signature, self.digest, self.deformer = signature, digest, deformer
        self.last_input = None   # (rest digest, handle maps) of the last solve
        self.last_output = None


def _signature(obj):
    """What, besides the rest positions, a precomputed deformer depends on. Cheap to compute:
    the vertex-group scan and triangulation only run when this or the rest pose changes."""
    mesh, s = obj.data, obj.livecanvas
    groups = obj.vertex_groups
    handles = tuple((h.vertex_group, groups[h.vertex_group].index if h.vertex_group in groups else -1,
                     h.object.name if h.object else None) for h in s.handles)
    lines = tuple((l.start, l.end) for l in s.feature_lines)
    return (len(mesh.vertices), len(mesh.polygons), len(mesh.loops), handles, s.deformer, s.tps_regularization,
            s.feature_a, s.feature_b, s.feature_p, s.feature_uniform_scale, lines)


def _prepare(obj, rest, triangles=None):
    signature = _signature(obj)
    digest = hashlib.blake2b(np.ascontiguousarray(rest).tobytes(), digest_size=16).digest()
    cached = _cache.get(obj.as_pointer())
    if cached is not None and cached.signature == signature and cached.digest == digest:
        return cached
    s = obj.livecanvas
    tris = _triangles(obj.data) if triangles is None else triangles
    deformer = native().Deformer(
        s.deformer, np.ascontiguousarray(rest[:, :2]), tris, handle_vertex_sets(obj),
        tps_regularization=s.tps_regularization, feature_a=s.feature_a, feature_b=s.feature_b,
        feature_p=s.feature_p, feature_uniform_scale=s.feature_uniform_scale,
        feature_lines=[(l.start, l.end) for l in s.feature_lines])
    prepared = _Prepared(signature, digest, deformer)
    _cache[obj.as_pointer()] = prepared
    return prepared


def handle_affines(obj, depsgraph):
    """(H, 2, 3) handle maps rest → now in the object's local XY, from evaluated transforms."""
    obj_matrix = matrix_array(obj.evaluated_get(depsgraph).matrix_world)
    affines = []
    for i, handle in enumerate(obj.livecanvas.handles):
        if handle.object is None:
            raise LiveCanvasError(f"handle {i} ('{handle.vertex_group}') has lost its handle object; re-bind or remove it")
        current = matrix_array(handle.object.evaluated_get(depsgraph).matrix_world)
        rest = matrix_array(handle.rest_matrix)
        affines.append(local_affine(obj_matrix, current, rest))
    return stack_affines(affines)


def deformed_positions(obj, depsgraph, triangles=None):
    """(V, 3) deformed positions of an original object's mesh at the depsgraph's frame."""
    rest = rest_positions(obj.data)
    affines = handle_affines(obj, depsgraph)
    prepared = _prepare(obj, rest, triangles)
    key = (prepared.digest, affines.tobytes())
    if prepared.last_input == key:  # e.g. the update our own shape-key write triggered
        return prepared.last_output.copy()
    out = rest.copy()
    out[:, :2] = prepared.deformer.solve_transforms(affines)
    prepared.last_input, prepared.last_output = key, out
    return out.copy()


def ensure_shape_keys(obj):
    """Basis (the rest pose) and the "LiveCanvas" key that holds the deformation."""
    if obj.data.shape_keys is None:
        obj.shape_key_add(name="Basis", from_mix=False)
    key = obj.data.shape_keys.key_blocks.get(SHAPE_KEY)
    if key is None:
        key = obj.shape_key_add(name=SHAPE_KEY, from_mix=False)
        key.value = 1.0
    return key


def update_object(obj, depsgraph):
    """Writes the deformation of one object into its shape key; returns True if it changed."""
    try:
        positions = deformed_positions(obj, depsgraph)
    except (LiveCanvasError, ValueError) as error:
        if _errors.get(obj.name) != str(error):
            print(f"LiveCanvas: '{obj.name}': {error}")
        _errors[obj.name] = str(error)
        return False
    _errors.pop(obj.name, None)
    flat = positions.astype(np.float32).ravel()
    data = flat.tobytes()
    if _written.get(obj.as_pointer()) == data:
        return False
    key = ensure_shape_keys(obj)
    key.data.foreach_set("co", flat)
    obj.data.update()
    _written[obj.as_pointer()] = data
    _just_written.update((obj.as_pointer(), obj.data.as_pointer(), obj.data.shape_keys.as_pointer()))
    return True


def _only_our_write(depsgraph):
    """True when an update carries nothing but the geometry our last write changed: nothing a
    deformation depends on has moved, so there is nothing to solve."""
    if not _just_written:
        return False
    for update in depsgraph.updates:
        original = getattr(update.id, "original", update.id)
        if isinstance(original, bpy.types.Scene):
            continue
        if update.is_updated_transform or original.as_pointer() not in _just_written:
            return False
    return True


def update_scene(scene, depsgraph):
    if _rendering:
        return  # a render computes the deformation itself and must not see ID data change
    if _only_our_write(depsgraph):
        _just_written.clear()
        return
    _just_written.clear()
    for obj in scene.objects:
        # In Edit Mode the mesh lives in a BMesh and the user is editing the rest pose:
        # leave its data alone until they are back in Object Mode.
        if has_deformation(obj) and obj.mode != "EDIT":
            update_object(obj, depsgraph)


@bpy.app.handlers.persistent
def _on_depsgraph_update(scene, depsgraph):
    update_scene(scene, depsgraph)


@bpy.app.handlers.persistent
def _on_frame_change(scene, depsgraph):
    _just_written.clear()  # a new frame: always solve
    update_scene(scene, depsgraph)


@bpy.app.handlers.persistent
def _on_render_start(*_args):
    global _rendering
    _rendering = True


@bpy.app.handlers.persistent
def _on_render_end(*_args):
    global _rendering
    _rendering = False
_just_written = set()  # pointers of the objects, meshes and keys our last write touched


@bpy.app.handlers.persistent
def _on_load(*_args):
    invalidate()
    _errors.clear()


_HANDLERS = (
    (bpy.app.handlers.depsgraph_update_post, _on_depsgraph_update),
    (bpy.app.handlers.frame_change_post, _on_frame_change),
    (bpy.app.handlers.render_init, _on_render_start),
    (bpy.app.handlers.render_complete, _on_render_end),
    (bpy.app.handlers.render_cancel, _on_render_end),
    (bpy.app.handlers.load_post, _on_load),
)


def register():
    for handlers, fn in _HANDLERS:
        if fn not in handlers:
            handlers.append(fn)


def unregister():
    for handlers, fn in _HANDLERS:
        if fn in handlers:
            handlers.remove(fn)
    invalidate()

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
import bpy
import numpy as np

from . import app_handlers
from .core.errors import LiveCanvasError
from .core.handle_math import local_affine, stack_affines
from .engine import native
from .core.planar import matrix_array

SHAPE_KEY = "LiveCanvas"

_cache = {}        # original object pointer → _Prepared
_written = {}      # original object pointer → bytes of the last positions written
_errors = {}       # original object name → message of the last failure
_rendering = False
_rest_changed = set()  # pointers of meshes and shape keys whose geometry someone else changed


def invalidate():
    _cache.clear()
    _written.clear()
    _rest_changed.clear()


def refresh(obj):
    """Forget precomputed deformers and re-evaluate obj, so a settings or handle change shows
    at once instead of at the next handle move."""
    invalidate()
    obj.update_tag()


def last_error(obj):
    return _errors.get(obj.name)


def has_deformation(obj):
    settings = obj.livecanvas
    return obj.type == "MESH" and settings.is_region and settings.deformer != "NONE" and len(settings.handles) > 0


def rest_positions_f32(mesh):
    """(V, 3) float32 rest positions, Blender's own type (a bulk copy): the Basis shape key when
    there is one, else the vertices."""
    source = mesh.shape_keys.reference_key.data if mesh.shape_keys else mesh.vertices
    co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
    source.foreach_get("co", co)
    return co.reshape(-1, 3)


def rest_positions(mesh):
    """(V, 3) float64 rest positions (see rest_positions_f32)."""
    return rest_positions_f32(mesh).astype(np.float64)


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

    def __init__(self, signature, rest, deformer, mesh):
        self.signature, self.rest, self.deformer = signature, rest, deformer
        self.mesh_pointer = mesh.as_pointer()
        # The deformed positions, float32 (V, 3) like Blender's: the solve writes x and y in
        # place and z stays the rest's, so a frame allocates nothing mesh-sized.
        self.positions = rest.copy()
        self.last_affines = None  # handle maps of the last solve

    def solve(self, affines):
        """positions for these handle maps; the last result again when they have not changed
        (e.g. the update our own shape-key write triggered)."""
        key = affines.tobytes()
        if self.last_affines != key:
            self.deformer.solve_transforms(affines, out=self.positions)
            self.last_affines = key
        return self.positions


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
    """The cached deformer for obj, rebuilt when its rest pose (float32 (V, 3)) or settings changed."""
    signature = _signature(obj)
    cached = _cache.get(obj.as_pointer())
    if cached is not None and cached.signature == signature and np.array_equal(cached.rest, rest):
        return cached
    s = obj.livecanvas
    tris = _triangles(obj.data) if triangles is None else triangles
    deformer = native().Deformer(
        s.deformer, np.ascontiguousarray(rest[:, :2], dtype=np.float64), tris, handle_vertex_sets(obj),
        tps_regularization=s.tps_regularization, feature_a=s.feature_a, feature_b=s.feature_b,
        feature_p=s.feature_p, feature_uniform_scale=s.feature_uniform_scale,
        feature_lines=[(l.start, l.end) for l in s.feature_lines])
    prepared = _Prepared(signature, rest, deformer, obj.data)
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


def _cached_rest(obj):
    """The rest pose the cached deformer was built from, while nothing can have changed it:
    the Basis is only read back when a depsgraph update says someone else changed the mesh's
    or its shape keys' geometry (edit mode, a script, an operator). Reading the Basis costs as
    much as the rest of a 10k-vertex frame's Python side."""
    prepared = _cache.get(obj.as_pointer())
    mesh = obj.data
    if prepared is None or prepared.mesh_pointer != mesh.as_pointer() or mesh.as_pointer() in _rest_changed:
        return None
    if mesh.shape_keys is not None and mesh.shape_keys.as_pointer() in _rest_changed:
        return None
    return prepared.rest


def _deformed_f32(obj, depsgraph, triangles=None, trust_cached_rest=False):
    rest = _cached_rest(obj) if trust_cached_rest else None
    if rest is None:
        rest = rest_positions_f32(obj.data)
        _rest_changed.discard(obj.data.as_pointer())
        if obj.data.shape_keys is not None:
            _rest_changed.discard(obj.data.shape_keys.as_pointer())
    affines = handle_affines(obj, depsgraph)
    return _prepare(obj, rest, triangles).solve(affines)


def deformed_positions(obj, depsgraph, triangles=None, rest=None):
    """(V, 3) float64 deformed positions of an original object's mesh at the depsgraph's frame.
    Solved in double precision, unlike the float32 shape key: a render maps particles and
    strokes from these, and float32 rounding would make a whole-pixel move of every handle
    shift the picture by not quite whole pixels. rest: the mesh's rest_positions_f32, when the
    caller has read them already (a shape key is read point by point: ~0.8 ms at 10k)."""
    rest = rest_positions_f32(obj.data) if rest is None else rest
    affines = handle_affines(obj, depsgraph)
    prepared = _prepare(obj, rest, triangles)
    out = rest.astype(np.float64)
    out[:, :2] = prepared.deformer.solve_transforms(affines)
    return out


def ensure_shape_keys(obj):
    """Basis (the rest pose) and the "LiveCanvas" key that holds the deformation."""
    if obj.data.shape_keys is None:
        obj.shape_key_add(name="Basis", from_mix=False)
    key = obj.data.shape_keys.key_blocks.get(SHAPE_KEY)
    if key is None:
        key = obj.shape_key_add(name=SHAPE_KEY, from_mix=False)
        key.value = 1.0
    return key


def update_object(obj, depsgraph, trust_cached_rest=False):
    """Writes the deformation of one object into its shape key; returns True if it changed.
    trust_cached_rest: the caller has passed this depsgraph's updates to note_rest_changes."""
    try:
        positions = _deformed_f32(obj, depsgraph, trust_cached_rest=trust_cached_rest)
    except (LiveCanvasError, ValueError) as error:
        if _errors.get(obj.name) != str(error):
            print(f"LiveCanvas: '{obj.name}': {error}")
        _errors[obj.name] = str(error)
        return False
    _errors.pop(obj.name, None)
    data = positions.tobytes()
    if _written.get(obj.as_pointer()) == data:
        return False
    key = ensure_shape_keys(obj)
    key.data.foreach_set("co", positions.ravel())
    obj.data.update()
    _written[obj.as_pointer()] = data
    return True


def note_rest_changes(depsgraph):
    """Remembers the meshes and shape keys whose geometry this update changed. Our own
    shape-key write is evaluated in the same update call, after the handlers, so it never shows
    here in Blender 3.4; where it does, the rest pose is read once more and, found unchanged,
    neither the solve nor the write is repeated."""
    for update in depsgraph.updates:
        if not update.is_updated_geometry:
            continue
        original = getattr(update.id, "original", update.id)
        if isinstance(original, (bpy.types.Mesh, bpy.types.Key)):
            _rest_changed.add(original.as_pointer())


def update_scene(scene, depsgraph):
    if _rendering:
        return  # a render computes the deformation itself and must not see ID data change
    note_rest_changes(depsgraph)
    for obj in scene.objects:
        # In Edit Mode the mesh lives in a BMesh and the user is editing the rest pose:
        # leave its data alone until they are back in Object Mode.
        if has_deformation(obj) and obj.mode != "EDIT":
            update_object(obj, depsgraph, trust_cached_rest=True)


@bpy.app.handlers.persistent
def _on_depsgraph_update(scene, depsgraph):
    update_scene(scene, depsgraph)


@bpy.app.handlers.persistent
def _on_frame_change(scene, depsgraph):
    update_scene(scene, depsgraph)


@bpy.app.handlers.persistent
def _on_render_start(*_args):
    global _rendering
    _rendering = True


@bpy.app.handlers.persistent
def _on_render_end(*_args):
    global _rendering
    _rendering = False


@bpy.app.handlers.persistent
def _on_load(*_args):
    invalidate()
    _errors.clear()


@bpy.app.handlers.persistent
def _on_undo(*_args):
    invalidate()  # undo restores ID data behind the depsgraph's back: read everything afresh


_HANDLERS = (
    (bpy.app.handlers.depsgraph_update_post, _on_depsgraph_update),
    (bpy.app.handlers.frame_change_post, _on_frame_change),
    (bpy.app.handlers.render_init, _on_render_start),
    (bpy.app.handlers.render_complete, _on_render_end),
    (bpy.app.handlers.render_cancel, _on_render_end),
    (bpy.app.handlers.load_post, _on_load),
    (bpy.app.handlers.undo_post, _on_undo),
    (bpy.app.handlers.redo_post, _on_undo),
)


def register():
    app_handlers.connect(_HANDLERS)


def unregister():
    app_handlers.disconnect(_HANDLERS)
    invalidate()

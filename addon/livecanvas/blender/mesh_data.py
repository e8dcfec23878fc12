"""Reading a region's meshes and handles from Blender (foreach_get): the evaluated mesh, the
rest pose, the handles' vertex groups and their transforms. Shared by the snapshot and the
live deformation handlers."""
import numpy as np

from ..core.errors import LiveCanvasError
from ..core.handle_math import REST_POSE, local_affines, planar_inverse, stack_affines
from ..core.planar import matrix_array
from ..core.timing import held_frame
from . import handle_animation
from ..frame.cache import BoundedCache

# (object pointer, deformer signature) → [(n,) int32] per handle. Which vertices a group holds
# is read when this changes or the caches are invalidated (Re-bind does that).
_handle_sets = BoundedCache("handle vertex sets", max_bytes=256 << 20)
# bind pose bytes → its planar inverse (4x4); a wrong bind pose raises, and is never kept.
_rest_inverses = BoundedCache("bind pose inverses", max_bytes=1 << 20, size=lambda _: 256)


def mesh_arrays(mesh):
    """(V, 3) float64 vertex positions and (F, 3) int32 triangles of a mesh."""
    # Read as Blender keeps them (float32: one bulk copy; a float64 array is filled point by
    # point, 30 times slower), then widened, which is exact.
    vertices = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", vertices)
    vertices = vertices.astype(np.float64)
    mesh.calc_loop_triangles()
    triangles = np.empty(len(mesh.loop_triangles) * 3, dtype=np.int32)
    mesh.loop_triangles.foreach_get("vertices", triangles)
    return vertices.reshape(-1, 3), triangles.reshape(-1, 3)


def triangles(mesh):
    """(F, 3) int32 triangles of a mesh."""
    mesh.calc_loop_triangles()
    tri = np.empty(len(mesh.loop_triangles) * 3, dtype=np.int32)
    mesh.loop_triangles.foreach_get("vertices", tri)
    return tri.reshape(-1, 3)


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


def deformer_signature(obj):
    """What, besides the rest positions, a precomputed deformer depends on. Cheap: the
    vertex-group scan and the precompute only run when this or the rest pose changes."""
    mesh, s = obj.data, obj.livecanvas
    groups = obj.vertex_groups
    handles = tuple((h.vertex_group, groups[h.vertex_group].index if h.vertex_group in groups else -1,
                     h.object.name if h.object else None) for h in s.handles)
    lines = tuple((l.start, l.end) for l in s.feature_lines)
    return (mesh.as_pointer(), len(mesh.vertices), len(mesh.polygons), len(mesh.loops), handles, s.deformer,
            s.fold_free, s.tps_regularization, s.feature_a, s.feature_b, s.feature_p, s.feature_uniform_scale, lines)


def handle_object(handle, index):
    """The handle's object, or LiveCanvasError when it has none or it is in no scene (deleted:
    Blender keeps a deleted object while something points at it)."""
    obj = handle.object
    if obj is None or not obj.users_scene:
        what = "lost its handle object" if obj is None else f"lost its handle object ('{obj.name}' was deleted)"
        raise LiveCanvasError(f"handle {index} ('{handle.vertex_group}') has {what}; re-bind or remove it")
    return obj


def scan_handle_vertex_sets(obj):
    """Vertex indices of each handle's group, in handle order (LiveCanvasError when broken)."""
    groups = {g.name: g.index for g in obj.vertex_groups}
    wanted = {}
    for i, handle in enumerate(obj.livecanvas.handles):
        handle_object(handle, i)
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


def handle_vertex_sets(obj, signature=None):
    """scan_handle_vertex_sets, kept while the deformer signature stays."""
    key = (obj.as_pointer(), deformer_signature(obj) if signature is None else signature)
    cached = _handle_sets.get(key)
    if cached is None:
        cached = _handle_sets.put(key, scan_handle_vertex_sets(obj))
    return cached


def handle_affines(obj, depsgraph):
    """(H, 2, 3) handle maps rest → now in the object's local XY, from evaluated transforms."""
    obj_matrix = matrix_array(obj.evaluated_get(depsgraph).matrix_world)
    pairs = [(matrix_array(handle_object(handle, i).evaluated_get(depsgraph).matrix_world),
              matrix_array(handle.rest_matrix)) for i, handle in enumerate(obj.livecanvas.handles)]
    return stack_affines(local_affines(obj_matrix, pairs, _rest_inverse))


def _rest_inverse(rest):
    """planar_inverse of a bind pose, kept: bind poses change only on Re-bind."""
    key = rest.tobytes()
    inverse = _rest_inverses.get(key)
    if inverse is None:
        inverse = _rest_inverses.put(key, planar_inverse(rest, REST_POSE))
    return inverse


def shown_frame(obj, scene):
    """The frame whose drawing obj shows at the scene's frame: itself, or on holds (Hold 2:
    on twos) the last frame of the hold, counted from the scene's start."""
    return held_frame(scene.frame_current, scene.frame_start, obj.livecanvas.hold)


def frame_affines(obj, depsgraph):
    """handle_affines at the frame obj shows (see shown_frame): from the depsgraph on the frame
    itself, from the keys (handle_animation.py) on a held one."""
    scene = depsgraph.scene
    shown = shown_frame(obj, scene)
    if shown == scene.frame_current:
        return handle_affines(obj, depsgraph)
    return handle_animation.handle_affines_at(obj, shown)

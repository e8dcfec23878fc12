"""Live deformation: handle transforms → the kept deformer (frame/deformation.py) → the mesh's
"LiveCanvas" shape key.

The rest mesh is the Basis shape key; the deformed positions go into a shape key named
"LiveCanvas" (value 1), so the evaluated mesh — viewport, Workbench, EEVEE, exporters — holds
the deformation after `scene.frame_set(f)` or while a handle is dragged. During a render
nothing is written: a render solves the same deformation from its own snapshot.

Which vertices a handle's group holds is read when the deformer is made again: after
reassigning group members, press Re-bind.
"""
import bpy

from ..core.errors import LiveCanvasError
from ..core.handle_math import plane_is_collapsed
from ..frame import blas_threads, deformation
from ..frame.cache import BoundedCache
from . import app_handlers, invalidation, mesh_data, render_state
from .compat.shape_key_points import shape_key_points

SHAPE_KEY = "LiveCanvas"

_written = BoundedCache("live shape keys", max_bytes=512 << 20, size=len)  # object pointer → bytes written
_errors = BoundedCache("live errors", max_bytes=1 << 20, size=len)         # object name → last message
# Pointers of meshes and shape keys whose geometry someone else changed since we read them.
_rest_changed = BoundedCache("changed rest poses", max_bytes=1 << 20, size=lambda _: 64)


def refresh(obj):
    """Forget kept deformers and re-evaluate obj, so a settings or handle change shows at once
    instead of at the next handle move."""
    invalidation.invalidate()
    obj.update_tag()


def last_error(obj):
    return _errors.get(obj.name)


def inverted_triangles(obj):
    """How many triangles the last live solve of obj turned inside out (0 when none was made)."""
    prepared = deformation.cached(obj.as_pointer())
    return prepared.live_inverted if prepared is not None else 0


def _cached_rest(obj, signature):
    """The rest pose the kept deformer was made from, while nothing can have changed it: the
    Basis is read back only when a depsgraph update says someone else changed the mesh's or its
    shape keys' geometry (Edit Mode, a script, an operator); reading it costs as much as the
    rest of a 10k-vertex frame's Python side."""
    prepared = deformation.cached(obj.as_pointer())
    mesh = obj.data
    if prepared is None or prepared.signature != signature or mesh.as_pointer() in _rest_changed:
        return None
    if mesh.shape_keys is not None and mesh.shape_keys.as_pointer() in _rest_changed:
        return None
    return prepared.rest


def prepared_for(obj, signature, rest):
    """The kept deformer of an original object (made again when its rest or signature changed)."""
    return deformation.prepared(obj.as_pointer(), signature, rest, obj.livecanvas,
                                lambda: mesh_data.triangles(obj.data),
                                lambda: mesh_data.handle_vertex_sets(obj, signature))


def deformed_f32(obj, depsgraph, trust_cached_rest=False):
    """(V, 3) float32 deformed positions of an original object at the depsgraph's frame."""
    signature = mesh_data.deformer_signature(obj)
    rest = _cached_rest(obj, signature) if trust_cached_rest else None
    if rest is None:
        rest = mesh_data.rest_positions_f32(obj.data)
        _rest_changed.pop(obj.data.as_pointer())
        if obj.data.shape_keys is not None:
            _rest_changed.pop(obj.data.shape_keys.as_pointer())
    affines = mesh_data.frame_affines(obj, depsgraph)
    return prepared_for(obj, signature, rest).solve_f32(affines)


def deformed_positions(obj, depsgraph):
    """(V, 3) float64 deformed positions of an original object at the depsgraph's frame, solved
    as a render solves them (baking uses these)."""
    signature = mesh_data.deformer_signature(obj)
    rest = mesh_data.rest_positions_f32(obj.data)
    return prepared_for(obj, signature, rest).solve_f64(mesh_data.frame_affines(obj, depsgraph))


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
        positions = deformed_f32(obj, depsgraph, trust_cached_rest=trust_cached_rest)
    except (LiveCanvasError, ValueError) as error:
        if _errors.get(obj.name) != str(error):
            print(f"LiveCanvas: '{obj.name}': {error}")
        _errors.put(obj.name, str(error))
        return False
    _errors.pop(obj.name)
    data = positions.tobytes()
    if _written.get(obj.as_pointer()) == data:
        return False
    key = ensure_shape_keys(obj)
    shape_key_points(key).foreach_set("co", positions.ravel())
    # Tagging the shape keys alone re-evaluates the mesh from them; Mesh.update() would also
    # throw away the mesh's derived data and cost twice the evaluation.
    obj.data.shape_keys.update_tag()
    _written.put(obj.as_pointer(), data)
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
            _rest_changed.put(original.as_pointer(), True)


def update_scene(scene, depsgraph):
    if render_state.rendering():
        return  # a render computes the deformation itself and must not see ID data change
    note_rest_changes(depsgraph)
    with blas_threads.one_thread():
        _update_objects(scene, depsgraph)


def _update_objects(scene, depsgraph):
    for obj in scene.objects:
        # In Edit Mode the mesh lives in a BMesh and the user is editing the rest pose:
        # leave its data alone until they are back in Object Mode.
        # Scaled to zero, a region shows nothing: leave its shape key as it is.
        if mesh_data.has_deformation(obj) and obj.mode != "EDIT" and not plane_is_collapsed(obj.matrix_world):
            update_object(obj, depsgraph, trust_cached_rest=True)


@bpy.app.handlers.persistent
def _on_depsgraph_update(scene, depsgraph):
    update_scene(scene, depsgraph)


@bpy.app.handlers.persistent
def _on_frame_change(scene, depsgraph):
    update_scene(scene, depsgraph)


_HANDLERS = (
    (bpy.app.handlers.depsgraph_update_post, _on_depsgraph_update),
    (bpy.app.handlers.frame_change_post, _on_frame_change),
)


def register():
    app_handlers.connect(_HANDLERS)


def unregister():
    app_handlers.disconnect(_HANDLERS)

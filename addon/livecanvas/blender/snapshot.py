"""Blender → frame.snapshot: everything one frame needs, read once from the evaluated
depsgraph in bulk (foreach_get), as plain data. Nothing after this reads Blender; nothing here
writes ID data (this runs during renders).
"""
import bpy
import numpy as np

from ..core.errors import LiveCanvasError
from ..core.handle_math import plane_is_collapsed
from ..core.planar import matrix_array
from ..frame import styles
from ..frame.snapshot import Deformation, FrameSnapshot, ObjectSnapshot, RestMesh, Settings
from . import handle_animation, images, mesh_data

_layouts = {}  # PropertyGroup class → [(property name, kind)]


def _is_id(struct):
    while struct is not None:
        if struct.identifier == "ID":
            return True
        struct = struct.base
    return False


def _layout(group):
    """How to read each property of a PropertyGroup class, worked out once per class."""
    layout = _layouts.get(type(group))
    if layout is None:
        layout = []
        for prop in group.bl_rna.properties:
            if prop.identifier == "rna_type":
                continue
            if prop.type == "POINTER":
                kind = "id" if _is_id(prop.fixed_type) else "group"
            elif prop.type == "COLLECTION":
                kind = "collection"
            elif prop.type == "ENUM" and prop.is_enum_flag:
                kind = "flags"
            elif getattr(prop, "array_length", 0) > 0:
                kind = "array"
            else:
                kind = "value"
            layout.append((prop.identifier, kind))
        _layouts[type(group)] = layout
    return layout


def _array(value):
    try:
        return tuple(_array(v) for v in value)
    except TypeError:
        return value


# Blender stores an infinity given to a number field without a hard maximum as the largest
# float32, 3.4e38: as infinite as infinity for everything drawn from it.
_INFINITE = 1e38


def _not_finite(group, name, value):
    """A NaN or infinite setting (Blender's number fields accept them from scripts and drivers)
    stops the frame with the setting's name, before it reaches any pixel."""
    owner = group.id_data
    what = f"{'scene' if isinstance(owner, bpy.types.Scene) else 'object'} '{owner.name}'"
    label = group.bl_rna.properties[name].name or name
    raise LiveCanvasError(f"{what}: {label} is {value}, not a finite number; set it to a number")


def read_settings(group, found_images):
    """A PropertyGroup's values as frame.snapshot.Settings; Images met on the way are added to
    found_images (name → bpy Image) for the snapshot to read."""
    values = {}
    for name, kind in _layout(group):
        value = getattr(group, name)
        if kind == "value":
            if isinstance(value, float) and not abs(value) < _INFINITE:
                _not_finite(group, name, value)
            values[name] = value
        elif kind == "array":
            values[name] = _array(value)
            if any(isinstance(v, float) and not abs(v) < _INFINITE for v in np.ravel(values[name])):
                _not_finite(group, name, values[name])
        elif kind == "flags":
            values[name] = tuple(sorted(value))
        elif kind == "group":
            values[name] = read_settings(value, found_images) if value is not None else None
        elif kind == "collection":
            values[name] = [read_settings(item, found_images) for item in value]
        else:  # ID data, by name
            if isinstance(value, bpy.types.Image):
                found_images.setdefault(value.name, getattr(value, "original", value))
            values[name] = value.name if value is not None else None
    return Settings(**values)


def camera_matrices(depsgraph, camera, width, height):
    """(view, projection) of the scene camera for a render of width x height pixels."""
    render = depsgraph.scene.render
    projection = camera.calc_matrix_camera(
        depsgraph, x=width, y=height, scale_x=render.pixel_aspect_x, scale_y=render.pixel_aspect_y)
    return matrix_array(camera.matrix_world.inverted()), matrix_array(projection)


def frame_snapshot(depsgraph, view, projection, width, height, samples, threads, strict_references,
                   skip_failed=False):
    """The FrameSnapshot of the depsgraph's frame seen through view and projection (4x4). With
    skip_failed (the viewport preview), an object that cannot be read is left out and its
    message kept in the snapshot's left_out, instead of stopping the frame."""
    scene = depsgraph.scene
    # A render's depsgraph is made for it: its evaluated copies carry the render frame's animated
    # values. The interactive depsgraph writes its animated values back to the original data,
    # which also holds edits that no depsgraph update has copied yet (a pass added by an
    # operator): the viewport reads those.
    rendering = depsgraph.mode == "RENDER"
    found_images = {}
    paper_settings = (scene if rendering else scene.original).livecanvas
    paper = None if scene.render.film_transparent else read_settings(paper_settings, found_images)
    objects, left_out = [], []
    for instance in depsgraph.object_instances:
        obj = instance.object
        if obj.type != "MESH" or not obj.livecanvas.is_region:
            continue
        if plane_is_collapsed(instance.matrix_world):
            continue  # scaled to zero (animators pop things on and off so): it covers no pixel
        settings = read_settings((obj if rendering else obj.original).livecanvas, found_images)
        try:
            objects.append(_object_snapshot(depsgraph, instance, obj, settings))
        except LiveCanvasError as error:
            if not skip_failed:
                raise
            left_out.append(str(error))
    return FrameSnapshot(frame=scene.frame_current, width=width, height=height, view=view, projection=projection,
                         samples=samples, threads=threads, strict_references=strict_references, paper=paper,
                         objects=objects, images=images.read_images(found_images), left_out=left_out)


def _object_snapshot(depsgraph, instance, obj, settings):
    mesh = obj.to_mesh()
    try:
        points, triangles = mesh_data.mesh_arrays(mesh)
    finally:
        obj.to_mesh_clear()
    if not np.isfinite(points).all():
        bad = int(np.flatnonzero(~np.isfinite(points).all(axis=1))[0])
        raise LiveCanvasError(f"object '{obj.name}': vertex {bad} of its mesh is at {tuple(points[bad].tolist())}, "
                              "not a finite position: move it back (a script or a driver may have put it there)")
    original = obj.original
    deformed = mesh_data.has_deformation(original)
    rest = deformation = None
    if deformed or settings.style in styles.NEEDS_REST:
        if original.mode == "EDIT" or original.data.is_editmode:
            # The mesh lives in Edit Mode's own copy, which scripts cannot read whole (its UV maps
            # read as empty): say so instead of failing on the arrays.
            raise LiveCanvasError(f"object '{obj.name}' is in Edit Mode, where its mesh cannot be read: leave "
                                  "Edit Mode (Tab) to draw it (a file saved in Edit Mode: open it, press Tab, save)")
        uv_names = {r.uv_map for r in settings.references if r.kind != "COLOR" and r.uv_map}
        rest = rest_mesh(original.data, uv_names)
    if deformed:
        try:
            signature = mesh_data.deformer_signature(original)
            deformation = Deformation(original.as_pointer(), signature,
                                      mesh_data.handle_vertex_sets(original, signature),
                                      mesh_data.frame_affines(original, depsgraph))
        except LiveCanvasError as error:
            raise LiveCanvasError(f"object '{obj.name}': {error}") from None
    name = obj.name if not instance.is_instance else f"{obj.name}[{instance.random_id}]"
    shown = mesh_data.shown_frame(original, depsgraph.scene)
    model = matrix_array(instance.matrix_world)
    if shown != depsgraph.scene.frame_current and not instance.is_instance:
        model = handle_animation.matrix_world_at(original, shown)  # on holds the object moves on its hold too
    return ObjectSnapshot(name=obj.name, item_name=name, pass_index=obj.pass_index, settings=settings,
                          model=model, points=points, triangles=triangles, rest=rest, deformation=deformation,
                          frame=shown)


def rest_mesh(mesh, uv_names):
    """The frame.snapshot.RestMesh of an original mesh, with the UV maps named (those it has)."""
    positions = mesh_data.rest_positions_f32(mesh)
    mesh.calc_loop_triangles()
    count = len(mesh.loop_triangles)
    tri = np.empty(count * 3, dtype=np.int32)
    loops = np.empty(count * 3, dtype=np.int32)
    mesh.loop_triangles.foreach_get("vertices", tri)
    mesh.loop_triangles.foreach_get("loops", loops)
    uv_maps = {}
    for name in sorted(uv_names):
        layer = mesh.uv_layers.get(name)
        if layer is not None:
            uv = np.empty(len(mesh.loops) * 2, dtype=np.float32)
            layer.data.foreach_get("uv", uv)
            uv_maps[name] = uv.reshape(-1, 2).astype(np.float64)
    return RestMesh(mesh.name, positions, tri.reshape(-1, 3), loops.reshape(-1, 3), uv_maps)

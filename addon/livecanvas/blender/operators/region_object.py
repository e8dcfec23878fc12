"""Creating LiveCanvas region objects from native mesh data, in bulk (foreach_set)."""
import bpy
import numpy as np


def build_mesh(name, vertices_xy, triangles, uv=None):
    """A new mesh datablock from (V, 2) positions in the local XY plane and (F, 3) triangles;
    `uv` (V, 2), if given, becomes the UV map "LiveCanvas"."""
    vertices_xy = np.asarray(vertices_xy, dtype=np.float64)
    triangles = np.asarray(triangles, dtype=np.int32).reshape(-1, 3)
    mesh = bpy.data.meshes.new(name)
    co = np.zeros((len(vertices_xy), 3), dtype=np.float32)
    co[:, :2] = vertices_xy
    mesh.vertices.add(len(co))
    mesh.vertices.foreach_set("co", co.ravel())
    mesh.loops.add(triangles.size)
    mesh.loops.foreach_set("vertex_index", triangles.ravel())
    mesh.polygons.add(len(triangles))
    mesh.polygons.foreach_set("loop_start", np.arange(0, triangles.size, 3, dtype=np.int32))
    try:  # Blender 3.x stores loop_total; 4.x derives it from loop_start
        mesh.polygons.foreach_set("loop_total", np.full(len(triangles), 3, dtype=np.int32))
    except (AttributeError, TypeError, RuntimeError):
        pass
    mesh.update(calc_edges=True)
    if uv is not None:
        layer = mesh.uv_layers.new(name="LiveCanvas")
        layer.data.foreach_set("uv", np.asarray(uv, dtype=np.float32)[triangles.ravel()].ravel())
    mesh.validate()
    selected = np.empty(len(mesh.vertices), dtype=bool)
    mesh.vertices.foreach_get("select", selected)
    if selected.any():  # nothing selected: Tab + Add Handle must not take the whole mesh
        mesh.vertices.foreach_set("select", np.zeros(len(mesh.vertices), dtype=bool))
    return mesh


def default_particle_count(mesh):
    """Particles of a new region's first pass: about 400 per unit of area (dots of the default
    size then cover it), at least 500, at most 20,000."""
    areas = np.empty(len(mesh.polygons), dtype=np.float64)
    mesh.polygons.foreach_get("area", areas)
    return int(min(max(round(400.0 * float(areas.sum())), 500), 20000))


def add_region_object(context, name, mesh, matrix_world, color=None):
    """Links a new LiveCanvas region object into the active collection and selects it. It gets
    one blue-noise particle pass, so that every style draws something from the start."""
    obj = bpy.data.objects.new(name, mesh)
    obj.matrix_world = matrix_world
    settings = obj.livecanvas
    settings.is_region = True
    first = settings.particle_passes.add()
    first.distribution, first.count, first.seed, first.name = "BLUE_NOISE", default_particle_count(mesh), 0, "Blue Noise 1"
    if color is not None:
        settings.color = color
    context.collection.objects.link(obj)
    for other in context.selected_objects:
        other.select_set(False)
    obj.select_set(True)
    context.view_layer.objects.active = obj
    return obj


def poll_reason(cls, reasons):
    """True when no reason applies, else False with the first reason as the greyed-out
    button's tooltip. reasons: [(condition that blocks, message)], checked in order."""
    for blocked, message in reasons:
        if blocked:
            cls.poll_message_set(message)
            return False
    return True


def active_region(context):
    """The active object when it is a LiveCanvas region mesh, else None."""
    obj = context.active_object
    return obj if obj is not None and obj.type == "MESH" and obj.livecanvas.is_region else None


def active_region_with_handles(context):
    """The active LiveCanvas region when it has at least one handle, else None."""
    obj = active_region(context)
    return obj if obj is not None and len(obj.livecanvas.handles) > 0 else None

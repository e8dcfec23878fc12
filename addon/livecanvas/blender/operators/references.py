"""Operators for background references and particle passes."""
import bpy
import numpy as np
from bpy.props import EnumProperty, IntProperty, StringProperty

from .. import mesh_data
from ...core.collection_items import active_after_removal, index_to_remove
from ...core.camera import project_to_pixels, render_size
from ...core.errors import LiveCanvasError
from ...core.planar import matrix_array
from ...core.references import fit_uv

_KINDS = [("IMAGE", "Image", "A Blender image"), ("COLOR", "Color", "One solid color"),
          ("LINEAR", "Linear Gradient", ""), ("RADIAL", "Radial Gradient", "")]
_PROJECTIONS = [("BOUNDS", "Object Bounds", "The mesh's bounding box onto the image"),
                ("CAMERA", "Camera Frame", "The image fills the scene camera's frame"),
                ("SHARED", "Shared Bounds", "One box around all the selected regions onto the image: one picture "
                 "spans a character made of parts")]
_ALIGNMENTS = [("STRETCH", "Stretch", "Aspect ignored"), ("FIT", "Fit", "Inside the image, aspect kept"),
               ("FILL", "Fill", "Covering the image, aspect kept")]
_SOURCES = [("REST", "Rest Pose", "Project the rest pose (the default placement)"),
            ("CURRENT", "Current Pose", "Project the mesh as it is deformed now (e.g. the target image of a morph)")]


def _region(context):
    obj = context.object
    return obj if obj is not None and obj.type == "MESH" and obj.livecanvas.is_region else None


def _targets(context):
    """The active region and the other selected regions, active first: a reference added to a
    character made of parts goes on every part at once."""
    active = _region(context)
    others = [o for o in context.selected_objects
              if o is not active and o.type == "MESH" and o.livecanvas.is_region]
    return [active] + sorted(others, key=lambda o: o.name)


def _world_xy(obj, points):
    m = matrix_array(obj.matrix_world)
    return points @ m[:3, :3].T[:, :2] + m[:3, 3][:2]


def shared_bounds(objects):
    """(x min, y min, x max, y max) of the objects' rest poses in world space."""
    xy = np.concatenate([_world_xy(o, mesh_data.rest_positions(o.data)) for o in objects])
    return (*xy.min(axis=0), *xy.max(axis=0))


def _image_aspect(reference):
    if reference.kind == "IMAGE" and reference.image is not None and reference.image.size[1] > 0:
        return reference.image.size[0] / reference.image.size[1]
    return 1.0


def projected_uvs(context, obj, reference, source):
    """(V, 2) per-vertex UVs placing `reference` on obj by its projection and alignment."""
    if source == "REST":
        points = mesh_data.rest_positions(obj.data)
    else:
        depsgraph = context.evaluated_depsgraph_get()
        mesh = obj.evaluated_get(depsgraph).data
        if len(mesh.vertices) != len(obj.data.vertices):
            raise LiveCanvasError("a modifier changes the vertex count; cannot project the current pose")
        co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
        mesh.vertices.foreach_get("co", co)
        points = co.reshape(-1, 3).astype(np.float64)
    if reference.projection == "BOUNDS":
        xy = points[:, :2]
        return fit_uv(xy, xy.min(axis=0), xy.max(axis=0), reference.alignment, _image_aspect(reference))
    if reference.projection == "SHARED":
        box = tuple(reference.shared_bounds)
        return fit_uv(_world_xy(obj, points), box[:2], box[2:], reference.alignment, _image_aspect(reference))
    scene = context.scene
    if scene.camera is None:
        raise LiveCanvasError(f"scene '{scene.name}' has no camera to project from")
    width, height = render_size(scene.render.resolution_x, scene.render.resolution_y, 100)
    depsgraph = context.evaluated_depsgraph_get()
    camera = scene.camera.evaluated_get(depsgraph)
    projection = camera.calc_matrix_camera(depsgraph, x=width, y=height, scale_x=scene.render.pixel_aspect_x,
                                           scale_y=scene.render.pixel_aspect_y)
    pixels, _, in_front = project_to_pixels(points, matrix_array(obj.matrix_world),
                                            matrix_array(camera.matrix_world.inverted()), matrix_array(projection),
                                            width, height)
    if not np.all(in_front):
        raise LiveCanvasError("part of the mesh is behind the camera; cannot project onto its frame")
    return fit_uv(pixels, (0.0, 0.0), (float(width), float(height)), reference.alignment, _image_aspect(reference))


def write_uv_map(mesh, name, vertex_uv):
    layer = mesh.uv_layers.get(name) or mesh.uv_layers.new(name=name)
    if layer is None:
        raise LiveCanvasError(f"mesh '{mesh.name}' cannot take another UV map (Blender allows 8)")
    loop_vertex = np.empty(len(mesh.loops), dtype=np.int32)
    mesh.loops.foreach_get("vertex_index", loop_vertex)
    layer.data.foreach_set("uv", np.asarray(vertex_uv, dtype=np.float32)[loop_vertex].ravel())
    return layer


def _fresh_uv_name(mesh, stem):
    names = {layer.name for layer in mesh.uv_layers}
    for i in range(1, 1000):
        name = f"{stem} {i}"
        if name not in names:
            return name
    return stem


class LIVECANVAS_OT_reference_add(bpy.types.Operator):
    """Add a background reference to the active region and every other selected region, placed by a new UV map
    projected from the rest pose"""

    bl_idname = "livecanvas.reference_add"
    bl_label = "Add Reference"
    bl_options = {"REGISTER", "UNDO"}

    kind: EnumProperty(name="Kind", items=_KINDS, default="IMAGE")
    image: StringProperty(name="Image", description="Name of a Blender image (IMAGE references)")
    projection: EnumProperty(name="Projection", items=_PROJECTIONS, default="BOUNDS")
    alignment: EnumProperty(name="Alignment", items=_ALIGNMENTS, default="FIT")

    @classmethod
    def poll(cls, context):
        return _region(context) is not None and context.mode == "OBJECT"

    def execute(self, context):
        if self.kind == "IMAGE" and self.image and self.image not in bpy.data.images:
            self.report({"ERROR"}, f"there is no image named '{self.image}'")
            return {"CANCELLED"}
        targets = _targets(context)
        added = []
        try:
            box = shared_bounds(targets) if self.projection == "SHARED" else None
            for obj in targets:
                added.append(self._add(context, obj, box))
        except LiveCanvasError as error:
            for obj, reference, made_uv in reversed(added):  # all or nothing
                if made_uv and reference.uv_map in obj.data.uv_layers:
                    obj.data.uv_layers.remove(obj.data.uv_layers[reference.uv_map])
                obj.livecanvas.references.remove(len(obj.livecanvas.references) - 1)
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        reference = added[0][1]
        where = f", placed by UV map '{reference.uv_map}'" if reference.uv_map else ""
        if len(added) > 1:
            where += f", on {len(added)} regions"
        self.report({"INFO"}, f"Added reference '{reference.name}'{where}")
        return {"FINISHED"}

    def _add(self, context, obj, box):
        """Adds the reference to obj; returns (obj, reference, whether a UV map was made)."""
        settings = obj.livecanvas
        reference = settings.references.add()
        reference.kind, reference.projection, reference.alignment = self.kind, self.projection, self.alignment
        if box is not None:
            reference.shared_bounds = box
        if self.kind == "IMAGE" and self.image:
            reference.image = bpy.data.images[self.image]
        reference.name = reference.image.name if reference.image else self.kind.title()
        made_uv = False
        if self.kind != "COLOR":
            try:
                reference.uv_map = _fresh_uv_name(obj.data, "LiveCanvas Reference")
                write_uv_map(obj.data, reference.uv_map, projected_uvs(context, obj, reference, "REST"))
                made_uv = True
            except LiveCanvasError as error:
                settings.references.remove(len(settings.references) - 1)
                raise LiveCanvasError(f"'{obj.name}': {error}" if obj is not _region(context) else str(error)) from None
        settings.active_reference = len(settings.references) - 1
        obj.data.update()
        return obj, reference, made_uv


class LIVECANVAS_OT_reference_remove(bpy.types.Operator):
    """Remove the active reference (and its UV map, unless another reference uses it)"""

    bl_idname = "livecanvas.reference_remove"
    bl_label = "Remove Reference"
    bl_options = {"REGISTER", "UNDO"}

    index: IntProperty(name="Index", default=-1, description="Reference to remove (-1 = the active one)")

    @classmethod
    def poll(cls, context):
        obj = _region(context)
        return obj is not None and len(obj.livecanvas.references) > 0 and context.mode == "OBJECT"

    def execute(self, context):
        obj = _region(context)
        settings = obj.livecanvas
        default = min(settings.active_reference, len(settings.references) - 1)
        index = index_to_remove(self, settings.references, default, "reference")
        if index is None:
            return {"CANCELLED"}
        uv_map = settings.references[index].uv_map
        settings.references.remove(index)
        removed_uv = uv_map and all(r.uv_map != uv_map for r in settings.references) and uv_map in obj.data.uv_layers
        if removed_uv:
            obj.data.uv_layers.remove(obj.data.uv_layers[uv_map])
        settings.active_reference = active_after_removal(settings.active_reference, index, len(settings.references))
        obj.data.update()
        self.report({"INFO"}, f"Removed reference {index + 1}" + (f" and its UV map '{uv_map}'" if removed_uv else ""))
        return {"FINISHED"}


class LIVECANVAS_OT_reference_project(bpy.types.Operator):
    """Place the active reference again by projecting the mesh onto it: from the rest pose, or from the current
    (deformed) pose, e.g. to line up the target image of a morph"""

    bl_idname = "livecanvas.reference_project"
    bl_label = "Project Reference"
    bl_options = {"REGISTER", "UNDO"}

    source: EnumProperty(name="From", items=_SOURCES, default="CURRENT")

    @classmethod
    def poll(cls, context):
        obj = _region(context)
        return obj is not None and len(obj.livecanvas.references) > 0 and context.mode == "OBJECT"

    def execute(self, context):
        obj = _region(context)
        settings = obj.livecanvas
        reference = settings.references[min(settings.active_reference, len(settings.references) - 1)]
        if reference.kind == "COLOR":
            self.report({"WARNING"}, "a solid color needs no placement")
            return {"CANCELLED"}
        try:
            if not reference.uv_map:
                reference.uv_map = _fresh_uv_name(obj.data, "LiveCanvas Reference")
            write_uv_map(obj.data, reference.uv_map, projected_uvs(context, obj, reference, self.source))
        except LiveCanvasError as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        obj.data.update()
        self.report({"INFO"}, f"'{reference.uv_map}' projected from the {self.source.lower()} pose")
        return {"FINISHED"}


class LIVECANVAS_OT_particle_pass_add(bpy.types.Operator):
    """Add a particle pass to the active region"""

    bl_idname = "livecanvas.particle_pass_add"
    bl_label = "Add Particle Pass"
    bl_options = {"REGISTER", "UNDO"}

    distribution: EnumProperty(name="Distribution", default="UNIFORM",
                               items=[("UNIFORM", "Uniform", ""), ("BLUE_NOISE", "Blue Noise", ""),
                                      ("TONE", "Tone", ""), ("STIPPLE", "Stipple", "")])
    count: IntProperty(name="Count", default=2000, min=0, max=50000000)
    seed: IntProperty(name="Seed", default=0, min=0)

    @classmethod
    def poll(cls, context):
        return _region(context) is not None

    def execute(self, context):
        settings = _region(context).livecanvas
        p = settings.particle_passes.add()
        p.distribution, p.count, p.seed = self.distribution, self.count, self.seed
        p.name = f"{self.distribution.title()} {len(settings.particle_passes)}"
        settings.active_pass = len(settings.particle_passes) - 1
        _region(context).update_tag()  # the Rendered viewport redraws with the new pass
        return {"FINISHED"}


class LIVECANVAS_OT_particle_pass_remove(bpy.types.Operator):
    """Remove the active particle pass"""

    bl_idname = "livecanvas.particle_pass_remove"
    bl_label = "Remove Particle Pass"
    bl_options = {"REGISTER", "UNDO"}

    index: IntProperty(name="Index", default=-1, description="Particle pass to remove (-1 = the active one)")

    @classmethod
    def poll(cls, context):
        obj = _region(context)
        return obj is not None and len(obj.livecanvas.particle_passes) > 0

    def execute(self, context):
        settings = _region(context).livecanvas
        default = min(settings.active_pass, len(settings.particle_passes) - 1)
        index = index_to_remove(self, settings.particle_passes, default, "particle pass")
        if index is None:
            return {"CANCELLED"}
        name = settings.particle_passes[index].name
        settings.particle_passes.remove(index)
        settings.active_pass = active_after_removal(settings.active_pass, index, len(settings.particle_passes))
        _region(context).update_tag()
        self.report({"INFO"}, f"Removed particle pass '{name}'")
        return {"FINISHED"}


_classes = (LIVECANVAS_OT_reference_add, LIVECANVAS_OT_reference_remove, LIVECANVAS_OT_reference_project,
            LIVECANVAS_OT_particle_pass_add, LIVECANVAS_OT_particle_pass_remove)

register, unregister = bpy.utils.register_classes_factory(_classes)

"""Regions drawn the way animators draw (thesis §4.2).

livecanvas.draw_region          the active Grease Pencil layer's strokes (or its last stroke) → a
                                region in one click; the drawing is hidden, and the region keeps
                                a link to it
livecanvas.remesh_from_source   the region's mesh made again from its edited source, keeping its
                                handles (re-bound by rest position), references and passes
"""
import bpy
import numpy as np
from bpy.props import EnumProperty
from mathutils.kdtree import KDTree

from .. import live_deform, mesh_data
from ...core.errors import LiveCanvasError
from ..compat.gpencil import GPENCIL_TYPES, active_layer_name, stroke_points
from .mesh_settings_props import (MeshSettingsProperties, OutlineProperties, mesh_report, recall_mesh_settings,
                                  remember_mesh_settings)
from .outline_meshing import add_outline_region, mesh_outline, remesh_outline
from .region_object import active_region, build_mesh, poll_reason


class LIVECANVAS_OT_draw_region(MeshSettingsProperties, OutlineProperties, bpy.types.Operator):
    """Make a LiveCanvas region of what you just drew: the active layer's strokes (or its last stroke). The drawing is hidden and stays linked, for Re-mesh from Source"""

    bl_idname = "livecanvas.draw_region"
    bl_label = "Draw Region"
    bl_options = {"REGISTER", "UNDO"}

    strokes: EnumProperty(
        name="Strokes", default="LAYER",
        items=[("LAYER", "Active Layer", "Every stroke of the active layer on this frame: one region (a stroke "
                                         "inside another is a hole)"),
               ("LAST", "Last Stroke", "Only the stroke drawn last on the active layer")],
        description="Which strokes become the region")

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return poll_reason(cls, [(obj is None or obj.type not in GPENCIL_TYPES,
                                  "Select a Grease Pencil object and draw a closed outline"),
                                 (obj is not None and obj.type in GPENCIL_TYPES and not active_layer_name(obj),
                                  "The Grease Pencil object has no active layer")])

    def draw(self, context):
        self.layout.prop(self, "strokes")
        self.draw_mesh_settings(self.layout)
        self.draw_outline_settings(self.layout)

    def execute(self, context):
        source = context.active_object
        layer = active_layer_name(source)
        if context.mode != "OBJECT":
            bpy.ops.object.mode_set(mode="OBJECT")  # from Draw mode: the region is made in Object Mode
        stroke = -1
        if self.strokes == "LAST":
            stroke = len(stroke_points(source, layer)) - 1
            if stroke < 0:
                self.report({"ERROR"}, f"'{source.name}': layer '{layer}' has no strokes on this frame; draw one")
                return {"CANCELLED"}
        try:
            result, frame = mesh_outline(self, source, layer, stroke)
        except (LiveCanvasError, ValueError) as error:
            self.report({"ERROR"}, f"'{source.name}': {error}")
            return {"CANCELLED"}
        name = f"{source.name}_{layer}" if self.strokes == "LAYER" else f"{source.name}_{layer}_Stroke{stroke + 1}"
        region = add_outline_region(context, self, name, source, result, frame, layer, stroke)
        source.hide_set(True)
        source.hide_render = True  # a hidden drawing must not show in renders either
        self.report({"INFO"}, f"Region '{region.name}' from layer '{layer}' of '{source.name}': {mesh_report(result)}")
        return {"FINISHED"}


def _nearest_old(old_rest, new_rest):
    """For each new vertex, the nearest old vertex at rest and its distance."""
    tree = KDTree(len(old_rest))
    for i, co in enumerate(old_rest):
        tree.insert(co, i)
    tree.balance()
    found = [tree.find(co) for co in new_rest]
    return np.array([f[1] for f in found], dtype=np.int64), np.array([f[2] for f in found], dtype=np.float64)


def _old_weights(region, handle_groups):
    """{group name: (V,) weights, 0 where a vertex is not in it} of the groups that are not handles
    (painted weights), read from the mesh before it is replaced."""
    names = {g.index: g.name for g in region.vertex_groups if g.name not in handle_groups}
    weights = {name: np.zeros(len(region.data.vertices)) for name in names.values()}
    for v in region.data.vertices:
        for g in v.groups:
            if g.group in names:
                weights[names[g.group]][v.index] = g.weight
    return weights


def _rebind_handles(region, old_members, old_count, nearest, distance, spacing):
    """Each new vertex joins the handle of its nearest old vertex, if that one was in a handle and
    is within two vertex spacings. Returns the names of handles left with no vertices."""
    owner = np.full(old_count, -1, dtype=np.int64)
    for h, members in enumerate(old_members):
        owner[members] = h  # add_handle keeps handles apart: a vertex is in one handle only
    joins = [[] for _ in old_members]
    for v, (old, d) in enumerate(zip(nearest, distance)):
        if d <= 2.0 * spacing and owner[old] >= 0:
            joins[owner[old]].append(v)
    empty = []
    for handle, indices in zip(region.livecanvas.handles, joins):
        region.vertex_groups[handle.vertex_group].add(indices, 1.0, "REPLACE")
        if not indices:
            empty.append(handle.vertex_group)
    return empty


def _carry_weights(region, weights, nearest):
    """Painted weights: each new vertex takes its nearest old vertex's weight."""
    for name, old in weights.items():
        new = old[nearest]
        group = region.vertex_groups[name]
        for value in np.unique(new[new > 0.0]):
            group.add(np.flatnonzero(new == value).tolist(), float(value), "REPLACE")


def _baked_keys(mesh):
    """Shape keys that a re-mesh would lose: all but the rest pose and the live deformation."""
    if mesh.shape_keys is None:
        return []
    return [k.name for k in mesh.shape_keys.key_blocks if k != mesh.shape_keys.reference_key
            and k.name != live_deform.SHAPE_KEY]


class LIVECANVAS_OT_remesh_from_source(MeshSettingsProperties, OutlineProperties, bpy.types.Operator):
    """Mesh the region again from its edited source outline, keeping its handles (re-bound by rest position), references and particle passes"""

    bl_idname = "livecanvas.remesh_from_source"
    bl_label = "Re-mesh from Source"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        region = active_region(context)
        return poll_reason(cls, [(region is None, "Select a LiveCanvas region"),
                                 (region is not None and region.livecanvas.source is None,
                                  "This region has no source outline (it was not made from a curve, Grease Pencil or "
                                  "mesh)"),
                                 (context.mode != "OBJECT", "Switch to Object Mode")])

    def draw(self, context):
        self.draw_mesh_settings(self.layout)
        self.draw_outline_settings(self.layout)

    def execute(self, context):
        region = active_region(context)
        recall_mesh_settings(self, region)
        source = region.livecanvas.source
        if not source.users_scene:
            self.report({"ERROR"}, f"'{region.name}': its source '{source.name}' was deleted")
            return {"CANCELLED"}
        baked = _baked_keys(region.data)
        if baked:
            self.report({"ERROR"}, f"'{region.name}' has baked shape keys ({', '.join(baked[:3])}"
                                   f"{', …' if len(baked) > 3 else ''}) that a new mesh would lose: delete them "
                                   "(Object Data › Shape Keys), re-mesh, then bake again")
            return {"CANCELLED"}
        try:
            old_members = mesh_data.scan_handle_vertex_sets(region)
            result = remesh_outline(self, region)
        except (LiveCanvasError, ValueError) as error:
            self.report({"ERROR"}, f"'{region.name}': {error}")
            return {"CANCELLED"}
        weights = _old_weights(region, {h.vertex_group for h in region.livecanvas.handles})
        old_mesh = region.data
        old_rest = mesh_data.rest_positions(old_mesh)
        spacing = float(np.sqrt(max(_area(old_mesh), 1e-30) / max(len(old_rest), 1)))
        mesh = build_mesh(old_mesh.name, result["vertices"], result["triangles"])
        for material in old_mesh.materials:
            mesh.materials.append(material)
        group_names = [group.name for group in region.vertex_groups]  # Blender 3+ keeps them on the mesh
        region.data = mesh
        for name in group_names:
            if name not in region.vertex_groups:
                region.vertex_groups.new(name=name)
        if old_mesh.users == 0:
            bpy.data.meshes.remove(old_mesh)
        nearest, distance = _nearest_old(old_rest, mesh_data.rest_positions(mesh))
        empty = _rebind_handles(region, old_members, len(old_rest), nearest, distance, spacing) if old_members else []
        _carry_weights(region, weights, nearest)
        if region.livecanvas.handles:
            live_deform.ensure_shape_keys(region)
        live_deform.refresh(region)
        remember_mesh_settings(region, self)
        message = f"Re-meshed '{region.name}' from '{source.name}': {mesh_report(result)}"
        if empty:
            self.report({"WARNING"}, message + f"; no vertices are left near handle(s) {', '.join(empty)}: "
                                               "move them onto the drawing and use Re-bind, or remove them")
        else:
            self.report({"INFO"}, message)
        return {"FINISHED"}


def _area(mesh):
    areas = np.empty(len(mesh.polygons), dtype=np.float64)
    mesh.polygons.foreach_get("area", areas)
    return float(areas.sum())


register, unregister = bpy.utils.register_classes_factory((LIVECANVAS_OT_draw_region,
                                                           LIVECANVAS_OT_remesh_from_source))

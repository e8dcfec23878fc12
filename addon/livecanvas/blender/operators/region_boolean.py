"""livecanvas.region_boolean: Join / Intersect / Subtract two regions (thesis fig. 4.3)."""
import bpy
import numpy as np
from bpy.props import EnumProperty
from mathutils import Matrix

from ...core.errors import LiveCanvasError
from ...core.planar import transform_points
from ... import native
from ...core.planar import matrix_array
from .mesh_settings_props import MeshSettingsProperties, mesh_region, mesh_report, remember_mesh_settings
from .region_object import add_region_object, build_mesh, poll_reason
from .region_sources import SOURCE_TYPES, region_loops

_LABELS = {"UNION": "Union", "INTERSECTION": "Intersection", "DIFFERENCE": "Difference"}


def _into_plane_of(loops, source_frame, source, target_frame, target):
    """Loops of `source` (in its outline's plane) in the plane of `target`'s outline; refused
    when they do not lie in it."""
    to_target = (np.linalg.inv(target_frame) @ matrix_array(target.matrix_world.inverted() @ source.matrix_world)
                 @ source_frame)
    out = []
    for loop in loops:
        xyz = transform_points([(x, y, 0.0) for x, y in loop], to_target)
        if np.abs(xyz[:, 2]).max() > 1e-5 * max(float(np.ptp(xyz[:, :2], axis=0).max()), 1.0):
            raise LiveCanvasError(f"'{source.name}' does not lie in the plane of '{target.name}'")
        out.append(xyz[:, :2].copy())
    return out


class LIVECANVAS_OT_region_boolean(MeshSettingsProperties, bpy.types.Operator):
    """Combine the active region with the other selected one into a new, freshly meshed region
    (Difference subtracts the other from the active)"""

    bl_idname = "livecanvas.region_boolean"
    bl_label = "Region Boolean"
    bl_options = {"REGISTER", "UNDO"}

    operation: EnumProperty(
        name="Operation", default="UNION",
        items=[("UNION", "Union", "Join: everything inside either region"),
               ("INTERSECTION", "Intersection", "Only what is inside both regions"),
               ("DIFFERENCE", "Difference", "The active region minus the other one")])

    @classmethod
    def poll(cls, context):
        return poll_reason(cls, [(context.active_object is None, "Select two regions (or outlines)"),
                                 (context.mode != "OBJECT", "Switch to Object Mode")])

    def draw(self, context):
        self.layout.prop(self, "operation")
        self.draw_mesh_settings(self.layout)

    def execute(self, context):
        active = context.active_object
        others = [o for o in context.selected_objects if o != active]
        if active is None or len(others) != 1 or not active.select_get():
            self.report({"ERROR"}, "select exactly two regions (the active one and one other)")
            return {"CANCELLED"}
        other = others[0]
        for obj in (active, other):
            if obj.type not in SOURCE_TYPES:
                self.report({"ERROR"}, f"'{obj.name}' is a {obj.type.lower()}, not a region")
                return {"CANCELLED"}
        wm = context.window_manager
        wm.progress_begin(0, 3)
        try:
            arguments = self.mesh_arguments()
            a, frame = region_loops(active)
            b = _into_plane_of(*region_loops(other), other, frame, active)
            loops = native.module().region_boolean(a, b, self.operation)
            wm.progress_update(1)
            if not loops:
                raise LiveCanvasError(f"the {_LABELS[self.operation].lower()} of '{active.name}' and "
                                      f"'{other.name}' is empty")
            result = mesh_region(loops, arguments)
            wm.progress_update(2)
        except (LiveCanvasError, ValueError) as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        finally:
            wm.progress_end()
        name = f"{active.name}_{_LABELS[self.operation]}_{other.name}"
        mesh = build_mesh(name, result["vertices"], result["triangles"])
        color = tuple(active.livecanvas.color) if active.livecanvas.is_region else None
        region = add_region_object(context, name, mesh, active.matrix_world @ Matrix(frame.tolist()), color=color)
        remember_mesh_settings(region, self)
        self.report({"INFO"}, f"{_LABELS[self.operation]} of '{active.name}' and '{other.name}': {mesh_report(result)}")
        return {"FINISHED"}


register, unregister = bpy.utils.register_classes_factory((LIVECANVAS_OT_region_boolean,))

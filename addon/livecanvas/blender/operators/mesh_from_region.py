"""livecanvas.mesh_from_region: a curve, Grease Pencil or mesh outline → a LiveCanvas mesh."""
import bpy

from ...core.errors import LiveCanvasError
from .mesh_settings_props import MeshSettingsProperties, OutlineProperties, mesh_report
from .outline_meshing import add_outline_region, mesh_outline
from .region_object import poll_reason
from .region_sources import SOURCE_TYPES


class LIVECANVAS_OT_mesh_from_region(MeshSettingsProperties, OutlineProperties, bpy.types.Operator):
    """Mesh the active curve, Grease Pencil or mesh outline as a new LiveCanvas region (thesis Algorithm 4)"""

    bl_idname = "livecanvas.mesh_from_region"
    bl_label = "Mesh from Region"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return poll_reason(cls, [(obj is None or obj.type not in SOURCE_TYPES,
                                  "Select a curve, Grease Pencil or mesh outline"),
                                 (context.mode != "OBJECT", "Switch to Object Mode")])

    def draw(self, context):
        self.draw_mesh_settings(self.layout)
        self.draw_outline_settings(self.layout)

    def execute(self, context):
        source = context.active_object
        wm = context.window_manager
        wm.progress_begin(0, 2)
        try:
            result, frame = mesh_outline(self, source)
            wm.progress_update(1)
        except (LiveCanvasError, ValueError) as error:
            self.report({"ERROR"}, f"'{source.name}': {error}" if source else str(error))
            return {"CANCELLED"}
        finally:
            wm.progress_end()
        add_outline_region(context, self, f"{source.name}_LiveCanvas", source, result, frame)
        self.report({"INFO"}, f"Meshed '{source.name}': {mesh_report(result)}")
        return {"FINISHED"}


register, unregister = bpy.utils.register_classes_factory((LIVECANVAS_OT_mesh_from_region,))

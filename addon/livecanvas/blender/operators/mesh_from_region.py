"""livecanvas.mesh_from_region: a curve, Grease Pencil or mesh outline → a LiveCanvas mesh."""
import bpy
from mathutils import Matrix

from ...core.errors import LiveCanvasError
from .mesh_settings_props import MeshSettingsProperties, OutlineProperties, mesh_report, remember_mesh_settings
from .outline_meshing import link_source, mesh_outline
from .region_object import add_region_object, build_mesh, poll_reason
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
        mesh = build_mesh(f"{source.name}_LiveCanvas", result["vertices"], result["triangles"])
        # The region lies in the plane its outline was drawn in.
        region = add_region_object(context, f"{source.name}_LiveCanvas", mesh,
                                   source.matrix_world @ Matrix(frame.tolist()))
        remember_mesh_settings(region, self)
        link_source(region, source, frame)
        self.report({"INFO"}, f"Meshed '{source.name}': {mesh_report(result)}")
        return {"FINISHED"}


register, unregister = bpy.utils.register_classes_factory((LIVECANVAS_OT_mesh_from_region,))

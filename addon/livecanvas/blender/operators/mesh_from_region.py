"""livecanvas.mesh_from_region: a curve, Grease Pencil or mesh outline → a LiveCanvas mesh."""
import bpy
from mathutils import Matrix

from ...core.errors import LiveCanvasError
from ... import native
from .mesh_settings_props import MeshSettingsProperties, mesh_report
from .region_object import add_region_object, build_mesh, poll_reason
from .region_sources import SOURCE_TYPES, region_loops


class LIVECANVAS_OT_mesh_from_region(MeshSettingsProperties, bpy.types.Operator):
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

    def execute(self, context):
        source = context.active_object
        wm = context.window_manager
        wm.progress_begin(0, 3)
        try:
            arguments = self.mesh_arguments()
            loops, frame = region_loops(source)
            wm.progress_update(1)
            result = native.module().mesh_region(loops, **arguments)
            wm.progress_update(2)
        except (LiveCanvasError, ValueError) as error:
            self.report({"ERROR"}, f"'{source.name}': {error}" if source else str(error))
            return {"CANCELLED"}
        finally:
            wm.progress_end()
        mesh = build_mesh(f"{source.name}_LiveCanvas", result["vertices"], result["triangles"])
        # The region lies in the plane its outline was drawn in.
        add_region_object(context, f"{source.name}_LiveCanvas", mesh, source.matrix_world @ Matrix(frame.tolist()),
                          density=self.density, seed=self.seed)
        self.report({"INFO"}, f"Meshed '{source.name}': {mesh_report(result)}")
        return {"FINISHED"}


register, unregister = bpy.utils.register_classes_factory((LIVECANVAS_OT_mesh_from_region,))

"""livecanvas.use_standard_view: the Standard view transform, which shows the paper and the
references' colours as they are (Filmic and AgX, Blender's defaults, tone-map them: the cream
paper turns grey and the colours wash out)."""
import bpy


class LIVECANVAS_OT_use_standard_view(bpy.types.Operator):
    """Show colours as they are: set the scene's view transform to Standard (Filmic and AgX grey the paper)"""

    bl_idname = "livecanvas.use_standard_view"
    bl_label = "Use Standard View"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        settings = context.scene.view_settings
        before = settings.view_transform
        settings.view_transform = "Standard"
        self.report({"INFO"}, f"View transform: {before} → Standard")
        return {"FINISHED"}


register, unregister = bpy.utils.register_classes_factory((LIVECANVAS_OT_use_standard_view,))

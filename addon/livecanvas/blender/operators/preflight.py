"""The Preflight button (Render Properties > LiveCanvas): blender/preflight.py's checks on the
open file, as a farm would run them, with the findings in the console as JSON."""
import bpy

from .. import preflight


class LIVECANVAS_OT_preflight(bpy.types.Operator):
    """Check the shot as a render farm would before submitting it: the add-on and native library,
    the version the file was saved with, every image, and every region at the first, a middle and
    the last frame (the findings are printed to the console as JSON)"""

    bl_idname = "livecanvas.preflight"
    bl_label = "Preflight"
    bl_options = {"REGISTER"}

    percentage: bpy.props.IntProperty(name="Size", default=100, min=1, max=100, subtype="PERCENTAGE",
                                      description="Size of the frames drawn, in percent of the render size")

    def execute(self, context):
        found = preflight.report(context, self.percentage)
        print(preflight.as_json(found))
        for text in found["warnings"]:
            self.report({"WARNING"}, f"Preflight: {text}")
        if not found["ok"]:
            more = len(found["problems"]) - 1
            self.report({"ERROR"}, f"Preflight: {found['problems'][0]}"
                        + (f" (and {more} more problems, listed in the console)" if more else ""))
            return {"CANCELLED"}
        self.report({"INFO"}, f"Preflight passed: {len(found['regions'])} regions at frames "
                    f"{', '.join(map(str, found['frames']))}, {len(found['images'])} images")
        return {"FINISHED"}


def register():
    bpy.utils.register_class(LIVECANVAS_OT_preflight)


def unregister():
    bpy.utils.unregister_class(LIVECANVAS_OT_preflight)

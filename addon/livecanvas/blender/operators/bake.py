"""livecanvas.bake_deformation: the deformation over the frame range, baked into shape keys
with keyframes, for export (Alembic, glTF) and other tools. Afterwards the object's deformer
is set to None, so the baked keys alone drive the mesh."""
import bpy
from bpy.props import IntProperty

from .. import live_deform, mesh_data
from ...core.errors import LiveCanvasError
from ..compat.fcurves import animated_fcurves
from .region_object import poll_reason


class LIVECANVAS_OT_bake_deformation(bpy.types.Operator):
    """Bake the active region's deformation into one shape key per frame, keyed on at its frame"""

    bl_idname = "livecanvas.bake_deformation"
    bl_label = "Bake Deformation"
    bl_options = {"REGISTER", "UNDO"}

    frame_start: IntProperty(name="Start", default=-1, description="First frame (-1 = the scene's)")
    frame_end: IntProperty(name="End", default=-1, description="Last frame (-1 = the scene's)")

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return poll_reason(cls, [(obj is None or not mesh_data.has_deformation(obj),
                                  "Select a LiveCanvas region with handles and a deformer"),
                                 (context.mode != "OBJECT", "Switch to Object Mode")])

    def invoke(self, context, _event):
        """From the UI, ask which frames to bake (the scene's range to start with)."""
        scene = context.scene
        if self.frame_start < 0:
            self.frame_start = scene.frame_start
        if self.frame_end < 0:
            self.frame_end = scene.frame_end
        return context.window_manager.invoke_props_dialog(self)

    def execute(self, context):
        scene, obj = context.scene, context.active_object
        start = scene.frame_start if self.frame_start < 0 else self.frame_start
        end = scene.frame_end if self.frame_end < 0 else self.frame_end
        if end < start:
            self.report({"ERROR"}, f"end frame {end} is before start frame {start}")
            return {"CANCELLED"}
        wm = context.window_manager
        original_frame = scene.frame_current
        frames = {}
        wm.progress_begin(start, end)
        try:
            for frame in range(start, end + 1):
                scene.frame_set(frame)
                frames[frame] = live_deform.deformed_positions(obj, context.evaluated_depsgraph_get())
                wm.progress_update(frame)
        except (LiveCanvasError, ValueError) as error:
            self.report({"ERROR"}, f"'{obj.name}' at frame {scene.frame_current}: {error}")
            return {"CANCELLED"}
        finally:
            wm.progress_end()
            scene.frame_set(original_frame)
        obj.livecanvas.deformer = "NONE"
        if obj.data.shape_keys is None:
            obj.shape_key_add(name="Basis", from_mix=False)  # the rest pose
        live = obj.data.shape_keys.key_blocks.get(live_deform.SHAPE_KEY)
        if live is not None:
            obj.shape_key_remove(live)
        for frame, positions in frames.items():
            key = obj.shape_key_add(name=f"LiveCanvas_{frame:04d}", from_mix=False)
            key.data.foreach_set("co", positions.astype("float32").ravel())
            for f, value in ((frame - 1, 0.0), (frame, 1.0), (frame + 1, 0.0)):
                key.value = value
                key.keyframe_insert("value", frame=f)
        for fcurve in animated_fcurves(obj.data.shape_keys):
            for point in fcurve.keyframe_points:
                point.interpolation = "LINEAR"
        self.report({"INFO"}, f"Baked '{obj.name}' frames {start}–{end} into {len(frames)} shape keys")
        return {"FINISHED"}


register, unregister = bpy.utils.register_classes_factory((LIVECANVAS_OT_bake_deformation,))

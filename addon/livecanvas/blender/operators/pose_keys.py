"""livecanvas.key_pose / livecanvas.delete_pose_key: the thesis's "add key frame" (§4.3): the
whole pose of a region, every handle's location, rotation and scale, keyed (or un-keyed) at the
current frame in one step. The keys of one region share an action group named after it, so
the Dope Sheet shows them together under each handle."""
import bpy

from .region_object import active_region_with_handles

_ROTATION_PATHS = {"QUATERNION": "rotation_quaternion", "AXIS_ANGLE": "rotation_axis_angle"}


def pose_paths(handle):
    """The transform properties a pose key sets on a handle object."""
    return ("location", _ROTATION_PATHS.get(handle.rotation_mode, "rotation_euler"), "scale")


def handle_objects(region):
    """The region's handle objects, each once, in handle order."""
    seen = []
    for handle in region.livecanvas.handles:
        if handle.object is not None and handle.object not in seen:
            seen.append(handle.object)
    return seen


class _PoseOperator:
    @classmethod
    def poll(cls, context):
        if active_region_with_handles(context) is None:
            cls.poll_message_set("Select a LiveCanvas region that has handles")
            return False
        return True


class LIVECANVAS_OT_key_pose(_PoseOperator, bpy.types.Operator):
    """Key the region's pose at the current frame: location, rotation and scale of every handle"""

    bl_idname = "livecanvas.key_pose"
    bl_label = "Key Pose"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        region = active_region_with_handles(context)
        frame = context.scene.frame_current
        handles = handle_objects(region)
        if not handles:
            self.report({"ERROR"}, f"'{region.name}': every handle has lost its handle object; re-bind them")
            return {"CANCELLED"}
        for obj in handles:
            for path in pose_paths(obj):
                obj.keyframe_insert(path, frame=frame, group=region.name)
        self.report({"INFO"}, f"Keyed the pose of '{region.name}' at frame {frame} ({len(handles)} handles)")
        return {"FINISHED"}


class LIVECANVAS_OT_delete_pose_key(_PoseOperator, bpy.types.Operator):
    """Remove the region's pose key at the current frame from every handle"""

    bl_idname = "livecanvas.delete_pose_key"
    bl_label = "Delete Pose Key"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        region = active_region_with_handles(context)
        frame = context.scene.frame_current
        removed = 0
        for obj in handle_objects(region):
            for path in pose_paths(obj):
                try:
                    removed += bool(obj.keyframe_delete(path, frame=frame))
                except RuntimeError:  # no F-curve or no key there on this property
                    pass
        if removed == 0:
            self.report({"ERROR"}, f"'{region.name}' has no pose key at frame {frame}")
            return {"CANCELLED"}
        self.report({"INFO"}, f"Removed the pose key of '{region.name}' at frame {frame}")
        return {"FINISHED"}


register, unregister = bpy.utils.register_classes_factory((LIVECANVAS_OT_key_pose, LIVECANVAS_OT_delete_pose_key))

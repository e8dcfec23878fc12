"""livecanvas.timing_preset: the thesis's Interpolation Editor (fig. 4.6) on Blender keys.

Applies to the selected keyframes of the selected objects' F-curves (and of the active
region's handle objects). Each segment between two selected keys gets the preset's timing.
"""
import bpy
from bpy.props import EnumProperty, FloatProperty

from ...core.errors import LiveCanvasError
from ...core.timing import PRESETS, bezier_handles
from ..compat.fcurves import animated_fcurves


class LIVECANVAS_OT_timing_preset(bpy.types.Operator):
    """Set the timing of the selected keys: linear, ease in/out, constant, or a cubic-Bézier
    timing curve (x1, y1, x2, y2) as in LiveCanvas"""

    bl_idname = "livecanvas.timing_preset"
    bl_label = "Timing Preset"
    bl_options = {"REGISTER", "UNDO"}

    preset: EnumProperty(
        name="Timing", default="EASE_IN_OUT",
        items=[("LINEAR", "Linear", "Constant speed: {(0,0),(1,1)}"),
               ("EASE_IN", "Ease In", "Start slowly: {(1,0),(1,1)}"),
               ("EASE_OUT", "Ease Out", "End slowly: {(0,1),(1,1)}"),
               ("EASE_IN_OUT", "Ease In-Out", "Slow at both ends: {(1,0),(0,1)}"),
               ("CONSTANT", "Constant", "Hold each key until the next: pure key-frame animation"),
               ("BEZIER", "Bézier", "A timing curve from (0,0) to (1,1) through (x1,y1) and (x2,y2)")])
    x1: FloatProperty(name="x1", default=0.42, min=0.0, max=1.0)
    y1: FloatProperty(name="y1", default=0.0, soft_min=-1.0, soft_max=2.0)
    x2: FloatProperty(name="x2", default=0.58, min=0.0, max=1.0)
    y2: FloatProperty(name="y2", default=1.0, soft_min=-1.0, soft_max=2.0)

    def draw(self, context):
        self.layout.prop(self, "preset")
        if self.preset == "BEZIER":
            row = self.layout.row(align=True)
            for name in ("x1", "y1", "x2", "y2"):
                row.prop(self, name)

    def execute(self, context):
        objects = set(context.selected_objects)
        region = context.active_object
        if region is not None and region.type == "MESH" and region.livecanvas.is_region:
            objects.update(h.object for h in region.livecanvas.handles if h.object is not None)
        segments = 0
        try:
            for obj in objects:
                for fcurve in animated_fcurves(obj):
                    segments += self._apply(fcurve)
        except LiveCanvasError as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        if segments == 0:
            self.report({"ERROR"}, "no selected keys: select at least two keys of a curve")
            return {"CANCELLED"}
        self.report({"INFO"}, f"Timing '{self.preset.lower()}' on {segments} key segment(s)")
        return {"FINISHED"}

    def _apply(self, fcurve):
        keys = [k for k in fcurve.keyframe_points if k.select_control_point]
        return set_timing(fcurve, keys, self.preset, (self.x1, self.y1, self.x2, self.y2))


def set_timing(fcurve, keys, preset, bezier=(0.42, 0.0, 0.58, 1.0)):
    """Gives each segment between consecutive `keys` of `fcurve` the preset's timing (bezier:
    the BEZIER preset's x1, y1, x2, y2). Returns the number of segments."""
    keys = sorted(keys, key=lambda k: k.co[0])
    if preset in ("LINEAR", "CONSTANT"):
        for key in keys:
            key.interpolation = preset
        fcurve.update()
        return max(0, len(keys) - 1)
    x1, y1, x2, y2 = bezier if preset == "BEZIER" else PRESETS[preset]
    for a, b in zip(keys, keys[1:]):
        right, left = bezier_handles(a.co[0], a.co[1], b.co[0], b.co[1], x1, y1, x2, y2)
        a.interpolation = "BEZIER"
        a.handle_right_type = "FREE"
        b.handle_left_type = "FREE"
        a.handle_right = right
        b.handle_left = left
    fcurve.update()
    return max(0, len(keys) - 1)


register, unregister = bpy.utils.register_classes_factory((LIVECANVAS_OT_timing_preset,))

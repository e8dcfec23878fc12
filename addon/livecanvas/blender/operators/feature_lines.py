"""Feature lines for the FEATURE deformer: pairs of handles (default: consecutive handles).

livecanvas.feature_line_add     adds a line between two handles
livecanvas.feature_line_remove  removes one (with none left, consecutive handles are used)
"""
import bpy
from bpy.props import IntProperty

from .. import live_deform
from ...core.collection_items import index_to_remove
from .region_object import active_region, poll_reason


class LIVECANVAS_OT_feature_line_add(bpy.types.Operator):
    """Add a feature line between two handles of the active region"""

    bl_idname = "livecanvas.feature_line_add"
    bl_label = "Add Feature Line"
    bl_options = {"REGISTER", "UNDO"}

    start: IntProperty(name="From Handle", default=0, min=0)
    end: IntProperty(name="To Handle", default=1, min=0)

    @classmethod
    def poll(cls, context):
        obj = active_region(context)
        return poll_reason(cls, [(obj is None, "Select a LiveCanvas region"),
                                 (obj is not None and len(obj.livecanvas.handles) < 2,
                                  "A feature line joins two handles: add at least two")])

    def execute(self, context):
        obj = active_region(context)
        count = len(obj.livecanvas.handles)
        if self.start == self.end or max(self.start, self.end) >= count:
            self.report({"ERROR"}, f"a feature line joins two different handles among 0…{count - 1}")
            return {"CANCELLED"}
        line = obj.livecanvas.feature_lines.add()
        line.start, line.end = self.start, self.end
        live_deform.refresh(obj)
        return {"FINISHED"}


class LIVECANVAS_OT_feature_line_remove(bpy.types.Operator):
    """Remove a feature line (with none left, consecutive handles are joined)"""

    bl_idname = "livecanvas.feature_line_remove"
    bl_label = "Remove Feature Line"
    bl_options = {"REGISTER", "UNDO"}

    index: IntProperty(name="Index", default=-1, description="Line to remove (-1 = the last)")

    @classmethod
    def poll(cls, context):
        obj = active_region(context)
        return poll_reason(cls, [(obj is None or len(obj.livecanvas.feature_lines) == 0,
                                  "The region has no feature lines")])

    def execute(self, context):
        obj = active_region(context)
        lines = obj.livecanvas.feature_lines
        index = index_to_remove(self, lines, len(lines) - 1, "feature line")
        if index is None:
            return {"CANCELLED"}
        lines.remove(index)
        live_deform.refresh(obj)
        return {"FINISHED"}


_classes = (LIVECANVAS_OT_feature_line_add, LIVECANVAS_OT_feature_line_remove)

register, unregister = bpy.utils.register_classes_factory(_classes)

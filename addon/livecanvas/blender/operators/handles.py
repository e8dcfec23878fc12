"""Handles: vertex groups bound to handle objects (thesis control points).

livecanvas.add_handle    selected vertices (edit mode) → vertex group + Empty at their centroid
livecanvas.remove_handle the active handle (its vertex group, and its Empty unless kept)
livecanvas.rebind_handle the active handle's current transform becomes its rest transform
livecanvas.select_handle selects the active handle's object
"""
import bpy
import numpy as np
from bpy.props import BoolProperty, FloatProperty, IntProperty

from .. import live_deform, mesh_data
from ...core.collection_items import active_after_removal, index_to_remove
from .region_object import active_region, active_region_with_handles, poll_reason


def bind_handle(obj, handle):
    """Records the handle object's current transform, relative to the region, as its rest."""
    handle.rest_matrix = obj.matrix_world.inverted() @ handle.object.matrix_world


class LIVECANVAS_OT_add_handle(bpy.types.Operator):
    """Make the selected vertices a handle: a vertex group moved rigidly by a new Empty at their centre"""

    bl_idname = "livecanvas.add_handle"
    bl_label = "Add Handle"
    bl_options = {"REGISTER", "UNDO"}

    size: FloatProperty(name="Display Size", default=0.25, min=0.001, description="Size of the handle Empty")

    @classmethod
    def poll(cls, context):
        return poll_reason(cls, [(active_region(context) is None, "Select a LiveCanvas region"),
                                 (context.mode != "EDIT_MESH",
                                  "Tab into Edit Mode and select the vertices the handle moves")])

    def execute(self, context):
        obj = active_region(context)
        bpy.ops.object.mode_set(mode="OBJECT")  # flush the edit-mode selection into the mesh
        try:
            mesh = obj.data
            selected = np.zeros(len(mesh.vertices), dtype=bool)
            mesh.vertices.foreach_get("select", selected)
            indices = np.flatnonzero(selected)
            if len(indices) == 0:
                self.report({"ERROR"}, "select the vertices the handle should move")
                return {"CANCELLED"}
            handle_groups = {obj.vertex_groups[h.vertex_group].index: h.vertex_group
                             for h in obj.livecanvas.handles if h.vertex_group in obj.vertex_groups}
            for i in indices:
                for membership in mesh.vertices[int(i)].groups:
                    if membership.group in handle_groups:
                        self.report({"ERROR"}, f"vertex {i} already belongs to handle '{handle_groups[membership.group]}'; "
                                               "a vertex can be in one handle only")
                        return {"CANCELLED"}
            name = new_handle(obj, indices, self.size).vertex_group
        finally:
            bpy.ops.object.mode_set(mode="EDIT")
        self.report({"INFO"}, f"Handle '{name}': {len(indices)} vertices")
        return {"FINISHED"}


def new_handle(obj, indices, size=0.25):
    """A new handle of the region obj: a vertex group of `indices` and an Empty at their rest
    centroid, parented to obj, bound there. Returns the LiveCanvasHandle."""
    rest = mesh_data.rest_positions(obj.data)
    centre = rest[np.asarray(indices)].mean(axis=0)
    name = f"{obj.name}_Handle{len(obj.livecanvas.handles) + 1}"
    group = obj.vertex_groups.new(name=name)
    group.add([int(i) for i in indices], 1.0, "REPLACE")
    empty = bpy.data.objects.new(name, None)
    empty.empty_display_type = "CIRCLE"
    empty.show_in_front = True  # not hidden under the mesh in Solid view
    empty.empty_display_size = size
    for collection in obj.users_collection:
        collection.objects.link(empty)
    # Parented to the region so the whole character moves with its object.
    empty.parent = obj
    empty.matrix_world = obj.matrix_world @ _translation(centre)
    handle = obj.livecanvas.handles.add()
    handle.object = empty
    handle.vertex_group = group.name
    bind_handle(obj, handle)
    obj.livecanvas.active_handle = len(obj.livecanvas.handles) - 1
    live_deform.ensure_shape_keys(obj)
    live_deform.refresh(obj)
    return handle


def _translation(xyz):
    from mathutils import Matrix, Vector

    return Matrix.Translation(Vector(tuple(float(c) for c in xyz)))


class LIVECANVAS_OT_remove_handle(bpy.types.Operator):
    """Remove the active handle and its vertex group (and its Empty unless Keep Object)"""

    bl_idname = "livecanvas.remove_handle"
    bl_label = "Remove Handle"
    bl_options = {"REGISTER", "UNDO"}

    index: IntProperty(name="Index", default=-1, description="Handle to remove (-1 = the active one)")
    keep_object: BoolProperty(name="Keep Object", default=False)

    @classmethod
    def poll(cls, context):
        return poll_reason(cls, [(active_region_with_handles(context) is None,
                                  "Select a LiveCanvas region that has handles")])

    def execute(self, context):
        obj = active_region(context)
        settings = obj.livecanvas
        index = index_to_remove(self, settings.handles, settings.active_handle, "handle")
        if index is None:
            return {"CANCELLED"}
        handle = settings.handles[index]
        name = handle.vertex_group
        group = obj.vertex_groups.get(handle.vertex_group)
        if group is not None:
            obj.vertex_groups.remove(group)
        if handle.object is not None and not self.keep_object:
            bpy.data.objects.remove(handle.object)
        settings.handles.remove(index)
        settings.active_handle = active_after_removal(settings.active_handle, index, len(settings.handles))
        live_deform.refresh(obj)
        if len(settings.handles) == 0 and obj.data.shape_keys and live_deform.SHAPE_KEY in obj.data.shape_keys.key_blocks:
            obj.shape_key_remove(obj.data.shape_keys.key_blocks[live_deform.SHAPE_KEY])  # back to rest
        self.report({"INFO"}, f"Removed handle '{name}'")
        return {"FINISHED"}


class LIVECANVAS_OT_rebind_handle(bpy.types.Operator):
    """Take the active handle's current transform as its rest: the mesh is at rest for it again"""

    bl_idname = "livecanvas.rebind_handle"
    bl_label = "Re-bind Handle"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        return poll_reason(cls, [(active_region_with_handles(context) is None,
                                  "Select a LiveCanvas region that has handles")])

    def execute(self, context):
        obj = active_region(context)
        handle = obj.livecanvas.handles[obj.livecanvas.active_handle]
        if handle.object is None:
            self.report({"ERROR"}, "the handle has no object; pick one in the handle list first")
            return {"CANCELLED"}
        bind_handle(obj, handle)
        live_deform.refresh(obj)
        self.report({"INFO"}, f"Re-bound '{handle.vertex_group}' at its current transform")
        return {"FINISHED"}


class LIVECANVAS_OT_select_handle(bpy.types.Operator):
    """Select the active handle's object (to move, rotate, scale and key it)"""

    bl_idname = "livecanvas.select_handle"
    bl_label = "Select Handle"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        return poll_reason(cls, [(active_region_with_handles(context) is None,
                                  "Select a LiveCanvas region that has handles"),
                                 (context.mode != "OBJECT", "Switch to Object Mode")])

    def execute(self, context):
        obj = active_region(context)
        handle = obj.livecanvas.handles[obj.livecanvas.active_handle]
        if handle.object is None:
            self.report({"ERROR"}, "the handle has no object")
            return {"CANCELLED"}
        for other in context.selected_objects:
            other.select_set(False)
        handle.object.select_set(True)
        context.view_layer.objects.active = handle.object
        return {"FINISHED"}


_classes = (LIVECANVAS_OT_add_handle, LIVECANVAS_OT_remove_handle, LIVECANVAS_OT_rebind_handle, LIVECANVAS_OT_select_handle)

register, unregister = bpy.utils.register_classes_factory(_classes)

"""Panels: render settings, per-object region settings, and the 3D View sidebar tools."""
import bpy


class LIVECANVAS_PT_render(bpy.types.Panel):
    bl_label = "LiveCanvas"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "render"
    COMPAT_ENGINES = {"LIVECANVAS"}

    @classmethod
    def poll(cls, context):
        return context.engine in cls.COMPAT_ENGINES

    def draw(self, context):
        settings = context.scene.livecanvas
        layout = self.layout
        layout.use_property_split = True
        layout.prop(settings, "paper_color")
        layout.prop(settings, "samples")
        layout.prop(context.scene.render, "film_transparent")


class LIVECANVAS_PT_object(bpy.types.Panel):
    bl_label = "LiveCanvas"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "object"

    @classmethod
    def poll(cls, context):
        return context.object is not None and context.object.type == "MESH"

    def draw_header(self, context):
        self.layout.prop(context.object.livecanvas, "is_region", text="")

    def draw(self, context):
        settings = context.object.livecanvas
        layout = self.layout
        layout.use_property_split = True
        layout.active = settings.is_region
        layout.prop(settings, "color")
        layout.prop(settings, "order_offset")


class LIVECANVAS_PT_tools(bpy.types.Panel):
    bl_label = "LiveCanvas"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "LiveCanvas"

    def draw(self, context):
        layout = self.layout
        column = layout.column(align=True)
        column.operator("livecanvas.mesh_from_region", icon="MESH_DATA")
        column.operator("livecanvas.mesh_from_image", icon="IMAGE_DATA")
        row = layout.row(align=True)
        for op, icon in (("UNION", "SELECT_EXTEND"), ("INTERSECTION", "SELECT_INTERSECT"), ("DIFFERENCE", "SELECT_SUBTRACT")):
            row.operator("livecanvas.region_boolean", text=op.title(), icon=icon).operation = op


_classes = (LIVECANVAS_PT_render, LIVECANVAS_PT_object, LIVECANVAS_PT_tools)


def register():
    for cls in _classes:
        bpy.utils.register_class(cls)


def unregister():
    for cls in reversed(_classes):
        bpy.utils.unregister_class(cls)

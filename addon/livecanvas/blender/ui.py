"""Panels: render settings, per-object region settings, and the 3D View sidebar tools."""
import textwrap

import bpy

from . import live_deform


def wrapped_label(layout, context, text, icon="INFO"):
    """A sentence over as many lines as the panel's width needs: a plain label is cut to
    "The Filmic v… colours out" in the default layout's narrow Properties editor."""
    scale = context.preferences.system.ui_scale
    width = max(16, int((context.region.width if context.region else 300) / (7.0 * scale)) - 4)
    column = layout.column(align=True)
    for i, line in enumerate(textwrap.wrap(text, width)):
        column.label(text=line, icon=icon if i == 0 else "BLANK1")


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
        view = context.scene.view_settings.view_transform
        if view != "Standard":
            box = layout.box()
            wrapped_label(box, context, f"The {view} view transform greys the paper and washes colours out")
            box.operator("livecanvas.use_standard_view", icon="COLOR")
        layout.use_property_split = True
        layout.prop(settings, "paper_color")
        layout.prop(settings, "samples")
        layout.prop(settings, "coarse_preview")
        layout.prop(context.scene.render, "film_transparent")
        layout.prop(settings, "strict_references")
        layout.prop(settings, "paper_texture")
        if settings.paper_texture == "IMAGE":
            layout.template_ID(settings, "paper_image", open="image.open")
        if settings.paper_texture != "NONE":
            layout.prop(settings, "paper_strength")
            layout.prop(settings, "paper_scale")
        layout.operator("livecanvas.preflight", icon="CHECKMARK")


class LIVECANVAS_PT_passes(bpy.types.Panel):
    bl_label = "LiveCanvas Passes"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "view_layer"
    COMPAT_ENGINES = {"LIVECANVAS"}

    @classmethod
    def poll(cls, context):
        return context.engine in cls.COMPAT_ENGINES

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.prop(context.view_layer.livecanvas, "use_pass_coverage")
        layout.prop(context.view_layer, "use_pass_object_index")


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
        layout.prop(settings, "style")
        if settings.is_region:
            _what_is_missing(layout, context, settings)
        layout.prop(settings, "color")
        if settings.style == "DOTS":
            layout.prop(settings, "dot_size")
            layout.prop(settings, "dot_size_jitter")
            layout.prop(settings, "dot_size_by_tone")
            layout.prop(settings, "color_jitter")
        elif settings.style == "MESH":
            layout.prop(settings, "line_width")
        layout.prop(settings, "show_mesh_overlay")
        layout.prop(settings, "order_offset")
        layout.prop(settings, "hide_behind")
        layout.prop(settings, "hold")
        if settings.source is not None:
            row = layout.row(align=True)
            row.prop(settings, "source")
            row.operator("livecanvas.remesh_from_source", text="", icon="FILE_REFRESH")


# Which stroke settings each style uses (the panel shows only those).
_STYLE_SETTINGS = {
    "SKETCHY": ("length", "width", "taper", "angle", "follow_reference", "angle_jitter", "size_jitter"),
    "BRUSH": ("brush", "brush_image", "size", "aspect", "angle", "follow_reference", "angle_jitter", "size_jitter"),
    "MOSAIC": ("tile_size", "grout", "grout_color", "mosaic_iterations", "edge_threshold", "plan_resolution",
               "stroke_seed"),
    "HALFTONE": ("dot_size", "threshold"),
    "SAND": ("size", "threshold", "size_jitter"),
    "PAINTERLY": ("brush_radii", "error_threshold", "blur_factor", "grid_factor", "min_length", "max_length",
                  "curvature_filter", "plan_resolution", "stroke_seed"),
    "STIPPLE": ("dot_size",),
    "CONTOUR": ("width", "taper", "contour_passes", "wobble", "length", "stroke_seed"),
}
_SHARED = ("use_reference_color", "pencil_color", "color_jitter", "opacity", "boil")


_ON_PARTICLES = {"DOTS", "SKETCHY", "BRUSH", "HALFTONE", "SAND", "STIPPLE"}
_PLANNED = {"MOSAIC": "tiles", "PAINTERLY": "strokes"}


def _what_is_missing(layout, context, settings):
    """One sentence, and the button that fixes it, where the style lacks what it draws from."""
    style = settings.style
    if style in _ON_PARTICLES and not any(p.enabled and p.count > 0 for p in settings.particle_passes):
        box = layout.box()
        wrapped_label(box, context, f"{style.title()} draws on particles, and this region has none enabled")
        box.operator("livecanvas.particle_pass_add", icon="ADD")
    elif style in _PLANNED and len(settings.references) == 0:
        box = layout.box()
        wrapped_label(box, context, f"{style.title()} {_PLANNED[style]} take the object's color until it has a reference")
        box.operator("livecanvas.reference_add", icon="ADD")


class LIVECANVAS_PT_strokes(bpy.types.Panel):
    bl_label = "Strokes"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "object"
    bl_parent_id = "LIVECANVAS_PT_object"

    @classmethod
    def poll(cls, context):
        return context.object is not None and context.object.livecanvas.style in _STYLE_SETTINGS

    def draw(self, context):
        settings = context.object.livecanvas
        stroke = settings.stroke
        layout = self.layout
        layout.use_property_split = True
        for name in _STYLE_SETTINGS[settings.style]:
            if name == "brush_image" and stroke.brush != "IMAGE":
                continue
            layout.prop(stroke, name)
        layout.separator()
        for name in _SHARED:
            if name == "pencil_color" and stroke.use_reference_color and settings.style != "CONTOUR":
                continue
            layout.prop(stroke, name)


class LIVECANVAS_UL_passes(bpy.types.UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_property, index=0):
        row = layout.row(align=True)
        row.prop(item, "enabled", text="")
        row.label(text=f"{item.distribution.replace('_', ' ').title()}: {item.count}", icon="PARTICLES")


class LIVECANVAS_PT_particles(bpy.types.Panel):
    bl_label = "Particles"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "object"
    bl_parent_id = "LIVECANVAS_PT_object"

    def draw(self, context):
        settings = context.object.livecanvas
        layout = self.layout
        row = layout.row()
        row.template_list("LIVECANVAS_UL_passes", "", settings, "particle_passes", settings, "active_pass", rows=2)
        column = row.column(align=True)
        column.operator("livecanvas.particle_pass_add", icon="ADD", text="")
        column.operator("livecanvas.particle_pass_remove", icon="REMOVE", text="")
        if not settings.particle_passes:
            return
        p = settings.particle_passes[min(settings.active_pass, len(settings.particle_passes) - 1)]
        layout.use_property_split = True
        layout.prop(p, "distribution")
        layout.prop(p, "count")
        layout.prop(p, "seed")
        if p.distribution in ("TONE", "STIPPLE"):
            layout.prop(p, "tone_reference")
        if p.distribution == "TONE":
            layout.prop(p, "coverage")
        if p.distribution == "STIPPLE":
            layout.prop(p, "stipple_iterations")
            layout.prop(p, "stipple_resolution")


class LIVECANVAS_UL_references(bpy.types.UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_property, index=0):
        icons = {"IMAGE": "IMAGE_DATA", "COLOR": "COLOR", "LINEAR": "IPO_LINEAR", "RADIAL": "SPHERECURVE"}
        layout.label(text=f"{index}: {item.name}", icon=icons.get(item.kind, "DOT"))


class LIVECANVAS_PT_references(bpy.types.Panel):
    bl_label = "References"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "object"
    bl_parent_id = "LIVECANVAS_PT_object"

    def draw(self, context):
        settings = context.object.livecanvas
        layout = self.layout
        row = layout.row()
        row.template_list("LIVECANVAS_UL_references", "", settings, "references", settings, "active_reference", rows=2)
        column = row.column(align=True)
        column.operator_menu_enum("livecanvas.reference_add", "kind", icon="ADD", text="")
        column.operator("livecanvas.reference_remove", icon="REMOVE", text="")
        column.operator_menu_enum("livecanvas.reference_project", "source", icon="UV", text="")
        layout.use_property_split = True
        layout.prop(settings, "reference_index")
        if not settings.references:
            return
        reference = settings.references[min(settings.active_reference, len(settings.references) - 1)]
        layout.prop(reference, "kind")
        if reference.kind == "IMAGE":
            layout.template_ID(reference, "image", open="image.open")
        else:
            layout.prop(reference, "color")
        if reference.kind in ("LINEAR", "RADIAL"):
            layout.prop(reference, "color_b")
            layout.prop(reference, "gradient_start")
            layout.prop(reference, "gradient_end")
        if reference.kind != "COLOR":
            layout.prop_search(reference, "uv_map", context.object.data, "uv_layers")
            layout.prop(reference, "projection")
            if reference.projection == "SHARED":
                layout.prop(reference, "shared_bounds")
            layout.prop(reference, "alignment")


class LIVECANVAS_UL_handles(bpy.types.UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_property, index=0):
        row = layout.row(align=True)
        row.prop(item, "object", text="", icon="EMPTY_DATA")  # the handle, by its object's name
        if item.object is None or item.vertex_group != item.object.name:
            row.label(text=item.vertex_group or "(no group)")


class LIVECANVAS_PT_deform(bpy.types.Panel):
    bl_label = "Handles and Deformer"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "object"
    bl_parent_id = "LIVECANVAS_PT_object"

    def draw(self, context):
        obj = context.object
        settings = obj.livecanvas
        layout = self.layout
        layout.prop(settings, "deformer")
        if settings.deformer == "ARAP":
            layout.prop(settings, "fold_free")
        inverted = live_deform.inverted_triangles(obj)
        if inverted:
            hint = "" if settings.deformer == "ARAP" and settings.fold_free else (
                "; try ARAP with Fold-Free" if settings.deformer != "ARAP" else "; turn on Fold-Free")
            layout.label(text=f"{inverted} triangles turned inside out at this frame{hint}", icon="ERROR")
        if settings.deformer == "TPS":
            layout.prop(settings, "tps_regularization")
        elif settings.deformer == "FEATURE":
            row = layout.row(align=True)
            for name in ("feature_a", "feature_b", "feature_p"):
                row.prop(settings, name)
            layout.prop(settings, "feature_uniform_scale")
            box = layout.box()
            box.label(text="Feature lines" if settings.feature_lines else "Feature lines: consecutive handles")
            for line in settings.feature_lines:
                row = box.row(align=True)
                row.prop(line, "start")
                row.prop(line, "end")
            row = box.row(align=True)
            row.operator("livecanvas.feature_line_add", icon="ADD")
            row.operator("livecanvas.feature_line_remove", icon="REMOVE")
        row = layout.row()
        row.template_list("LIVECANVAS_UL_handles", "", settings, "handles", settings, "active_handle", rows=3)
        column = row.column(align=True)
        column.operator("livecanvas.add_handle", icon="ADD", text="")
        column.operator("livecanvas.remove_handle", icon="REMOVE", text="")
        column.operator("livecanvas.select_handle", icon="RESTRICT_SELECT_OFF", text="")
        column.operator("livecanvas.rebind_handle", icon="FILE_REFRESH", text="")
        row = layout.row(align=True)
        row.operator("livecanvas.key_pose", icon="KEY_HLT")
        row.operator("livecanvas.delete_pose_key", icon="KEY_DEHLT")
        layout.operator("livecanvas.bake_deformation", icon="SHAPEKEY_DATA")
        error = live_deform.last_error(obj)
        if error:
            layout.label(text=error, icon="ERROR")


class LIVECANVAS_PT_tools(bpy.types.Panel):
    bl_label = "LiveCanvas"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "LiveCanvas"

    def draw(self, context):
        layout = self.layout
        column = layout.column(align=True)
        column.operator("livecanvas.draw_region", icon="GREASEPENCIL")
        column.operator("livecanvas.mesh_from_region", icon="MESH_DATA")
        column.operator("livecanvas.mesh_from_image", icon="IMAGE_DATA")
        column.operator("livecanvas.remesh_from_source", icon="FILE_REFRESH")
        column = layout.column(align=True)  # one per line: a row cuts the labels in a narrow sidebar
        for op, icon in (("UNION", "SELECT_EXTEND"), ("INTERSECTION", "SELECT_INTERSECT"), ("DIFFERENCE", "SELECT_SUBTRACT")):
            column.operator("livecanvas.region_boolean", text=op.title(), icon=icon).operation = op
        layout.operator("livecanvas.add_handle", icon="EMPTY_DATA")
        row = layout.row(align=True)
        row.operator("livecanvas.key_pose", icon="KEY_HLT", text="Key Pose")
        row.operator("livecanvas.delete_pose_key", icon="KEY_DEHLT", text="Delete")
        layout.operator_menu_enum("livecanvas.timing_preset", "preset", icon="IPO_EASE_IN_OUT")


class LIVECANVAS_PT_onion_skin(bpy.types.Panel):
    bl_label = "Onion Skinning"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "LiveCanvas"
    bl_parent_id = "LIVECANVAS_PT_tools"

    def draw_header(self, context):
        self.layout.prop(context.scene.livecanvas.onion, "use", text="")

    def draw(self, context):
        onion = context.scene.livecanvas.onion
        layout = self.layout
        layout.use_property_split = True
        layout.active = onion.use
        layout.prop(onion, "mode")
        column = layout.column(align=True)
        column.prop(onion, "before")
        column.prop(onion, "after")
        if onion.mode == "FRAMES":
            column.prop(onion, "step")
        column = layout.column(align=True)
        column.prop(onion, "color_before", text="Color Before")
        column.prop(onion, "color_after", text="After")
        layout.prop(onion, "opacity")
        layout.prop(onion, "use_fade")
        layout.prop(onion, "draw")
        obj = context.active_object
        if obj is not None and obj.type == "MESH" and obj.livecanvas.is_region:
            layout.prop(obj.livecanvas, "use_onion_skin", text=f"Show '{obj.name}'")


_classes = (LIVECANVAS_PT_render, LIVECANVAS_PT_passes, LIVECANVAS_PT_object, LIVECANVAS_UL_handles, LIVECANVAS_PT_deform,
            LIVECANVAS_PT_strokes, LIVECANVAS_UL_passes, LIVECANVAS_PT_particles, LIVECANVAS_UL_references, LIVECANVAS_PT_references,
            LIVECANVAS_PT_tools, LIVECANVAS_PT_onion_skin)

register, unregister = bpy.utils.register_classes_factory(_classes)

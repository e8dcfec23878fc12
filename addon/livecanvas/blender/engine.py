"""The RenderEngine `LIVECANVAS`: thin, one line per callback into render.py and viewport.py."""
import bpy

from .. import native
from . import render, viewport


class LiveCanvasRenderEngine(bpy.types.RenderEngine):
    bl_idname = "LIVECANVAS"
    bl_label = "LiveCanvas"
    bl_use_preview = False
    bl_use_postprocess = True

    def render(self, depsgraph):
        render.render_frame(self, depsgraph)

    def update_render_passes(self, scene=None, renderlayer=None):
        self.register_pass(scene, renderlayer, "Combined", 4, "RGBA", "COLOR")
        for name, channels, ids, kind in render.wanted_passes(renderlayer):
            self.register_pass(scene, renderlayer, name, channels, ids, kind)

    def view_update(self, context, depsgraph):
        viewport.view_update(self, context, depsgraph)

    def view_draw(self, context, depsgraph):
        viewport.view_draw(self, context, depsgraph)


# Panels that every engine should show (output, format, dimensions, colour management…).
_COMPATIBLE_PANELS = (
    "RENDER_PT_format", "RENDER_PT_frame_range", "RENDER_PT_output", "RENDER_PT_encoding",
    "RENDER_PT_encoding_video", "RENDER_PT_encoding_audio", "RENDER_PT_color_management",
    "RENDER_PT_color_management_curves", "RENDER_PT_film", "RENDER_PT_stamp",
    "RENDER_PT_stamp_note", "RENDER_PT_stamp_burn", "RENDER_PT_post_processing",
    "DATA_PT_context_mesh", "DATA_PT_vertex_groups", "DATA_PT_uv_texture", "DATA_PT_customdata",
    "DATA_PT_context_camera", "DATA_PT_camera", "DATA_PT_camera_display", "DATA_PT_lens",
    "OBJECT_PT_context_object", "OBJECT_PT_transform", "OBJECT_PT_relations",
    "OBJECT_PT_collections", "OBJECT_PT_visibility", "OBJECT_PT_display",
)


def _panels():
    for name in _COMPATIBLE_PANELS:
        panel = getattr(bpy.types, name, None)
        if panel is not None and hasattr(panel, "COMPAT_ENGINES"):
            yield panel


_registered = False


def register():
    """Registers the engine only where the native library loads: a render engine that cannot
    draw would offer itself and then fail every frame. The reason goes to the console here and
    to the add-on's preferences."""
    global _registered
    problem = native.problem()
    if problem is not None:
        print(f"LiveCanvas: {problem}; the LiveCanvas render engine is not available", flush=True)
        return
    bpy.utils.register_class(LiveCanvasRenderEngine)
    for panel in _panels():
        panel.COMPAT_ENGINES.add(LiveCanvasRenderEngine.bl_idname)
    _registered = True


def unregister():
    global _registered
    if not _registered:
        return
    _registered = False
    for panel in _panels():
        panel.COMPAT_ENGINES.discard(LiveCanvasRenderEngine.bl_idname)
    bpy.utils.unregister_class(LiveCanvasRenderEngine)

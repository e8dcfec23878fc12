"""Add-on preferences (Edit > Preferences > Add-ons > LiveCanvas): settings of the process,
not of a scene."""
import bpy

from .core.errors import LiveCanvasError


def keep_freed_memory_wanted(context=None):
    """Whether renders may keep the process's freed memory for reuse (on unless the user turned
    it off; also on where the preferences cannot be read)."""
    try:  # a render job's thread may see a restricted context: then the default holds
        addon = (context or bpy.context).preferences.addons.get(__package__)
    except AttributeError:
        return True
    return addon is None or addon.preferences is None or addon.preferences.reuse_frame_memory


def _reuse_changed(self, _context):
    if not self.reuse_frame_memory:
        from .compose import release_freed_memory

        release_freed_memory()


class LiveCanvasPreferences(bpy.types.AddonPreferences):
    bl_idname = __package__

    reuse_frame_memory: bpy.props.BoolProperty(
        name="Reuse Frame Memory",
        description=(
            "While rendering or redrawing the rendered viewport, keep the memory Blender frees (render result "
            "passes, frame-sized temporaries) for the next frame instead of handing it back to the system. Saves "
            "a page fault per 4 KB of each frame, ~90 ms per 1080p pass on a VM. Given back 10 s after the last "
            "render or redraw (at exit in blender -b). Needs a Blender whose jemalloc allocator it can find "
            "(Debian's); elsewhere it does nothing"),
        default=True,
        update=_reuse_changed,
    )

    def draw(self, _context):
        layout = self.layout
        layout.prop(self, "reuse_frame_memory")
        from .engine import native

        try:
            state = native().freed_memory_state()
        except LiveCanvasError as error:
            layout.label(text=str(error), icon="ERROR")
            return
        # The native state names its own function; the panel says it in the user's words.
        detail = state["detail"].replace("(keep_freed_memory has not been called)", "(no LiveCanvas render so far)")
        layout.label(text=f"Now: {detail}", icon="CHECKMARK" if state["active"] else "INFO")


def register():
    bpy.utils.register_class(LiveCanvasPreferences)


def unregister():
    bpy.utils.unregister_class(LiveCanvasPreferences)

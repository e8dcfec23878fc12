"""Add-on preferences (Edit > Preferences > Add-ons > LiveCanvas): settings of the process,
not of a scene."""
import textwrap

import bpy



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
        from .engine import native, native_problem

        problem = native_problem()
        if problem is not None:  # the whole sentence, wrapped: a label cuts long text
            box = layout.box()
            for number, line in enumerate(textwrap.wrap(f"LiveCanvas cannot render here: {problem}.", 90)):
                box.label(text=line, icon="ERROR" if number == 0 else "BLANK1")
        layout.prop(self, "reuse_frame_memory")
        if problem is not None:
            return
        # The native state names its own function; the panel says it in the user's words.
        state = native().freed_memory_state()
        detail = state["detail"].replace("(keep_freed_memory has not been called)", "(no LiveCanvas render so far)")
        layout.label(text=f"Now: {detail}", icon="CHECKMARK" if state["active"] else "INFO")


def register():
    bpy.utils.register_class(LiveCanvasPreferences)


def unregister():
    bpy.utils.unregister_class(LiveCanvasPreferences)

"""Add-on preferences (Edit > Preferences > Add-ons > LiveCanvas): settings of the process,
not of a scene."""
import textwrap

import bpy

from .. import native
from . import memory

# The add-on's own package (Blender keys add-on preferences by it): "livecanvas", or
# "bl_ext.<repository>.livecanvas" when installed as an extension.
ADDON_PACKAGE = __package__.rpartition(".")[0]


def _reuse_changed(self, _context):
    if not self.reuse_frame_memory:
        memory.release_freed_memory()


class LiveCanvasPreferences(bpy.types.AddonPreferences):
    bl_idname = ADDON_PACKAGE

    reuse_frame_memory: bpy.props.BoolProperty(
        name="Reuse Frame Memory",
        description=(
            "While rendering or redrawing the rendered viewport, keep the memory Blender frees for the next "
            "frame instead of handing it back to the system, so that frames after the first render faster. It "
            "is given back 10 s after the last render or redraw (at exit in blender -b). Works where Blender "
            "allocates with jemalloc or glibc's malloc (Linux); elsewhere it does nothing"),
        default=True,
        update=_reuse_changed,
    )

    def draw(self, _context):
        layout = self.layout
        problem = native.problem()
        if problem is not None:  # the whole sentence, wrapped: a label cuts long text
            box = layout.box()
            for number, line in enumerate(textwrap.wrap(f"LiveCanvas cannot render here: {problem}.", 90)):
                box.label(text=line, icon="ERROR" if number == 0 else "BLANK1")
        layout.prop(self, "reuse_frame_memory")
        if problem is not None:
            return
        # The native state names its own function; the panel says it in the user's words.
        state = native.module().freed_memory_state()
        detail = state["detail"].replace("(keep_freed_memory has not been called)", "(no LiveCanvas render so far)")
        layout.label(text=f"Now: {detail}", icon="CHECKMARK" if state["active"] else "INFO")


def register():
    bpy.utils.register_class(LiveCanvasPreferences)


def unregister():
    bpy.utils.unregister_class(LiveCanvasPreferences)

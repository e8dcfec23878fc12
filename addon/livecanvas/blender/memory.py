"""The whole policy for frame memory in Blender's process, in one place.

Blender allocates every frame's render result passes afresh (33 MB per 1080p RGBA pass), and
its jemalloc hands freed pages back to the OS, so each frame's copies into them paid a page
fault per 4 KB. While renders or previews follow one another, LiveCanvas keeps Blender's freed
memory for reuse (the native host library, keep_freed_memory.h), and keeps its own frame
buffers and paper. A while after the last render or preview it gives all of it back, so an
interactive session that rendered one 4K frame does not hold half a gigabyte for the rest of
the day. The add-on preference Reuse Frame Memory turns the keeping off. Figures and the
decision: docs/rendering.md, "Frame memory".
"""
import time

import bpy

from .. import native
from ..core.errors import LiveCanvasError
from ..frame import buffers, paper
from . import render_state

RELEASE_AFTER_S = 10.0
_told = set()


def wanted(context=None):
    """The Reuse Frame Memory preference (on unless the user turned it off; also on where the
    preferences cannot be read, as on a render job's thread)."""
    try:
        addon = (context or bpy.context).preferences.addons.get(__package__.rpartition(".")[0])
    except AttributeError:
        return True
    return addon is None or addon.preferences is None or addon.preferences.reuse_frame_memory


def before_frame():
    """Called at each render frame and viewport preview: keeps (or, when the preference is off,
    gives back) Blender's freed memory. The state is said once per process on the console,
    for render-farm logs."""
    lc = native.module()
    if not wanted():
        return lc.release_freed_memory()
    state = lc.keep_freed_memory()
    if state["detail"] not in _told:
        _told.add(state["detail"])
        print(f"LiveCanvas: frame memory: {state['detail']}" + (f" ({state['allocator']})" if state["allocator"] else ""))
    return state


def release_freed_memory():
    """The drawing buffers this thread keeps between frames (the main thread: previews and
    `blender -b` renders; a render job's thread takes its own with it), then Blender's freed
    memory kept while rendering."""
    try:
        lc = native.module()
    except LiveCanvasError:  # no native module (it is what would have kept any): nothing kept
        return
    lc.release_thread_buffers()
    lc.release_freed_memory()


def release_kept_frames():
    """Gives back every kept frame buffer and paper (memory maps: the OS gets them at once),
    and the freed memory kept while rendering."""
    buffers.release_all()
    paper.release()
    release_freed_memory()


def _release_when_idle():
    """A timer, where Blender runs its event loop (`blender -b` keeps the frames, rendering one
    after another until it exits)."""
    ended = render_state.ended()
    if not render_state.rendering() and ended and time.monotonic() - ended >= RELEASE_AFTER_S:
        release_kept_frames()
        render_state.forget_ended()
    return RELEASE_AFTER_S / 4


def register():
    if not bpy.app.timers.is_registered(_release_when_idle):
        bpy.app.timers.register(_release_when_idle, first_interval=RELEASE_AFTER_S / 4, persistent=True)


def unregister():
    if bpy.app.timers.is_registered(_release_when_idle):
        bpy.app.timers.unregister(_release_when_idle)
    release_kept_frames()

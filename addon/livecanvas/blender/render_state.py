"""The one "a render is running" flag, and when the last render or preview ended.

The render handlers may run on the render job's thread: they only note the state; whoever
acts on it (live deformation, blender/memory.py's timer) does so on the main thread.
"""
import time

import bpy

from . import app_handlers

_state = {"rendering": False, "ended": 0.0}


def rendering():
    """True between a render's start and its end or cancel."""
    return _state["rendering"]


def ended():
    """time.monotonic() of the last render end or preview, 0.0 once that has been acted on."""
    return _state["ended"]


def forget_ended():
    _state["ended"] = 0.0


def note_preview_drawn():
    """A viewport preview was drawn (main thread): it counts as the end of a render."""
    if not _state["rendering"]:
        _state["ended"] = time.monotonic()


@bpy.app.handlers.persistent
def _on_render_init(*_args):
    _state["rendering"] = True


@bpy.app.handlers.persistent
def _on_render_end(*_args):
    _state["rendering"], _state["ended"] = False, time.monotonic()


_HANDLERS = (
    (bpy.app.handlers.render_init, _on_render_init),
    (bpy.app.handlers.render_complete, _on_render_end),
    (bpy.app.handlers.render_cancel, _on_render_end),
)


def register():
    app_handlers.connect(_HANDLERS)


def unregister():
    app_handlers.disconnect(_HANDLERS)
    _state["rendering"] = False

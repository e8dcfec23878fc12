"""The one invalidation path for everything kept between frames (frame/cache.py): a file load,
an undo or redo, the add-on being disabled, and a change the caches' keys cannot see (a
deformer setting, a Re-bind) all end here."""
import bpy

from ..frame import cache
from . import app_handlers


def invalidate():
    """Forget every kept particle set, sample, plan, texture, paper, deformer and image."""
    cache.clear_all()


@bpy.app.handlers.persistent
def _on_load(*_args):
    # A new file may reuse an old image's or object's address for other data.
    invalidate()


@bpy.app.handlers.persistent
def _on_undo(*_args):
    invalidate()  # undo restores ID data behind the depsgraph's back: read everything afresh


_HANDLERS = (
    (bpy.app.handlers.load_post, _on_load),
    (bpy.app.handlers.undo_post, _on_undo),
    (bpy.app.handlers.redo_post, _on_undo),
)


def register():
    app_handlers.connect(_HANDLERS)


def unregister():
    app_handlers.disconnect(_HANDLERS)
    invalidate()

"""Records in every scene which LiveCanvas version saved the file, so that a preflight on a
farm can tell when its workers run another version than the artist's."""
import bpy

from .. import provenance
from . import app_handlers


@bpy.app.handlers.persistent
def _on_save(*_args):
    version = provenance.addon_version()
    for scene in bpy.data.scenes:
        if scene.library is None and scene.livecanvas.saved_with != version:
            scene.livecanvas.saved_with = version


_HANDLERS = ((bpy.app.handlers.save_pre, _on_save),)


def register():
    app_handlers.connect(_HANDLERS)


def unregister():
    app_handlers.disconnect(_HANDLERS)

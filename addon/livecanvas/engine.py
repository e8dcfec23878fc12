"""The one place that imports the native module (as Cycles does with `_cycles`).

Everything else reaches the native library through `native()`, so that a missing or broken
build is one readable message in the UI instead of a traceback at add-on load time.
"""
from .core.errors import LiveCanvasError

_native = None
_import_error = None


def native():
    """The livecanvas_native module, or LiveCanvasError saying why it cannot be loaded."""
    global _native, _import_error
    if _native is None and _import_error is None:
        try:
            from . import livecanvas_native as module
        except ImportError as error:  # wrong Python version, missing build, missing library
            _import_error = str(error)
        else:
            _native = module
    if _native is None:
        raise LiveCanvasError(
            "the LiveCanvas native library could not be loaded "
            f"({_import_error}); install the add-on zip built for this Blender's Python")
    return _native


def render(engine, depsgraph):
    """F12 and `blender -b`: draw one frame. Lives in render_frame; imported late so that a
    failure to load the native module is reported through the engine, not at register time."""
    from .render_frame import render_frame

    render_frame(engine, depsgraph)

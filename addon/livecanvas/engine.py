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


def update_render_passes(engine, scene, view_layer):
    """Tells the compositor which passes a render will have."""
    from .render_frame import wanted_passes

    engine.register_pass(scene, view_layer, "Combined", 4, "RGBA", "COLOR")
    for name, channels, ids, kind in wanted_passes(view_layer):
        engine.register_pass(scene, view_layer, name, channels, ids, kind)


def view_update(engine, context, depsgraph):
    """Rendered viewport: the scene changed (a handle moved, a frame changed)."""
    from .viewport import view_update as update

    update(engine, context, depsgraph)


def view_draw(engine, context, depsgraph):
    """Rendered viewport: draw the preview for this view."""
    from .viewport import view_draw as draw

    draw(engine, context, depsgraph)

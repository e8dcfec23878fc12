"""The one place that imports the native module (as Cycles does with `_cycles`).

Everything else reaches the native library through `native()`, so that a missing or broken
build is one readable message in the UI instead of a traceback at add-on load time.
"""
import glob
import os
import re
import sys

from .core.errors import LiveCanvasError

_native = None
_import_error = None


def _built_for():
    """The Python versions that the native module files beside this one were built for, as
    "3.13" strings, read from their names (livecanvas_native.cpython-313-x86_64-linux-gnu.so)."""
    versions = set()
    for path in glob.glob(os.path.join(os.path.dirname(os.path.abspath(__file__)), "livecanvas_native*")):
        match = re.search(r"\.cp(?:ython-)?3(\d+)", os.path.basename(path))
        if match:
            versions.add(f"3.{match.group(1)}")
    return sorted(versions, key=lambda v: int(v.split(".")[1]))


def native_problem():
    """None when the native module loads, else one sentence saying why it does not: for a build
    of another Python, both versions and which zip to install."""
    global _native, _import_error
    if _native is None and _import_error is None:
        try:
            from . import livecanvas_native as module
        except ImportError as error:  # wrong Python version, missing build, missing library
            _import_error = str(error)
        else:
            _native = module
    if _native is not None:
        return None
    here = "%d.%d" % sys.version_info[:2]
    others = [v for v in _built_for() if v != here]
    if others:
        return (f"the LiveCanvas native library was built for Python {' and '.join(others)}, but this Blender "
                f"runs Python {here}; install the LiveCanvas zip built for Python {here}")
    return (f"the LiveCanvas native library could not be loaded ({_import_error}); "
            "install the add-on zip built for this Blender's Python")


def native():
    """The livecanvas_native module, or LiveCanvasError saying why it cannot be loaded."""
    problem = native_problem()
    if problem is not None:
        raise LiveCanvasError(problem)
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

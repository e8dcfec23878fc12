"""The one module that imports the native extension (as Cycles does with `_cycles`).

Everything else reaches the native library through `module()`, so that a missing or broken
build is one readable sentence (`problem()`) in the UI instead of a traceback at load time.
No bpy here: the pure frame pipeline imports this too.
"""
import glob
import os
import re
import sys

from .core.errors import LiveCanvasError

_module = None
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


def problem():
    """None when the native module loads, else one sentence saying why it does not: for a build
    of another Python, both versions and which zip to install."""
    global _module, _import_error
    if _module is None and _import_error is None:
        try:
            from . import livecanvas_native as loaded
        except ImportError as error:  # wrong Python version, missing build, missing library
            _import_error = str(error)
        else:
            _module = loaded
    if _module is not None:
        return None
    here = "%d.%d" % sys.version_info[:2]
    others = [v for v in _built_for() if v != here]
    if others:
        return (f"the LiveCanvas native library was built for Python {' and '.join(others)}, but this Blender "
                f"runs Python {here}; install the LiveCanvas zip built for Python {here}")
    return (f"the LiveCanvas native library could not be loaded ({_import_error}); "
            "install the add-on zip built for this Blender's Python")


def module():
    """The livecanvas_native module, or LiveCanvasError saying why it cannot be loaded."""
    reason = problem()
    if reason is not None:
        raise LiveCanvasError(reason)
    return _module

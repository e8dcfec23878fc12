# LiveCanvas for Blender: stylised 2D animation whose strokes stay glued to the drawing.
# This file is a switchboard: bl_info for Blender 3.4's legacy add-on install (the build writes
# the version from the VERSION file into it), and register/unregister into blender/. It imports
# no bpy itself, so the pure packages (core/, frame/) import without Blender.

bl_info = {
    "name": "LiveCanvas",
    "author": "LiveCanvas developers",
    "version": (0, 0, 0),  # the build writes VERSION here
    "blender": (3, 4, 0),
    "location": "Render Properties > Render Engine; 3D View > Sidebar > LiveCanvas",
    "description": "Non-photorealistic 2D animation of flat meshes (Singh 2011, LiveCanvas)",
    "category": "Render",
}


def _forget_submodules():
    """Reload Scripts re-imports this module only: drop the add-on's own submodules so that the
    next register() imports the edited ones (not the native extension, which cannot reload)."""
    import sys

    for name in [n for n in sys.modules if n.startswith(__name__ + ".")]:
        if not name.endswith(".livecanvas_native") and not name.endswith(".native"):
            del sys.modules[name]


if "_loaded" in globals():
    _forget_submodules()
_loaded = True


def register():
    from . import blender

    blender.register()


def unregister():
    from . import blender

    blender.unregister()

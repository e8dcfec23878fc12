# LiveCanvas for Blender: stylised 2D animation whose strokes stay glued to the drawing.
# This file is a switchboard: bl_info for Blender 3.4's legacy add-on install, and the order in
# which the add-on's modules register. The work lives in the modules it names.

bl_info = {
    "name": "LiveCanvas",
    "author": "LiveCanvas developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "Render Properties > Render Engine; 3D View > Sidebar > LiveCanvas",
    "description": "Non-photorealistic 2D animation of flat meshes (Singh 2011, LiveCanvas)",
    "category": "Render",
}

if "bpy" in locals():  # "Reload Scripts": pick up edited modules
    import importlib

    for _module in _modules:  # noqa: F821 - defined on first load
        importlib.reload(_module)

import bpy  # noqa: E402

from . import compose, deform, preferences, properties, references, render_engine, ui  # noqa: E402
from .operators import (bake, feature_lines, handles, mesh_from_image, mesh_from_region,  # noqa: E402
                        region_boolean, timing)
from .operators import references as reference_operators  # noqa: E402

_modules = (preferences, properties, mesh_from_region, mesh_from_image, region_boolean, handles, feature_lines, timing, bake,
            reference_operators, deform, references, compose, render_engine, ui)


def register():
    for module in _modules:
        module.register()


def unregister():
    for module in reversed(_modules):
        module.unregister()

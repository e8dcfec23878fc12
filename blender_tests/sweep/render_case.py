"""Sets one render case of the bad-input sweep (render_cases.CASES) up, in its own Blender
process, and saves it for the render:

    blender -b --factory-startup --python render_case.py -- BASE.blend CASE OUT.blend
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402
import common  # noqa: E402
import render_cases  # noqa: E402

base, name, out = common.argv()[:3]
case = render_cases.BY_NAME[name]
common.enable_addon()
bpy.ops.wm.open_mainfile(filepath=base)
bpy.ops.wm.save_as_mainfile(filepath=out)  # first, so that the case's files go beside it
if case.setup is not None:
    case.setup()
bpy.ops.wm.save_as_mainfile(filepath=out)

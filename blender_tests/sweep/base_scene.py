"""Builds the bad-input sweep's base shot (common.build_base_scene) and saves it:

    blender -b --factory-startup --python base_scene.py -- OUT.blend
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402
import common  # noqa: E402

common.harness.fresh_scene()
common.build_base_scene()
bpy.ops.wm.save_as_mainfile(filepath=common.argv()[0])

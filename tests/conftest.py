"""Plain pytest, no Blender: the add-on's pure packages imported from the built add-on folder
(BUILD/blender_scripts/addons, where the native module sits beside them). BUILD is the
LIVECANVAS_BUILD environment variable, else build/."""
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.environ.get("LIVECANVAS_BUILD", os.path.join(ROOT, "build"))
ADDONS = os.path.join(BUILD, "blender_scripts", "addons")
if ADDONS not in sys.path:
    sys.path.insert(0, ADDONS)

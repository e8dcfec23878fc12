import os
import sys

# Import `livecanvas.core` without Blender: the add-on package's __init__ needs bpy, so the
# core package is loaded on its own under the name the add-on gives it.
ADDON = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
if ADDON not in sys.path:
    sys.path.insert(0, ADDON)

"""Preflight of a LiveCanvas shot before it goes to a farm, run by the Blender the farm uses:

    blender -b shot.blend --python scripts/preflight.py -- [--out report.json] [--percentage 100]

Checks that the LiveCanvas add-on and its native library load here, that the file was saved by
the same add-on version, that every image the shot uses resolves, and that every region can be
deformed and drawn at the first, a middle and the last frame (addon/livecanvas/blender/
preflight.py). Prints the findings as JSON (and writes them to --out); exits 1 on any problem.
"""
import argparse
import importlib
import json
import sys

import addon_utils
import bpy


def livecanvas_module():
    """The enabled LiveCanvas add-on's package name (a legacy add-on, or an extension since
    Blender 4.2), enabling it when installed but not enabled; None when not installed."""
    for module in addon_utils.modules():
        if module.__name__.rsplit(".", 1)[-1] == "livecanvas":
            if not addon_utils.check(module.__name__)[1]:
                addon_utils.enable(module.__name__, default_set=False)
            return module.__name__
    return None


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(prog="preflight.py")
    parser.add_argument("--out", help="also write the JSON report to this file")
    parser.add_argument("--percentage", type=int, default=100, help="size of the frames drawn (percent)")
    args = parser.parse_args(argv)
    name = livecanvas_module()
    if name is None:
        found = {"ok": False, "file": bpy.data.filepath, "blender": bpy.app.version_string,
                 "problems": ["the LiveCanvas add-on is not installed in this Blender"]}
    else:
        preflight = importlib.import_module(name + ".blender.preflight")
        found = preflight.report(bpy.context, max(1, min(100, args.percentage)))
    text = json.dumps(found, indent=2)
    print(text, flush=True)
    if args.out:
        with open(args.out, "w") as f:
            f.write(text + "\n")
    sys.exit(0 if found["ok"] else 1)


main()

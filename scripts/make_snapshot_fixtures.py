"""Writes the saved snapshots that plain pytest renders (tests/test_frame_snapshots.py): the
test character posed in a few styles, each rendered by Blender with LIVECANVAS_SAVE_SNAPSHOT
set, and the SHA-256 of Blender's Combined pass beside it (tests/snapshots/expected.json).

    make snapshot-fixtures

Run it again when a change is meant to change rendered bits, and say so in the commit.
"""
import hashlib
import json
import os
import shutil
import sys

import bpy

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "blender_tests"))
import character  # noqa: E402
import harness  # noqa: E402

STYLES = ("BRUSH", "PAINTERLY", "MOSAIC")


def main(out):
    os.makedirs(out, exist_ok=True)
    expected = {}
    for style in STYLES:
        harness.fresh_scene()
        _, tail = character.build(style, count=800)
        scene = bpy.context.scene
        scene.livecanvas.paper_texture = "GRAIN"
        scene.livecanvas.paper_strength = 0.4
        tail.location.y += 0.4
        tail.rotation_euler.z = 0.3
        work = harness.tmp_dir()
        os.environ["LIVECANVAS_SAVE_SNAPSHOT"] = work
        pixels = harness.render_exr(os.path.join(work, "frame.exr"))
        del os.environ["LIVECANVAS_SAVE_SNAPSHOT"]
        name = style.lower() + ".npz"
        shutil.copy(os.path.join(work, f"frame_{scene.frame_current:04d}.npz"), os.path.join(out, name))
        expected[name] = {"sha256": hashlib.sha256(pixels.tobytes()).hexdigest(), "shape": list(pixels.shape),
                          "blender": bpy.app.version_string}
        print(f"snapshot {name}: {os.path.getsize(os.path.join(out, name)) // 1024} KB")
    with open(os.path.join(out, "expected.json"), "w") as f:
        json.dump(expected, f, indent=1, sort_keys=True)
        f.write("\n")


main(sys.argv[sys.argv.index("--") + 1] if "--" in sys.argv else os.path.join(ROOT, "tests", "snapshots"))

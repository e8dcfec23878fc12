#!/usr/bin/env python3
"""`make demo`: renders the demo animation with the add-on from the build into OUT
(PNG frames, demo.blend, and demo.mp4 encoded by ffmpeg)."""
import argparse
import glob
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--build", default="build")
    parser.add_argument("--out", default="out/demo")
    args = parser.parse_args()
    out = os.path.abspath(args.out)
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    blender = os.environ.get("BLENDER", "blender")
    with tempfile.TemporaryDirectory(prefix="livecanvas-demo-") as config:
        env = dict(os.environ, BLENDER_USER_SCRIPTS=os.path.abspath(os.path.join(args.build, "blender_scripts")),
                   BLENDER_USER_CONFIG=config)
        subprocess.run([blender, "-b", "--factory-startup", "--python-exit-code", "1",
                        "--python", os.path.join(ROOT, "scripts", "demo_scene.py"), "--", out],
                       env=env, check=True)
    frames = sorted(glob.glob(os.path.join(out, "frame_*.png")))
    if len(frames) != 48:
        sys.exit(f"expected 48 demo frames, found {len(frames)}")
    subprocess.run(["ffmpeg", "-loglevel", "error", "-y", "-framerate", "24", "-i", os.path.join(out, "frame_%04d.png"),
                    "-c:v", "libx264", "-pix_fmt", "yuv420p", "-crf", "18", os.path.join(out, "demo.mp4")], check=True)
    print(f"demo: {len(frames)} frames and demo.mp4 in {out}")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""`make examples`: every example of scripts/examples/ built and rendered by Blender with the
add-on from the build, into OUT/<name>/ (the .blend, 1280 x 720 PNG frames, <name>.mp4).

    scripts/run_examples.py [--build build] [--out out/examples] [--only NAME] [--smoke]

--smoke (what `make test` runs): each scene built and three frames rendered at 320 x 180, then
checked: each frame was written and shows a drawing, not an empty page. Nothing is encoded.
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXAMPLES_DIR = os.path.join(ROOT, "scripts", "examples")

# name → (script, its options): the thesis's results (docs/examples.md says which figure each is).
CHESHIRE_STYLES = ("MESH", "SKETCHY", "BRUSH", "MOSAIC", "SAND", "PAINTERLY")
EXAMPLES = {
    "morph_tps_particles": ("morph_faces.py", ["--deformer", "TPS", "--style", "DOTS", "--overlay", "yes"]),
    "morph_tps_sketchy": ("morph_faces.py", ["--deformer", "TPS", "--style", "SKETCHY"]),
    "morph_tps_mosaic": ("morph_faces.py", ["--deformer", "TPS", "--style", "MOSAIC"]),
    "morph_tps_halftone": ("morph_faces.py", ["--deformer", "TPS", "--style", "HALFTONE"]),
    "morph_feature_particles": ("morph_faces.py", ["--deformer", "FEATURE", "--style", "DOTS", "--overlay", "yes"]),
    "morph_feature_brush": ("morph_faces.py", ["--deformer", "FEATURE", "--style", "BRUSH"]),
    "walking_dog_mesh": ("walking_dog.py", ["--style", "MESH"]),
    "walking_dog": ("walking_dog.py", ["--style", "BRUSH"]),
    "walking_dog_sand": ("walking_dog.py", ["--style", "SAND"]),
    **{f"cheshire_cat_{style.lower()}": ("cheshire_cat.py", ["--style", style]) for style in CHESHIRE_STYLES},
    "bouncing_ball": ("bouncing_ball.py", []),
}


def read_png(path):
    """(H, W, 3) float array of a PNG, via Blender-free means (PIL, Debian's python3-pil)."""
    from PIL import Image
    import numpy as np

    return np.asarray(Image.open(path).convert("RGB"), dtype=np.float32) / 255.0


def check_frame(path):
    """An error message when the frame is missing or shows nothing but the paper, else None."""
    if not os.path.exists(path):
        return f"{path} was not written"
    import numpy as np

    rgb = read_png(path)
    paper = np.median(rgb.reshape(-1, 3), axis=0)
    drawn = (np.abs(rgb - paper).max(axis=2) > 0.08).mean()
    if drawn < 0.01:
        return f"{path} is an empty page ({drawn:.2%} of its pixels differ from the paper)"
    return None


def run_example(blender, env, name, out, smoke):
    script, options = EXAMPLES[name]
    folder = os.path.join(out, name)
    os.makedirs(folder, exist_ok=True)
    for old in os.listdir(folder):
        if old.startswith("frame_") and old.endswith(".png"):
            os.remove(os.path.join(folder, old))
    command = [blender, "-b", "--factory-startup", "--python-exit-code", "1",
               "--python", os.path.join(EXAMPLES_DIR, script), "--", "--out", folder, *options]
    if smoke:
        command += ["--resolution", "320x180", "--frames", "smoke"]
    started = time.monotonic()
    proc = subprocess.run(command, env=env, capture_output=True, text=True)
    seconds = time.monotonic() - started
    if proc.returncode != 0:
        return f"{name}: Blender exited with {proc.returncode}:\n{(proc.stdout + proc.stderr)[-3000:]}", seconds
    frames = sorted(f for f in os.listdir(folder) if f.startswith("frame_") and f.endswith(".png"))
    if smoke and len(frames) != 3:
        return f"{name}: expected 3 frames, found {frames}", seconds
    problems = [p for p in (check_frame(os.path.join(folder, f)) for f in frames) if p]
    if not frames or problems:
        return f"{name}: " + ("; ".join(problems) if problems else "no frames written"), seconds
    if not smoke:
        subprocess.run(["ffmpeg", "-loglevel", "error", "-y", "-framerate", "24", "-i",
                        os.path.join(folder, "frame_%04d.png"), "-c:v", "libx264", "-pix_fmt", "yuv420p", "-crf", "18",
                        os.path.join(folder, name + ".mp4")], check=True)
    return None, seconds


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--build", default="build")
    parser.add_argument("--out", default="out/examples")
    parser.add_argument("--only", action="append", help="run only this example (repeatable)")
    parser.add_argument("--smoke", action="store_true", help="3 frames at 320 x 180 each, checked, no video")
    args = parser.parse_args()
    names = args.only or list(EXAMPLES)
    unknown = [n for n in names if n not in EXAMPLES]
    if unknown:
        sys.exit(f"unknown example(s) {unknown}; known: {', '.join(EXAMPLES)}")
    out = os.path.abspath(args.out)
    blender = os.environ.get("BLENDER", "blender")
    failures = []
    with tempfile.TemporaryDirectory(prefix="livecanvas-examples-") as config:
        env = dict(os.environ, BLENDER_USER_SCRIPTS=os.path.abspath(os.path.join(args.build, "blender_scripts")),
                   BLENDER_USER_CONFIG=config)
        for name in names:
            problem, seconds = run_example(blender, env, name, out, args.smoke)
            print(f"{'FAIL' if problem else 'ok  '} {name} ({seconds:.1f} s)", flush=True)
            if problem:
                print(problem)
                failures.append(name)
    kind = "smoke runs" if args.smoke else "examples"
    print(f"{len(names) - len(failures)} of {len(names)} {kind} passed; output in {out}")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()

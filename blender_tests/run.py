#!/usr/bin/env python3
"""Runs every blender_tests/test_*.py inside `blender -b --factory-startup --python-exit-code 1`,
with the add-on loaded from the build (BLENDER_USER_SCRIPTS) and a throw-away user config, so
the user's own preferences are never read or written.

Usage: run.py --build BUILD_DIR [-k SUBSTRING]
"""
import argparse
import glob
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--build", default="build")
    parser.add_argument("-k", default="", help="only test files whose name contains this")
    args = parser.parse_args()
    blender = os.environ.get("BLENDER", "blender")
    scripts = os.path.abspath(os.path.join(args.build, "blender_scripts"))
    if not os.path.isdir(os.path.join(scripts, "addons", "livecanvas")):
        sys.exit(f"no add-on build in {scripts}: run `make build` first")
    passed = failed = 0
    with tempfile.TemporaryDirectory(prefix="livecanvas-blender-tests-") as config:
        env = dict(os.environ, BLENDER_USER_SCRIPTS=scripts, BLENDER_USER_CONFIG=config,
                   LIVECANVAS_TEST_TMP=config, PYTHONDONTWRITEBYTECODE="1",
                   LIVECANVAS_ZIP=os.path.abspath(os.path.join(args.build, "livecanvas.zip")))
        for path in sorted(glob.glob(os.path.join(HERE, "test_*.py"))):
            if args.k not in os.path.basename(path):
                continue
            print(f"=== {os.path.basename(path)}", flush=True)
            proc = subprocess.run(
                [blender, "-b", "--factory-startup", "--python-exit-code", "1", "--python", path],
                env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            out = proc.stdout
            lines = [l for l in out.splitlines()
                     if l.startswith(("PASS ", "FAIL ", "  ", "COHERENCE ")) or "Error" in l or "Traceback" in l]
            print("\n".join(lines))
            summary = re.search(r"^HARNESS (\d+) passed, (\d+) failed$", out, re.M)
            if summary is None or proc.returncode != 0:
                if summary is None:
                    print(out[-4000:])
                    print(f"FAIL {os.path.basename(path)} did not finish (exit status {proc.returncode})")
                    failed += 1
                    continue
            passed += int(summary.group(1))
            failed += int(summary.group(2))
    print(f"blender: {passed} passed, {failed} failed")
    sys.exit(1 if failed or not passed else 0)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Runs every blender_tests/test_*.py in every Blender of the test matrix (scripts/blender_matrix.py):
Debian's `blender -b --factory-startup --python-exit-code 1`, and each bpy environment made by
scripts/setup_bpy.py through the same command line (scripts/bpy_blender.py). The add-on is loaded
from the build (BLENDER_USER_SCRIPTS, then `addon_utils.enable`) with a throw-away user config,
so the user's own preferences are never read or written.

Prints one summary line per Blender, writes them to BUILD/test-matrix.json (docs/compatibility.md
is made from it), and fails when any test fails anywhere, or when no Blender 4.5 or newer ran.

Usage: run.py --build BUILD_DIR [-k SUBSTRING] [--only LABEL_SUBSTRING]
"""
import argparse
import glob
import json
import os
import re
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import blender_matrix  # noqa: E402

NEWEST_REQUIRED = (4, 5, 0)  # the matrix must reach at least this Blender


def run_suite(target, build, only_files):
    """Runs the test files in one Blender; returns its row for the matrix."""
    scripts = os.path.abspath(os.path.join(build, "blender_scripts"))
    passed = failed = skipped = 0
    reasons = []
    started = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="livecanvas-blender-tests-") as config:
        env = dict(os.environ, BLENDER_USER_SCRIPTS=scripts, BLENDER_USER_CONFIG=config,
                   LIVECANVAS_TEST_TMP=config, PYTHONDONTWRITEBYTECODE="1",
                   LIVECANVAS_ZIP=os.path.abspath(os.path.join(build, "livecanvas.zip")),
                   LIVECANVAS_EXTENSION_ZIP=os.path.abspath(os.path.join(build, "livecanvas-extension.zip")))
        for path in only_files:
            name = os.path.basename(path)
            print(f"=== {target.label}: {name}", flush=True)
            proc = subprocess.run(target.command + ["-b", "--factory-startup", "--python-exit-code", "1",
                                                    "--python", path],
                                  env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            out = proc.stdout
            lines = [line for line in out.splitlines()
                     if line.startswith(("PASS ", "FAIL ", "SKIP ", "  ", "COHERENCE ")) or "Error" in line
                     or "Traceback" in line]
            print("\n".join(lines), flush=True)
            reasons += re.findall(r"^SKIP \S+ \((.*)\)$", out, re.M)
            summary = re.search(r"^HARNESS (\d+) passed, (\d+) failed, (\d+) skipped$", out, re.M)
            if summary is None:
                print(out[-4000:])
                print(f"FAIL {name} did not finish (exit status {proc.returncode})")
                failed += 1
                continue
            passed += int(summary.group(1))
            failed += int(summary.group(2))
            skipped += int(summary.group(3))
            if proc.returncode != 0 and not int(summary.group(2)):
                print(f"FAIL {name} exited with status {proc.returncode} after its tests")
                failed += 1
    return {"label": target.label, "version": ".".join(map(str, target.version)), "python": target.python,
            "how": target.how, "passed": passed, "failed": failed, "skipped": skipped,
            "skip_reasons": sorted(set(reasons)), "seconds": round(time.monotonic() - started)}


def summary_line(row):
    line = f"{row['label']}: {row['passed']} passed, {row['failed']} failed, {row['skipped']} skipped"
    if row["skip_reasons"]:
        line += " (" + "; ".join(row["skip_reasons"]) + ")"
    return line


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--build", default="build")
    parser.add_argument("-k", default="", help="only test files whose name contains this")
    parser.add_argument("--only", default="", help="only Blenders whose label contains this, e.g. 'bpy 5'")
    args = parser.parse_args()
    if not os.path.isdir(os.path.join(args.build, "blender_scripts", "addons", "livecanvas")):
        sys.exit(f"no add-on build in {args.build}/blender_scripts: run `make build` first")
    files = [p for p in sorted(glob.glob(os.path.join(HERE, "test_*.py"))) if args.k in os.path.basename(p)]
    debian = blender_matrix.debian_blender()
    targets = ([debian] if debian else []) + blender_matrix.bpy_targets(args.build)
    targets = [t for t in targets if args.only in t.label]
    status = blender_matrix.read_status(args.build)
    missing = {version: reason for version, reason in status.items() if reason != "ready"}

    rows = [run_suite(target, args.build, files) for target in targets]
    print()
    for row in rows:
        print(summary_line(row))
    for version, reason in sorted(missing.items()):
        print(f"bpy {version}: not tested ({reason})")
    if not args.k and not args.only:
        with open(os.path.join(args.build, "test-matrix.json"), "w", encoding="utf-8") as stream:
            json.dump({"rows": rows, "not_tested": missing}, stream, indent=1)

    passed = sum(r["passed"] for r in rows)
    failed = sum(r["failed"] for r in rows)
    skipped = sum(r["skipped"] for r in rows)
    print(f"matrix: {passed} passed, {failed} failed, {skipped} skipped")
    recent = [r for r in rows if r["passed"] and blender_matrix.version_tuple(r["version"]) >= NEWEST_REQUIRED]
    if not args.only and not recent:
        print(f"FAIL no Blender {'.'.join(map(str, NEWEST_REQUIRED[:2]))} or newer was tested "
              f"(see {blender_matrix.REQUIREMENTS} and BUILD/bpy/status.json)")
        sys.exit(1)
    sys.exit(1 if failed or not passed else 0)


if __name__ == "__main__":
    main()

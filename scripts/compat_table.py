#!/usr/bin/env python3
"""Writes docs/compatibility.md from the test matrix that the last `make test` recorded in
BUILD/test-matrix.json (blender_tests/run.py) and BUILD/py313/lc/build/test-matrix.json (the
Python 3.13 run, scripts/py313.sh), so the table says what was run, not what was hoped.

Usage: compat_table.py --build BUILD [--out docs/compatibility.md]
"""
import argparse
import datetime
import json
import os

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

INTRO = """# Compatibility

Which Blender releases LiveCanvas is tested on, with which Python, and how. This page is written
by `make test` (scripts/compat_table.py, from the matrix that blender_tests/run.py records); do
not edit it by hand.

- **blender -b**: Debian's Blender package, run as `blender -b --factory-startup`.
- **bpy wheel**: Blender as a Python module from the Python package index, in a virtual
  environment made by `make setup-bpy` (pins in `blender_tests/bpy-requirements.txt`), run through
  `scripts/bpy_blender.py`, which gives the module Blender's command line.
- The same test files (`blender_tests/test_*.py`) run in every row.
"""

OUTRO = """
## What the rows do not cover

- **The GPU draw of the Rendered viewport** (`view_draw`: one texture upload and
  `gpu_extras.presets.draw_texture_2d`) runs only in a Blender with a window. The bpy module
  has no window (its `gpu` module refuses to draw in background mode), and neither does
  `blender -b`. What the viewport shows is computed without the GPU and is tested in every row.
  The same holds for the onion-skin overlay's drawing (`blender/compat/gpu_drawing.py`): the
  ghosts' geometry is tested in every row, their drawing was looked at on 3.4 under Xvfb.
- **Windows and macOS** are not built or tested here (see the README: building the module).
"""


def _load(path):
    try:
        with open(path, encoding="utf-8") as stream:
            return json.load(stream)
    except FileNotFoundError:
        return None


def _result(row):
    text = f"{row['passed']} passed, {row['failed']} failed"
    if row["skipped"]:
        text += f", {row['skipped']} skipped ({'; '.join(row['skip_reasons'])})"
    return ("**pass**: " if not row["failed"] and row["passed"] else "**FAIL**: ") + text


def _py313_note(build):
    """A row for the Python 3.13 build where it was not built or not tested, with the reason
    scripts/py313.sh wrote."""
    try:
        with open(os.path.join(build, "py313", "status.txt"), encoding="utf-8") as stream:
            status = stream.read().strip()
    except FileNotFoundError:
        status = "py313: not attempted (make test-py313)"
    if status in ("built", "tested") and os.path.exists(os.path.join(build, "py313", "lc", "build", "test-matrix.json")):
        return None
    return {"notes": [{"label": "module for Python 3.13", "python": "3.13", "how": "scripts/py313.sh",
                       "result": status}]}


def table(matrices):
    lines = ["| Blender | Python | How it was tested | Result |", "|---|---|---|---|"]
    for matrix in matrices:
        for row in matrix.get("rows", []):
            lines.append(f"| {row['label']} | {row['python']} | {row['how']} | {_result(row)} |")
        for version, reason in sorted(matrix.get("not_tested", {}).items()):
            lines.append(f"| bpy {version} | | not tested | {reason} |")
        for entry in matrix.get("notes", []):
            lines.append(f"| {entry['label']} | {entry['python']} | {entry['how']} | {entry['result']} |")
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--build", default="build")
    parser.add_argument("--out", default=os.path.join(ROOT, "docs", "compatibility.md"))
    args = parser.parse_args()
    matrices = [m for m in (_load(os.path.join(args.build, "test-matrix.json")),
                            _load(os.path.join(args.build, "py313", "lc", "build", "test-matrix.json")),
                            _py313_note(args.build)) if m]
    if not matrices:
        raise SystemExit(f"no test matrix in {args.build}: run `make test` first")
    stamp = datetime.date.today().isoformat()
    with open(args.out, "w", encoding="utf-8") as stream:
        stream.write(INTRO + f"\n## The last `make test` ({stamp})\n\n" + table(matrices) + "\n" + OUTRO)
    print(f"compat-table: wrote {args.out}")


if __name__ == "__main__":
    main()

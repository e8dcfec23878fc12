#!/usr/bin/env python3
"""Makes one virtual environment per `bpy` line of blender_tests/bpy-requirements.txt that is
for this interpreter's Python, under BUILD/bpy/<version>/, and reuses it while its pins are
unchanged, so a second run installs nothing.

A version pip cannot install here is named, with pip's reason, and skipped; the others go on.
What happened to each version is written to BUILD/bpy/status.json for the test runner.

Usage: /usr/bin/python3 scripts/setup_bpy.py --build BUILD
"""
import argparse
import json
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import blender_matrix  # noqa: E402


def make_environment(env, pins):
    """Creates `env` with `pins` installed; returns None, or pip's reason for failing."""
    shutil.rmtree(env, ignore_errors=True)
    subprocess.run([sys.executable, "-m", "venv", env], check=True)
    pip = [os.path.join(env, "bin", "python"), "-m", "pip", "--disable-pip-version-check", "--no-input"]
    proc = subprocess.run(pip + ["install", "--only-binary=:all:", "--progress-bar", "off", "-q"] + pins,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if proc.returncode != 0:
        shutil.rmtree(env, ignore_errors=True)
        lines = [line for line in proc.stdout.splitlines() if line.strip()]
        errors = [line for line in lines if line.startswith("ERROR")]
        return (errors or lines or [f"pip exited with status {proc.returncode}"])[-1]
    with open(os.path.join(env, blender_matrix.READY), "w", encoding="utf-8") as stream:
        stream.write("\n".join(pins) + "\n")
    return None


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--build", default="build")
    parser.add_argument("--requirements", default=blender_matrix.REQUIREMENTS)
    args = parser.parse_args()
    python = "%d.%d" % sys.version_info[:2]
    status = {}  # this run's word on each version of the file, nothing older
    versions = [v for v, _ in blender_matrix.bpy_versions(python, args.requirements)]
    others = [v for v, p in blender_matrix.bpy_versions(None, args.requirements) if p != python]
    if others:
        print(f"setup-bpy: not for Python {python}, left out here: bpy {', '.join(others)}")
    for version in versions:
        env = blender_matrix.environment_dir(args.build, version)
        pins = [f"bpy=={version}"] + blender_matrix.environment_pins(python, args.requirements)
        ready = os.path.join(env, blender_matrix.READY)
        if os.path.exists(ready) and open(ready, encoding="utf-8").read().split() == pins:
            status[version] = "ready"
            continue
        print(f"setup-bpy: installing bpy {version} into {env}", flush=True)
        reason = make_environment(env, pins)
        if reason is None:
            status[version] = "ready"
        else:
            status[version] = f"pip could not install bpy=={version} here: {reason}"
            print(f"setup-bpy: {status[version]}; going on without it", flush=True)
    os.makedirs(os.path.dirname(blender_matrix.status_path(args.build)), exist_ok=True)
    with open(blender_matrix.status_path(args.build), "w", encoding="utf-8") as stream:
        json.dump(status, stream, indent=1, sort_keys=True)
    ready = [v for v in versions if status.get(v) == "ready"]
    print(f"setup-bpy: ready: {', '.join('bpy ' + v for v in ready) or 'none'}")


if __name__ == "__main__":
    main()

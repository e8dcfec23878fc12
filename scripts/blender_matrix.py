"""The Blenders this project is tested and benchmarked on, as one list: Debian's `blender`
binary and one virtual environment per `bpy` line of blender_tests/bpy-requirements.txt.

Each is a `Target` whose `command` runs like the `blender` executable: the binary itself, or
the environment's Python with scripts/bpy_blender.py (Blender's command line for the module).
Plain Python, no bpy: used by blender_tests/run.py, scripts/run_bench.py and scripts/setup_bpy.py.
"""
import dataclasses
import json
import os
import re
import shutil
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REQUIREMENTS = os.path.join(ROOT, "blender_tests", "bpy-requirements.txt")
BPY_BLENDER = os.path.join(ROOT, "scripts", "bpy_blender.py")
READY = "livecanvas-ready.txt"  # in each environment: the pins it was made from


@dataclasses.dataclass
class Target:
    label: str       # "blender 3.4.1" or "bpy 5.0.1": how summaries and tables name it
    version: tuple   # Blender's version, (5, 0, 1)
    python: str      # the Python it embeds, "3.11"
    command: list    # argv prefix that behaves as the `blender` executable
    how: str         # how it runs: "blender -b (Debian package)" or "bpy wheel in a venv"


@dataclasses.dataclass
class Pin:
    requirement: str  # "bpy==5.0.1"
    python: str       # the Python it is for ("3.11"), or "" for every Python


def read_pins(path=REQUIREMENTS):
    """The requirement lines of the file, each with the python_version its marker names."""
    pins = []
    with open(path, encoding="utf-8") as stream:
        for line in stream:
            line = line.split("#", 1)[0].strip()
            if not line:
                continue
            requirement, _, marker = (part.strip() for part in line.partition(";"))
            python = ""
            if marker:
                match = re.fullmatch(r'python_version\s*==\s*"(\d+\.\d+)"', marker)
                if match is None:
                    raise ValueError(f"{path}: only python_version == \"X.Y\" markers are understood: {line!r}")
                python = match.group(1)
            pins.append(Pin(requirement.replace(" ", ""), python))
    return pins


def bpy_versions(python=None, path=REQUIREMENTS):
    """[(version string, python)] of the bpy lines, for one Python or all."""
    return [(pin.requirement.split("==", 1)[1], pin.python) for pin in read_pins(path)
            if pin.requirement.startswith("bpy==") and (python is None or pin.python == python)]


def environment_pins(python, path=REQUIREMENTS):
    """The non-bpy pins that go into every environment of that Python."""
    return [pin.requirement for pin in read_pins(path)
            if not pin.requirement.startswith("bpy==") and pin.python in ("", python)]


def environment_dir(build, version):
    return os.path.join(os.path.abspath(build), "bpy", version)


def status_path(build):
    return os.path.join(os.path.abspath(build), "bpy", "status.json")


def read_status(build):
    """What the last set-up said of each bpy version: {version: "ready" | reason}."""
    try:
        with open(status_path(build), encoding="utf-8") as stream:
            return json.load(stream)
    except FileNotFoundError:
        return {}


def version_tuple(text):
    return tuple(int(part) for part in re.findall(r"\d+", text)[:3])


def debian_blender(binary=None):
    """The `blender` executable as a Target, or None where there is none."""
    binary = shutil.which(binary or os.environ.get("BLENDER", "blender"))
    if binary is None:
        return None
    probe = subprocess.run([binary, "-b", "--factory-startup", "--python-expr",
                            "import bpy, sys; print('LCVER', bpy.app.version_string, '%d.%d' % sys.version_info[:2])"],
                           capture_output=True, text=True)
    match = re.search(r"^LCVER (\S+) (\S+)$", probe.stdout, re.M)
    if match is None:
        return None
    return Target(f"blender {match.group(1)}", version_tuple(match.group(1)), match.group(2), [binary],
                  "blender -b (Debian package)")


def bpy_targets(build):
    """The bpy environments that the set-up made and that are still complete."""
    targets = []
    for version, python in bpy_versions():
        env = environment_dir(build, version)
        if os.path.exists(os.path.join(env, READY)):
            targets.append(Target(f"bpy {version}", version_tuple(version), python,
                                  [os.path.join(env, "bin", "python"), BPY_BLENDER], "bpy wheel in a venv"))
    return targets

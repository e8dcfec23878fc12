"""The bad-input sweep (docs/reliability.md): every LiveCanvas property with the bad values of its
type, every operator with bad arguments and bad conditions, and the scene conditions a farm
render meets, each case in its own Blender process (blender_tests/sweep/), so that a crash is a
failed case and not a lost run. The results go to BUILD/sweep/<Blender>.json, from which
scripts/sweep_table.py writes the table in docs/reliability.md.

It runs in Debian's Blender and in the newest bpy module of the matrix (both ends; the cases
are the same in between, and the sweep takes minutes)."""
import concurrent.futures
import json
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402
import harness  # noqa: E402

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "sweep")
sys.path.insert(0, HERE)
import operator_cases  # noqa: E402
import render_cases  # noqa: E402

WORKERS = 2
CASE_TIMEOUT_S = 300


def _runs_here():
    if not (bpy.app.binary_path or bpy.app.version >= (5, 0, 0)):
        harness.skip("the sweep runs in Debian's Blender and the newest bpy module only")


def _results_file():
    build = os.path.dirname(os.environ["LIVECANVAS_ZIP"])
    folder = os.path.join(build, "sweep")
    os.makedirs(folder, exist_ok=True)
    return os.path.join(folder, harness.version_label().replace(" ", "-") + ".json")


def _record(kind, rows):
    path = _results_file()
    found = {}
    if os.path.exists(path):
        with open(path) as f:
            found = json.load(f)
    found[kind] = rows
    found["blender"] = harness.version_label()
    with open(path, "w") as f:
        json.dump(found, f, indent=1)


def _blender(args, env=None, timeout=CASE_TIMEOUT_S):
    """Runs one case's Blender; returns (exit status, output). A crash is a negative status."""
    try:
        proc = subprocess.run(harness.blender_command() + args, env=env or os.environ.copy(), capture_output=True,
                              text=True, timeout=timeout)
    except subprocess.TimeoutExpired as stop:
        return "timeout", (stop.stdout or b"").decode(errors="replace") if isinstance(stop.stdout, bytes) else str(stop.stdout)
    return proc.returncode, proc.stdout + proc.stderr


def _script(name, *args):
    return ["-b", "--factory-startup", "--python-exit-code", "1", "--python", os.path.join(HERE, name), "--", *args]


def _base_scene(directory):
    path = os.path.join(directory, "base.blend")
    code, output = _blender(_script("base_scene.py", path))
    assert code == 0 and os.path.exists(path), output[-3000:]
    return path


def _parallel(jobs):
    with concurrent.futures.ThreadPoolExecutor(WORKERS) as pool:
        return list(pool.map(lambda job: job(), jobs))


def property_paths():
    """Every LiveCanvas property, as docs/scripting.md names them ("Object.livecanvas.stroke.size",
    "Object.livecanvas.handles[0].object", …), skipping the items' names."""
    paths = []

    def walk(rna, prefix):
        for prop in rna.properties:
            name = prop.identifier
            if name in ("rna_type", "name"):
                continue
            if prop.type == "POINTER" and prop.fixed_type.identifier.startswith("LiveCanvas"):
                walk(prop.fixed_type, f"{prefix}{name}.")
                continue
            paths.append(prefix + name)
            if prop.type == "COLLECTION" and prop.fixed_type.identifier.startswith("LiveCanvas"):
                walk(prop.fixed_type, f"{prefix}{name}[0].")

    for owner in ("Object", "Scene", "ViewLayer"):
        walk(getattr(bpy.types, owner).bl_rna.properties["livecanvas"].fixed_type, f"{owner}.livecanvas.")
    return paths


def _property_job(base, directory, path):
    def job():
        out = os.path.join(directory, path.replace("[", "_").replace("]", "").replace(".", "_"), "result.json")
        os.makedirs(os.path.dirname(out), exist_ok=True)
        code, output = _blender(_script("property_case.py", base, path, out))
        return path, code, output, out
    return job


def _ended_badly(code, out):
    """A case process that crashed, hung or wrote no result. Status 1 alone is not: Blender
    ends with 1 after any of its renders stopped with an error report (as a farm needs)."""
    return code not in (0, 1) or not os.path.exists(out)


def _property_problems(path, code, output, out):
    if _ended_badly(code, out):
        return [f"{path}: the Blender process ended with {code}: {output[-1500:]}"]
    if "Traceback" in output:
        return [f"{path}: a traceback was printed: {output[output.index('Traceback'):][:1500]}"]
    with open(out) as f:
        result = json.load(f)
    problems = []
    for entry in result["values"]:
        if entry["render"] not in ("ok", "refused"):
            problems.append(f"{path} = {entry['value']}: F12 {entry['render']}: {entry['message']}")
        if entry["viewport"] != "ok":
            problems.append(f"{path} = {entry['value']}: viewport: {entry.get('viewport_problem')}")
    return problems


def test_every_property_takes_every_bad_value_without_a_crash_or_a_traceback():
    _runs_here()
    directory = harness.tmp_dir()
    base = _base_scene(directory)
    runs = _parallel([_property_job(base, directory, path) for path in property_paths()])
    problems, rows = [], []
    for path, code, output, out in runs:
        found = _property_problems(path, code, output, out)
        problems += found
        result = json.load(open(out)) if os.path.exists(out) else {"values": []}
        rows.append({"case": path, "type": result.get("type", ""), "ok": not found, "values": result["values"],
                     "note": result.get("note")})
    _record("properties", rows)
    print(f"  {len(runs)} properties, {sum(len(r['values']) for r in rows)} values")
    assert not problems, "\n".join(problems[:40])


def test_every_operator_refuses_bad_input_leaving_the_scene_unchanged():
    _runs_here()
    directory = harness.tmp_dir()
    base = _base_scene(directory)

    def job(case):
        def run():
            out = os.path.join(directory, case.name, "result.json")
            os.makedirs(os.path.dirname(out), exist_ok=True)
            code, output = _blender(_script("operator_case.py", base, case.name, out))
            return case, code, output, out
        return run

    problems, rows = [], []
    for case, code, output, out in _parallel([job(case) for case in operator_cases.CASES]):
        result = None if _ended_badly(code, out) else json.load(open(out))
        found = operator_cases.problems(case, code, output, result)
        problems += found
        rows.append({"case": case.name, "operator": case.operator, "condition": case.condition,
                     "expect": case.expect, "ok": not found, "result": result, "problems": found})
    _record("operators", rows)
    print(f"  {len(rows)} operator cases")
    assert not problems, "\n".join(problems[:40])


def test_every_scene_condition_renders_or_refuses_cleanly_in_blender_b():
    _runs_here()
    env = harness.farm_env()
    directory = harness.tmp_dir()
    base = _base_scene(directory)

    def job(case):
        def run():
            folder = os.path.join(directory, case.name)
            os.makedirs(folder, exist_ok=True)
            blend = os.path.join(folder, "case.blend")
            code, output = _blender(_script("render_case.py", base, case.name, blend))
            if code != 0 or not os.path.exists(blend):
                return case, None, f"setting the case up failed ({code}): {output[-2000:]}", folder
            render_code, render_output = _blender(["-b", blend] + case.arguments(folder),
                                                  env=dict(env, **case.environment))
            return case, render_code, render_output, folder
        return run

    problems, rows = [], []
    for case, code, output, folder in _parallel([job(case) for case in render_cases.CASES]):
        found, outcome = render_cases.problems(case, code, output, folder)
        problems += found
        rows.append({"case": case.name, "condition": case.condition, "expect": case.expect, "ok": not found,
                     "outcome": outcome, "problems": found})
    _record("renders", rows)
    print(f"  {len(rows)} render cases")
    assert not problems, "\n".join(problems[:40])


def test_undo_and_redo_after_each_good_operator_give_its_frames_and_data_back():
    # Undo needs Blender's window: Debian's Blender under a virtual X server (the bpy module
    # has none).
    if not bpy.app.binary_path:
        harness.skip("undo needs Blender's window; the bpy module has none")
    if shutil.which("xvfb-run") is None:
        harness.skip("xvfb-run is not installed (scripts/setup.sh installs it)")
    directory = harness.tmp_dir()
    base = _base_scene(directory)

    def job(case):
        def run():
            out = os.path.join(directory, case.name, "undo.json")
            os.makedirs(os.path.dirname(out), exist_ok=True)
            command = ["xvfb-run", "-a", "-s", "-screen 0 1280x900x24", bpy.app.binary_path, "--factory-startup",
                       base, "--python", os.path.join(HERE, "undo_case.py"), "--", case.name, out]
            try:
                proc = subprocess.run(command, capture_output=True, text=True, timeout=CASE_TIMEOUT_S)
                output = proc.stdout + proc.stderr
            except subprocess.TimeoutExpired:
                output = "timed out"
            result = json.load(open(out)) if os.path.exists(out) else {"ok": False, "problem": output[-2000:]}
            return case, result
        return run

    problems, rows = [], []
    for case, result in _parallel([job(case) for case in operator_cases.CASES if case.undo]):
        if not result.get("ok"):
            problems.append(f"{case.operator} ({case.condition}): {result}")
        rows.append({"case": case.name, "operator": case.operator, "condition": case.condition, **result})
    _record("undo", rows)
    print(f"  {len(rows)} undo cases")
    assert not problems, "\n".join(problems)


harness.run(globals())

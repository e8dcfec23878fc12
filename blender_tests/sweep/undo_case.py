"""Undo and redo after a good operator call of the bad-input sweep (operator_cases.CASES with
undo=True), in Blender's real window (undo needs one: `blender -b` has no undo stack):

    xvfb-run blender --factory-startup BASE.blend --python undo_case.py -- CASE OUT.json

Renders the frame before the call (A) and after it (B), then undoes (the frame must be A again,
bit for bit) and redoes (B again), and writes what it found to OUT.json."""
import os
import sys
import traceback

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402
import numpy as np  # noqa: E402
import common  # noqa: E402
import operator_cases  # noqa: E402

NAME, OUT = common.argv()[:2]
FINGERPRINTS = {}
FOLDER = os.path.dirname(OUT)


def window_context():
    window = bpy.context.window_manager.windows[0]
    area = next(a for a in window.screen.areas if a.type == "VIEW_3D")
    region = next(r for r in area.regions if r.type == "WINDOW")
    return bpy.context.temp_override(window=window, screen=window.screen, area=area, region=region)


def frame(label, case):
    """The F12 pixels (or the refusal's words) of the current frame, drawn in Object Mode (Edit
    Mode is left and entered again without an undo step); the scene's fingerprint is kept too."""
    editing = bpy.context.object is not None and bpy.context.object.mode == "EDIT"
    if editing:
        bpy.ops.object.mode_set(mode="OBJECT")
    path = os.path.join(FOLDER, f"{label}.exr")
    outcome, message = common.render_outcome(path)
    state = common.fingerprint()
    if editing:
        bpy.ops.object.mode_set(mode="EDIT")
    FINGERPRINTS[label] = state
    if outcome != "ok":
        return f"{outcome}: {message}"
    image = bpy.data.images.load(path)
    px = np.empty(image.size[0] * image.size[1] * 4, np.float32)
    image.pixels.foreach_get(px)
    bpy.data.images.remove(image)
    return px.tobytes()


def run():
    result = {"case": NAME}
    try:
        case = operator_cases.BY_NAME[NAME]
        with window_context():
            if case.setup is not None:
                case.setup()
            bpy.ops.ed.undo_push(message="sweep: before")
            before = frame("before", case)
            status = getattr(bpy.ops.livecanvas, case.operator)("EXEC_DEFAULT", True, **case.kwargs)
            result["status"] = sorted(status)
            after = frame("after", case)
            result["changed"] = after != before
            bpy.ops.ed.undo()
            undone = frame("undone", case)
            bpy.ops.ed.redo()
            redone = frame("redone", case)
        result["undo_matches_before"] = undone == before
        result["redo_matches_after"] = redone == after
        # The data too: everything the fingerprint covers is as it was before, and after.
        result["undo_restores_data"] = FINGERPRINTS["undone"] == FINGERPRINTS["before"]
        result["redo_restores_data"] = FINGERPRINTS["redone"] == FINGERPRINTS["after"]
        result["data_changed"] = FINGERPRINTS["after"] != FINGERPRINTS["before"]
        result["ok"] = (result["undo_matches_before"] and result["redo_matches_after"]
                        and result["undo_restores_data"] and result["redo_restores_data"] and result["data_changed"]
                        and (result["changed"] or not case.changes_frame))
        if isinstance(before, str) or isinstance(after, str):
            result["ok"] = False
            result["problem"] = f"a frame did not render: {before if isinstance(before, str) else after}"
    except Exception:  # noqa: BLE001 - reported in the result
        result.update(ok=False, problem=traceback.format_exc())
    common.write(OUT, result)
    bpy.ops.wm.quit_blender()


common.enable_addon()
bpy.app.timers.register(run, first_interval=1.0)

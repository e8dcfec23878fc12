"""One operator case of the bad-input sweep (operator_cases.CASES), in its own Blender process:

    blender -b --factory-startup --python operator_case.py -- BASE.blend CASE OUT.json

Opens the base shot, sets the case's condition up, takes the scene's fingerprint, calls the
operator, and writes what happened: refused (with the report's words and whether the scene is
unchanged), finished (and how F12 and the viewport draw the frame after it), or FAIL (an
exception that is not an operator's report)."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402
import common  # noqa: E402
import operator_cases  # noqa: E402


def main():
    base, name, out = common.argv()[:3]
    case = operator_cases.BY_NAME[name]
    common.enable_addon()
    bpy.ops.wm.open_mainfile(filepath=base)
    if case.setup is not None:
        case.setup()
    before = common.fingerprint()
    operator = getattr(bpy.ops.livecanvas, case.operator)
    result = {"case": name}
    try:
        status = operator(**case.kwargs)
    except RuntimeError as error:
        message = str(error).strip()
        result.update(outcome="refused", message=message, poll="context is incorrect" in message)
    except (TypeError, ValueError) as error:  # Blender refused the argument itself
        result.update(outcome="refused", message=f"{type(error).__name__}: {error}", poll=False)
    except Exception as error:  # noqa: BLE001 - anything else is a failure of the case
        result.update(outcome="FAIL", message=f"{type(error).__name__}: {error}")
    else:
        if "FINISHED" in status:
            result.update(outcome="finished", message=None)
        else:  # CANCELLED without an error report: say so, it must leave the scene as it was
            result.update(outcome="refused", message=f"returned {sorted(status)} without an error", poll=False)
    if result["outcome"] == "refused":
        if bpy.context.object is not None and bpy.context.object.mode != "OBJECT":
            bpy.ops.object.mode_set(mode="OBJECT")  # the fingerprint reads meshes in Object Mode
        result["unchanged"] = common.fingerprint() == before
    if result["outcome"] == "finished":
        if bpy.context.object is not None and bpy.context.object.mode != "OBJECT":
            bpy.ops.object.mode_set(mode="OBJECT")
        frame = common.frame_outcome(os.path.join(os.path.dirname(out), "after.exr"))
        result.update(render=frame["render"], render_message=frame["message"], viewport=frame["viewport"],
                      viewport_problem=frame.get("viewport_problem"))
    common.write(out, result)


main()

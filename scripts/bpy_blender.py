"""Blender's command line for Blender as a Python module (the `bpy` wheel).

`python bpy_blender.py ARGS` does what `blender ARGS` does, for the arguments our tests, the demo,
the benchmarks and a render farm use, processed left to right as Blender does:

  -b / --background          (always: the module has no window)
  --factory-startup          factory settings, no user preferences
  --python-exit-code N       exit status when a --python script or expression raises
  --python FILE, --python-expr EXPR
  FILE.blend                 open it
  -o / --render-output PATH, -F / --render-format FORMAT, -s / -e (frame start / end)
  -t / --threads N           render threads (0: all)
  -f / --render-frame N, -a / --render-anim
  --                         the rest is for the script (sys.argv keeps it, as in Blender)

Without --factory-startup the user preferences of BLENDER_USER_CONFIG are read first, so the
add-ons enabled there are enabled, as on a farm node. A render that fails (an engine's ERROR
report) prints its message and exits with status 1, as `blender -b` does.
"""
import os
import runpy
import sys
import traceback


def _fail(message, status=1):
    print(message, flush=True)
    sys.stdout.flush()
    os._exit(status)  # the module's atexit handlers can hang on a half-finished render


def _render(bpy, animation, frame=None):
    scene = bpy.context.scene
    kept = scene.frame_start, scene.frame_end
    if frame is not None:  # as Blender's -f: an animation render of the one frame
        scene.frame_start = scene.frame_end = frame
    try:
        bpy.ops.render.render(animation=True) if animation or frame is not None else bpy.ops.render.render()
    except RuntimeError as error:
        _fail(f"Error: {error}")
    finally:
        scene.frame_start, scene.frame_end = kept


def _frame_number(bpy, text):
    scene = bpy.context.scene
    if text.startswith("+"):
        return scene.frame_start + int(text[1:])
    if text.startswith("-"):
        return scene.frame_end - int(text[1:])
    return int(text)


def main(argv):
    args = argv[:argv.index("--")] if "--" in argv else list(argv)
    factory = "--factory-startup" in args
    sys.argv = [sys.argv[0]] + list(argv)

    import bpy  # noqa: E402 - after sys.argv, as Blender sets it before any script runs

    if factory:
        bpy.ops.wm.read_factory_settings()
    else:
        bpy.ops.wm.read_userpref()
    exit_code = 0
    i = 0
    while i < len(args):
        arg = args[i]
        value = args[i + 1] if i + 1 < len(args) else None
        if arg in ("-b", "--background", "--factory-startup", "--enable-autoexec", "-noaudio"):
            pass
        elif arg == "--python-exit-code":
            exit_code = int(value)
            i += 1
        elif arg in ("--python", "-P", "--python-expr"):
            try:
                if arg == "--python-expr":
                    exec(compile(value, "<string>", "exec"), {"__name__": "__main__"})
                else:
                    runpy.run_path(value, run_name="__main__")
            except SystemExit as stop:
                raise
            except BaseException:
                traceback.print_exc()
                if exit_code:
                    _fail("Error: Python script failed, check the message in the system console", exit_code)
            i += 1
        elif arg in ("-o", "--render-output"):
            bpy.context.scene.render.filepath = value
            i += 1
        elif arg in ("-F", "--render-format"):
            bpy.context.scene.render.image_settings.file_format = value
            i += 1
        elif arg in ("-s", "--frame-start"):
            bpy.context.scene.frame_start = _frame_number(bpy, value)
            i += 1
        elif arg in ("-e", "--frame-end"):
            bpy.context.scene.frame_end = _frame_number(bpy, value)
            i += 1
        elif arg in ("-t", "--threads"):
            render = bpy.context.scene.render
            render.threads_mode = "AUTO" if int(value) == 0 else "FIXED"
            if int(value):
                render.threads = int(value)
            i += 1
        elif arg in ("-f", "--render-frame"):
            _render(bpy, False, _frame_number(bpy, value))
            i += 1
        elif arg in ("-a", "--render-anim"):
            _render(bpy, True)
        elif arg.endswith(".blend"):
            try:
                bpy.ops.wm.open_mainfile(filepath=os.path.abspath(arg))
            except RuntimeError as error:
                _fail(f"Error: cannot read file '{arg}': {error}")
        else:
            _fail(f"bpy_blender.py: unsupported argument {arg!r}")
        i += 1
    sys.stdout.flush()


if __name__ == "__main__":
    main(sys.argv[1:])

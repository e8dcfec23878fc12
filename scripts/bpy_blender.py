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
import atexit
import os
import runpy
import sys
import traceback


# The first bpy module whose wm.read_userpref works in background mode (4.2 crashes in it).
USERPREF_READABLE = (4, 5, 0)


def _exit(status):
    """Ends the process as Blender's own exit would: Python's exit functions run (the module's
    own among them), then the process ends without C++ static destructors, which in the bpy
    4.2 module free Python classes registered on a space type after Python is gone (a crash at
    exit whenever an add-on registered a panel)."""
    atexit._run_exitfuncs()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)


def _fail(message, status=1):
    print(message, flush=True)
    _exit(status)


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
    elif bpy.app.version >= USERPREF_READABLE:
        bpy.ops.wm.read_userpref()
    else:
        _fail(f"bpy {bpy.app.version_string}: the module cannot read user preferences (wm.read_userpref "
              "crashes it while reloading icons without a GPU); use --factory-startup")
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
                _exit(stop.code if isinstance(stop.code, int) else (0 if stop.code is None else 1))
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
    _exit(0)


if __name__ == "__main__":
    main(sys.argv[1:])

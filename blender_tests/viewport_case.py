"""The Rendered viewport in Blender's real window (run by test_interactive.py under Xvfb):

    xvfb-run blender --factory-startup --python viewport_case.py -- OUT.json

A region drawn in BRUSH, the 3D View looking through the camera in Rendered shading. Driven by
timers as a user would drive it: a pause, then a drag of the tail handle (a move every 50 ms),
then letting go, then a redraw with nothing changed. Writes, for each moment, how many textures
view_draw had uploaded and at which divisor the picture on screen was drawn; and the time of a
1280 x 720 texture upload (in a draw callback: the GPU's context is current there)."""
import json
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402

OUT = sys.argv[sys.argv.index("--") + 1]
log = {"moments": [], "upload_16f_ms": [], "upload_32f_ms": [], "error": None}


def view3d():
    window = bpy.context.window_manager.windows[0]
    area = next(a for a in window.screen.areas if a.type == "VIEW_3D")
    return window, area


def moment(label):
    from livecanvas.blender import viewport
    from livecanvas.core import work_counts

    states = viewport._previews.values()
    schedule = states[0]["schedule"] if states else None
    # changed_at: when the picture on screen was asked for (time.monotonic), so the test can
    # tell a drag (moves within SETTLE_S of each other) from moves a loaded machine drew apart.
    log["moments"].append({"label": label, "uploads": work_counts.counts().get("preview texture upload", 0),
                           "divisor": schedule.divisor if schedule else None,
                           "changed_at": schedule.changed_at if schedule else None})


def finish():
    with open(OUT, "w") as f:
        json.dump(log, f, indent=1)
    bpy.ops.wm.quit_blender()


def measure_upload():
    """A draw callback: times uploads of a 1280 x 720 float picture as view_draw makes them."""
    import gpu
    import numpy as np

    if len(log["upload_16f_ms"]) >= 5:
        return
    pixels = np.random.default_rng(1).random((720, 1280, 4), dtype=np.float32)
    for kind, name in (("RGBA16F", "upload_16f_ms"), ("RGBA32F", "upload_32f_ms")):
        start = time.perf_counter()
        buffer = gpu.types.Buffer("FLOAT", pixels.size, pixels.ravel())
        gpu.types.GPUTexture((1280, 720), format=kind, data=buffer)
        log[name].append((time.perf_counter() - start) * 1000.0)


def setup():
    import addon_utils

    addon_utils.enable("livecanvas", default_set=True)
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    bpy.context.view_layer.update()
    import character

    obj, tail = character.build("BRUSH", count=1500)
    bpy.context.scene.render.resolution_x, bpy.context.scene.render.resolution_y = 640, 480
    window, area = view3d()
    space = area.spaces.active
    space.shading.type = "RENDERED"
    space.region_3d.view_perspective = "CAMERA"
    space.overlay.show_overlays = False
    area.tag_redraw()
    return tail


def script():
    import character
    from livecanvas.core import work_counts

    tail = setup()
    handler = bpy.types.SpaceView3D.draw_handler_add(measure_upload, (), "WINDOW", "POST_PIXEL")
    yield 1.5                                      # the first picture, then a pause
    moment("at rest")
    work_counts.reset()
    for step in range(1, 9):                      # the drag: a move every 50 ms
        character.bend(tail, 0.05 * step)
        bpy.context.view_layer.update()
        view3d()[1].tag_redraw()
        yield 0.05
        moment(f"drag {step}")
    yield 1.0                                      # let go: the refinement comes by itself
    moment("settled")
    view3d()[1].tag_redraw()                       # a redraw with nothing changed
    yield 0.3
    moment("redrawn unchanged")
    bpy.types.SpaceView3D.draw_handler_remove(handler, "WINDOW")


def driver():
    steps = script()

    def tick():
        try:
            return next(steps)
        except StopIteration:
            finish()
        except Exception as error:  # the test reads it from OUT
            import traceback

            log["error"] = f"{error}\n{traceback.format_exc()}"
            finish()
        return None
    bpy.app.timers.register(tick, first_interval=0.5)


driver()

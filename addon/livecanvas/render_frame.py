"""One frame of the LIVECANVAS engine: depsgraph → draw items → native FACES → render result.

Errors the user can fix stop the render with report({'ERROR'}): that makes `blender -b` exit
with status 1 and keeps a blank frame from being saved as if it had succeeded.
"""
import traceback

from .core.camera import render_size
from .core.errors import LiveCanvasError
from .core.render_plan import background, check_render_size, draw_order, face_colors
from .engine import native
from .sync import camera_matrices, draw_items


def render_frame(engine, depsgraph):
    try:
        pixels = _draw(engine, depsgraph)
        if pixels is None:  # cancelled
            return
        height, width = pixels.shape[:2]
        result = engine.begin_result(0, 0, width, height)
        # One bulk copy; the render result wants (w*h, 4) rows, bottom row first.
        result.layers[0].passes["Combined"].rect.foreach_set(pixels.reshape(-1, 4))
        engine.end_result(result)
    except LiveCanvasError as error:
        engine.report({"ERROR"}, f"LiveCanvas: {error}")
    except Exception as error:  # a bug: still fail the render loudly rather than save a blank frame
        traceback.print_exc()
        engine.report({"ERROR"}, f"LiveCanvas: internal error: {type(error).__name__}: {error}")


def _draw(engine, depsgraph):
    scene = depsgraph.scene
    lc = native()
    width, height = render_size(scene.render.resolution_x, scene.render.resolution_y,
                                scene.render.resolution_percentage)
    check_render_size(width, height)
    camera = scene.camera
    if camera is None:
        raise LiveCanvasError(f"scene '{scene.name}' has no camera to render from")
    camera = camera.evaluated_get(depsgraph)
    view, projection = camera_matrices(depsgraph, camera, width, height)
    engine.update_stats("", "LiveCanvas: reading the scene")
    items = draw_order(draw_items(depsgraph, view, projection, width, height))
    settings = scene.livecanvas
    frame = background(width, height, settings.paper_color, scene.render.film_transparent)
    samples = int(settings.samples)
    for index, item in enumerate(items):
        if engine.test_break():
            return None
        engine.update_stats("", f"LiveCanvas: drawing {item.name} ({index + 1}/{len(items)})")
        engine.update_progress(index / max(1, len(items)))
        try:
            lc.composite_faces(frame, item.pixels, item.triangles,
                               face_colors(item.color, len(item.triangles)), samples)
        except ValueError as error:
            raise LiveCanvasError(f"object '{item.name}': {error}") from None
    engine.update_progress(1.0)
    return frame

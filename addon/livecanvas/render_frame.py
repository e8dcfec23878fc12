"""One frame of the LIVECANVAS engine: depsgraph → draw items → native styles → render result.

Errors the user can fix stop the render with report({'ERROR'}): that makes `blender -b` exit
with status 1 and keeps a blank frame from being saved as if it had succeeded.
"""
import time
import traceback


from .compose import FrameBuffers, draw_layers, keep_freed_memory, paper_image
from .core.camera import render_size
from .core.errors import LiveCanvasError
from .core.render_plan import check_render_size, draw_order
from .engine import native
from .preferences import keep_freed_memory_wanted
from .references import ReferenceProblem
from .render_compat import set_pass_pixels
from .sync import camera_matrices, draw_items

COVERAGE_PASS = "LC Coverage"
INDEX_PASS = "IndexOB"


def wanted_passes(view_layer):
    """(name, channels, channel ids, type) of the passes beyond Combined this view layer wants."""
    passes = []
    if view_layer.livecanvas.use_pass_coverage:
        passes.append((COVERAGE_PASS, 1, "A", "VALUE"))
    if view_layer.use_pass_object_index:
        passes.append((INDEX_PASS, 1, "X", "VALUE"))
    return passes


def render_threads(render):
    """Threads Blender's own setting asks for (Render Properties > Performance); the result
    does not depend on it, only the speed."""
    return max(1, int(render.threads))


# The frames of a render, kept for the next frame (see FrameBuffers): one render at a time
# draws here, and each frame is in the render result before the next one starts.
_buffers = FrameBuffers()


def render_frame(engine, depsgraph):
    try:
        keep_freed_memory(keep_freed_memory_wanted())
        view_layer = depsgraph.view_layer
        passes = wanted_passes(view_layer)
        layers = _draw(engine, depsgraph, want_index=any(p[0] == INDEX_PASS for p in passes))
        if layers is None:  # cancelled
            return
        scene = depsgraph.scene
        height, width = layers.strokes.shape[:2]
        paper = None if scene.render.film_transparent else paper_image(scene.livecanvas, width, height)
        pixels = layers.combined(paper, render_threads(scene.render), out=_buffers.get("combined", (height, width, 4)))
        for name, channels, ids, _ in passes:
            engine.add_pass(name, channels, ids, layer=view_layer.name)
        planes = [("Combined", pixels)]
        for name, _, _, _ in passes:
            data = layers.strokes[:, :, 3] if name == COVERAGE_PASS else layers.index
            planes.append((name, data[:, :, None]))
        write_result(engine, view_layer.name, planes)
    except LiveCanvasError as error:
        engine.report({"ERROR"}, f"LiveCanvas: {error}")
    except Exception as error:  # a bug: still fail the render loudly rather than save a blank frame
        traceback.print_exc()
        engine.report({"ERROR"}, f"LiveCanvas: internal error: {type(error).__name__}: {error}")


def write_result(engine, layer_name, planes):
    """Hands the frame to Blender: planes is [(pass name, (H, W, channels) float32)], row 0 at
    the bottom, one bulk copy per pass into one whole-frame result. (Bands of rows were tried:
    more calls, and no fewer page faults in Blender's result memory.)"""
    height, width = planes[0][1].shape[:2]
    result = engine.begin_result(0, 0, width, height, layer=layer_name)
    layer = result.layers[0]
    for name, data in planes:
        set_pass_pixels(layer.passes[name], data)
    engine.end_result(result)


def _draw(engine, depsgraph, want_index):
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
    start = time.perf_counter()
    engine.update_stats("", "LiveCanvas: reading the scene")
    problems = ReferenceProblem(scene.livecanvas.strict_references)
    items = draw_order(draw_items(depsgraph, view, projection, width, height, problems))
    for message in problems.messages:
        engine.report({"WARNING"}, f"LiveCanvas: {message}")

    def progress(number, total, name):
        engine.update_stats("", f"LiveCanvas: drawing {name} ({number + 1}/{total})")
        engine.update_progress(number / max(1, total))

    layers = draw_layers(lc, items, width, height, int(scene.livecanvas.samples), render_threads(scene.render),
                         want_index=want_index, should_stop=engine.test_break, progress=progress, buffers=_buffers)
    if layers is None:
        return None
    engine.update_progress(1.0)
    engine.update_stats("", f"LiveCanvas: {len(items)} objects in {time.perf_counter() - start:.2f} s")
    return layers

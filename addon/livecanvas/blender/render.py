"""F12 and `blender -b`: one frame of the LIVECANVAS engine, as snapshot → frame.render →
render result passes.

Errors the user can fix stop the render with report({'ERROR'}): that makes `blender -b` exit
with status 1 and keeps a blank frame from being saved as if it had succeeded.
"""
import os
import time
import traceback

from .. import provenance
from ..core import memory_budget
from ..core.camera import render_size
from ..core.errors import LiveCanvasError
from ..core.render_plan import check_render_size
from ..frame import blas_threads
from ..frame import render as frame_render
from ..frame import snapshot_file
from ..frame.buffers import FrameBuffers
from . import memory
from .compat.render_passes import set_pass_pixels
from .snapshot import camera_matrices, frame_snapshot

COVERAGE_PASS = "LC Coverage"
INDEX_PASS = "IndexOB"

# The frames of a render, kept for the next frame: one render at a time draws here, and each
# frame is in the render result before the next one starts.
_buffers = FrameBuffers()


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


def render_snapshot(depsgraph, strict_references=None, skip_failed=False, percentage=None):
    """The FrameSnapshot an F12 render of the depsgraph's frame draws. The preflight overrides
    the scene's Strict References, keeps going past a region that cannot be read (skip_failed)
    and may draw smaller (percentage instead of the scene's own)."""
    scene = depsgraph.scene
    full = render_size(scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage)
    check_render_size(*full)
    memory_budget.check(full[0] * full[1] * memory_budget.BYTES_PER_PIXEL, f"a {full[0]} x {full[1]} render",
                        "render it smaller, or in parts (Render Region)")
    width, height = full if percentage is None else render_size(
        scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage * percentage / 100)
    camera = scene.camera
    if camera is None:
        raise LiveCanvasError(f"scene '{scene.name}' has no camera to render from")
    if strict_references is None:
        strict_references = scene.livecanvas.strict_references
    view, projection = camera_matrices(depsgraph, camera.evaluated_get(depsgraph), width, height)
    return frame_snapshot(depsgraph, view, projection, width, height, int(scene.livecanvas.samples),
                          render_threads(scene.render), strict_references, skip_failed=skip_failed)


def save_snapshot(snapshot):
    """With LIVECANVAS_SAVE_SNAPSHOT=<folder> set, every rendered frame also saves what it was
    made from as <folder>/frame_<number>.npz (frame/snapshot_file.py): a bug report, or a test,
    renders exactly that frame again without Blender."""
    folder = os.environ.get("LIVECANVAS_SAVE_SNAPSHOT")
    if folder:
        os.makedirs(folder, exist_ok=True)
        snapshot_file.save(snapshot, os.path.join(folder, f"frame_{snapshot.frame:04d}.npz"))


def render_frame(engine, depsgraph):
    with blas_threads.one_thread():
        _render_frame(engine, depsgraph)


def _render_frame(engine, depsgraph):
    try:
        memory.before_frame()
        view_layer = depsgraph.view_layer
        passes = wanted_passes(view_layer)
        start = time.perf_counter()
        engine.update_stats("", "LiveCanvas: reading the scene")
        snapshot = render_snapshot(depsgraph)
        save_snapshot(snapshot)

        def progress(number, total, name):
            engine.update_stats("", f"LiveCanvas: drawing {name} ({number + 1}/{total})")
            engine.update_progress(number / max(1, total))

        frame = frame_render.render_layers(snapshot, want_index=any(p[0] == INDEX_PASS for p in passes),
                                           should_stop=engine.test_break, progress=progress, buffers=_buffers)
        if frame is None:  # cancelled
            return
        for message in frame.warnings:
            engine.report({"WARNING"}, f"LiveCanvas: {message}")
        engine.update_progress(1.0)
        engine.update_stats("", f"LiveCanvas: {frame.objects} objects in {time.perf_counter() - start:.2f} s")
        height, width = frame.layers.strokes.shape[:2]
        pixels = frame_render.combined(snapshot, frame, out=_buffers.get("combined", (height, width, 4)))
        for name, channels, ids, _ in passes:
            engine.add_pass(name, channels, ids, layer=view_layer.name)
        planes = [("Combined", pixels)]
        for name, _, _, _ in passes:
            data = frame.layers.strokes[:, :, 3] if name == COVERAGE_PASS else frame.layers.index
            planes.append((name, data[:, :, None]))
        write_result(engine, view_layer.name, planes)
    except LiveCanvasError as error:
        engine.report({"ERROR"}, f"LiveCanvas: {error}")
    except Exception as error:  # a bug: still fail the render loudly rather than save a blank frame
        traceback.print_exc()
        engine.report({"ERROR"}, f"LiveCanvas: internal error: {type(error).__name__}: {error}")


def write_result(engine, layer_name, planes):
    """Hands the frame to Blender: planes is [(pass name, (H, W, channels) float32)], row 0 at
    the bottom, one bulk copy per pass into one whole-frame result."""
    height, width = planes[0][1].shape[:2]
    result = engine.begin_result(0, 0, width, height, layer=layer_name)
    layer = result.layers[0]
    for name, data in planes:
        set_pass_pixels(layer.passes[name], data)
    engine.end_result(result)
    stamp_provenance(engine)


def stamp_provenance(engine):
    """Writes which build made the frame into the render's metadata (PNG text, EXR header), so
    that a studio can prove it; the whole render's result holds it (a layer's result does not)."""
    whole = engine.get_result()
    for field, value in provenance.frame_metadata():
        whole.stamp_data_add_field(field, value)

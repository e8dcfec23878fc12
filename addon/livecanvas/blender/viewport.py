"""The rendered viewport preview (Viewport Shading: Rendered): the same pipeline as an F12
render (snapshot → frame.render), for the 3D View's own view and size, redrawn when the scene
or the view changes, so scrubbing the timeline or dragging a handle shows the strokes riding
the mesh.

While the picture keeps changing (a drag, an orbit, a scrub) it is drawn at a fraction of the
view's size and stretched, and drawn in full once it settles (core/preview_schedule.py; the
scene's Coarse While Moving turns that off).

The pixels are computed without the GPU (preview_pixels, tested in background mode); only
view_draw touches the gpu module.
"""
import hashlib
import time

import numpy as np

from ..core import work_counts
from ..core.errors import LiveCanvasError
from ..core.preview_schedule import SETTLE_S, PreviewSchedule, coarse_size
from ..core.planar import matrix_array
from ..frame import blas_threads
from ..frame import render as frame_render
from ..frame.cache import BoundedCache
from . import memory, render_state
from .render import render_threads
from .snapshot import frame_snapshot, read_settings

# engine pointer → {"schedule": PreviewSchedule, "texture": GPUTexture, "updates": int, "bytes": int}; a closed
# viewport's engine is never told us, so old ones drop out by size (RGBA32F textures).
_previews = BoundedCache("viewport previews", max_bytes=1 << 30, max_entries=16, size=lambda s: s["bytes"])


def _state(engine):
    state = _previews.get(engine.as_pointer())
    if state is None:
        state = _previews.put(engine.as_pointer(), {"schedule": PreviewSchedule(), "texture": None, "updates": 0,
                                                    "bytes": 0})
    return state


def preview_snapshot(depsgraph, view, projection, width, height):
    """The FrameSnapshot a preview draws: at most 4 coverage samples (interactive), and missing
    references warn instead of refusing."""
    scene = depsgraph.scene
    return frame_snapshot(depsgraph, view, projection, width, height, min(int(scene.livecanvas.samples), 2),
                          render_threads(scene.render), strict_references=False, skip_failed=True)


def preview_frame(depsgraph, view, projection, width, height):
    """((H, W, 4) float32 linear RGBA, warnings) of the scene seen through view and projection
    (4x4). An object that cannot be drawn is left out, and says why in the warnings."""
    memory.before_frame()
    with blas_threads.one_thread():
        snapshot = preview_snapshot(depsgraph, view, projection, width, height)
        frame = frame_render.render_layers(snapshot, skip_failed=True)
        pixels = frame_render.combined(snapshot, frame)
    render_state.note_preview_drawn()
    return pixels, frame.warnings


def preview_pixels(depsgraph, view, projection, width, height):
    """(H, W, 4) float32 linear RGBA of the preview (see preview_frame)."""
    return preview_frame(depsgraph, view, projection, width, height)[0]


def settings_digest(depsgraph):
    """What the preview's settings are now: settings changed through a panel or a script reach
    no depsgraph update, so the next redraw compares this instead."""
    digest = hashlib.blake2b(digest_size=16)
    scene = depsgraph.scene.original
    digest.update(repr(read_settings(scene.livecanvas, {}).to_dict()).encode())
    for obj in scene.objects:
        if obj.type == "MESH" and obj.livecanvas.is_region:
            digest.update(obj.name.encode())
            digest.update(repr(read_settings(obj.livecanvas, {}).to_dict()).encode())
    return digest.digest()


def view_update(engine, context, depsgraph):
    _state(engine)["updates"] += 1  # something in the scene changed: the next draw recomputes


def view_draw(engine, context, depsgraph):
    import gpu
    from gpu_extras.presets import draw_texture_2d

    state = _state(engine)
    region, rv3d = context.region, context.region_data
    width, height = region.width, region.height
    view, projection = matrix_array(rv3d.view_matrix), matrix_array(rv3d.window_matrix)
    key = (view.tobytes(), projection.tobytes(), width, height, depsgraph.scene.frame_current, state["updates"],
           settings_digest(depsgraph))
    schedule = state["schedule"]
    divisor = schedule.plan(key, time.monotonic(), coarse_allowed=depsgraph.scene.livecanvas.coarse_preview)
    if divisor is not None:
        drawn_width, drawn_height = coarse_size(width, height, divisor)
        start = time.perf_counter()
        try:
            # Linear values: Blender colour-manages the viewport with the scene's view transform.
            pixels, warnings = preview_frame(depsgraph, view, projection, drawn_width, drawn_height)
            pixels = np.ascontiguousarray(pixels)
        except LiveCanvasError as error:
            engine.update_stats("", f"LiveCanvas: {error}")
            state["texture"] = None
            schedule.drawn(1, 0.0)  # an error is final: nothing to refine
            return
        buffer = gpu.types.Buffer("FLOAT", drawn_width * drawn_height * 4, pixels.ravel())
        # 32-bit floats as they are: a half-float texture is converted on the CPU first, which
        # costs four times the upload (docs/benchmarks.md).
        state["texture"] = gpu.types.GPUTexture((drawn_width, drawn_height), format="RGBA32F", data=buffer)
        work_counts.note("preview texture upload")
        schedule.drawn(divisor, (time.perf_counter() - start) * 1000.0)
        state["bytes"] = drawn_width * drawn_height * 16
        _previews.put(engine.as_pointer(), state)  # counted at its new size
        if divisor > 1:
            _refine_when_settled()
        # The header of the view says what is missing (a file, a pass), one sentence at a time.
        engine.update_stats("", f"LiveCanvas: {warnings[0]}" + (f" (and {len(warnings) - 1} more)" if len(warnings) > 1 else "")
                            if warnings else "")
    if state["texture"] is not None:
        gpu.state.blend_set("ALPHA_PREMULT")
        draw_texture_2d(state["texture"], (0, 0), width, height)  # a coarse picture is stretched
        gpu.state.blend_set("NONE")


def _refine_when_settled():
    import bpy

    if not bpy.app.timers.is_registered(_refine):
        bpy.app.timers.register(_refine, first_interval=SETTLE_S)


def _refine():
    """Timer: once a coarse picture's view has stopped changing, redraws the 3D Views so that it
    is drawn in full (view_draw decides which; a redraw of a settled full picture costs nothing)."""
    import bpy

    now = time.monotonic()
    waits = [w for w in (state["schedule"].settling(now) for state in _previews.values()) if w is not None]
    if not waits:
        return None
    if min(waits) > 0.0:
        return min(waits)
    for window in bpy.context.window_manager.windows:
        for area in window.screen.areas:
            if area.type == "VIEW_3D":
                area.tag_redraw()
    return None

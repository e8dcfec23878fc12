"""Draw items → layers of a frame: the strokes (premultiplied RGBA over nothing), the object
index where objects cover a pixel, and the strokes over the paper. Shared by F12 renders and
the viewport preview, so that both show the same picture.
"""
import mmap
import time

import bpy
import numpy as np

from . import app_handlers, textures
from .core.draw_calls import Dots, Faces, Lines, Stamps, Strokes
from .core.errors import LiveCanvasError
from .engine import native


def mapped_array(shape):
    """A float32 array of its own anonymous memory map (zero-filled), for frame-sized arrays
    kept between frames. Kept where numpy would put it, in one of Blender's jemalloc blocks of
    8 MB or more, it shares the arena of Blender's own big blocks for as long as it is held
    (measured on the development VM before keep_freed_memory: the render result's copies each
    frame went from ~9 and ~14 ms to ~90 and ~93 ms). A map of its own leaves them alone, and
    is handed back to the OS the moment it is dropped, whatever the allocator does."""
    count = int(np.prod(shape))
    return np.frombuffer(mmap.mmap(-1, max(4, 4 * count)), np.float32, count).reshape(shape)


class FrameBuffers:
    """Frame-sized float32 arrays kept from one frame to the next of a render. A fresh 1080p
    RGBA frame (33 MB) costs ~13 ms or more of page faults where it is first written (Blender's
    jemalloc hands blocks this large back to the OS when they are freed); refilling a kept one
    costs ~2 ms. A buffer handed out is overwritten by the next frame, so whoever holds these
    owns the frames' lifetime (render_frame, one frame at a time). In an interactive session
    they are given back RELEASE_AFTER_S after a render ends (see release_kept_frames)."""

    def __init__(self):
        self._arrays = {}
        _all_buffers.append(self)

    def clear(self):
        self._arrays.clear()

    def get(self, slot, shape, zero=False):
        array = self._arrays.get(slot)
        if array is None or array.shape != shape:
            self._arrays.pop(slot, None)  # the old one goes back before the new one is taken
            array = self._arrays[slot] = mapped_array(shape)
        if zero:
            array.fill(0.0)
        return array


# --- memory kept between frames ------------------------------------------------------------
# Kept frames are worth it while frames follow one another; an interactive session that
# rendered one 4K frame should not hold half a gigabyte for the rest of the day.
RELEASE_AFTER_S = 10.0
_all_buffers = []
_state = {"rendering": False, "ended": 0.0}


def release_kept_frames():
    """Gives back every kept frame buffer and paper (memory maps: the OS gets them at once),
    and the freed memory kept while rendering (see keep_freed_memory)."""
    for buffers in _all_buffers:
        buffers.clear()
    _papers.clear()
    release_freed_memory()


_told = set()


def keep_freed_memory(wanted):
    """Asked at each render and viewport preview. Blender allocates every frame's render result
    passes afresh (33 MB per 1080p RGBA pass), and its jemalloc hands freed pages back to the
    OS, so each frame's copies into them, and numpy's temporaries, took a page fault per 4 KB:
    ~200 of a ~370 ms 1080p frame on the development VM. Kept for reuse (native keep_freed_memory.h), they come
    back warm. `wanted` is the add-on preference; the state is said once per process in the
    console, for render-farm logs."""
    lc = native()
    state = lc.keep_freed_memory() if wanted else lc.release_freed_memory()
    if wanted and state["detail"] not in _told:
        _told.add(state["detail"])
        print(f"LiveCanvas: frame memory: {state['detail']}" + (f" ({state['allocator']})" if state["allocator"] else ""))
    return state


def release_freed_memory():
    """The drawing buffers this thread keeps between frames (the main thread: previews and
    `blender -b` renders; a render job's thread takes its own with it), then Blender's freed
    memory kept while rendering."""
    try:
        lc = native()
    except LiveCanvasError:  # no native module (it is what would have kept any): nothing kept
        return
    lc.release_thread_buffers()
    lc.release_freed_memory()


def _release_when_idle():
    """A timer (every few seconds, where Blender runs its event loop: `blender -b` keeps the
    frames, rendering one after another until it exits)."""
    if not _state["rendering"] and _state["ended"] and time.monotonic() - _state["ended"] >= RELEASE_AFTER_S:
        release_kept_frames()
        _state["ended"] = 0.0
    return RELEASE_AFTER_S / 4


# The render handlers may run on the render job's thread: they only note the time; the
# release happens on the main thread's timer.
@bpy.app.handlers.persistent
def _on_render_init(*_args):
    _state["rendering"] = True


@bpy.app.handlers.persistent
def _on_render_end(*_args):
    _state["rendering"], _state["ended"] = False, time.monotonic()


def note_preview_drawn():
    """A viewport preview was drawn (main thread): what it keeps is given back RELEASE_AFTER_S
    after the last one, as after a render."""
    if not _state["rendering"]:
        _state["ended"] = time.monotonic()


_HANDLERS = (
    (bpy.app.handlers.render_init, _on_render_init),
    (bpy.app.handlers.render_complete, _on_render_end),
    (bpy.app.handlers.render_cancel, _on_render_end),
)


def register():
    app_handlers.connect(_HANDLERS)
    if not bpy.app.timers.is_registered(_release_when_idle):
        bpy.app.timers.register(_release_when_idle, first_interval=RELEASE_AFTER_S / 4, persistent=True)


def unregister():
    app_handlers.disconnect(_HANDLERS)
    if bpy.app.timers.is_registered(_release_when_idle):
        bpy.app.timers.unregister(_release_when_idle)
    release_kept_frames()


def _fresh(slot, shape):
    return np.zeros(shape, np.float32)


class Layers:
    def __init__(self, strokes, index):
        self.strokes = strokes  # (H, W, 4) float32 premultiplied, transparent where nothing is drawn
        self.index = index      # (H, W) float32 object pass index of the top object, or None

    def combined(self, paper, threads=0, out=None):
        """The strokes over paper ((H, W, 4) float32 opaque, from paper_image), or the strokes
        alone where paper is None (a transparent film). out: an (H, W, 4) float32 array to
        write into (its contents are replaced), or None for a new one."""
        if paper is None:
            return self.strokes
        out = np.empty_like(self.strokes) if out is None else out
        np.copyto(out, paper)
        native().composite_over(out, self.strokes, threads)  # the strokes over the paper
        return out


_papers = {}  # key → (H, W, 4) float32, the last two made (a render's and the viewport's)


def paper_image(scene_settings, width, height):
    """(H, W, 4) float32 opaque paper: the paper colour, times the paper texture's grain tiled
    over the frame in screen space. Made once for a given look and size and kept (a render's
    frames all share it), so it is read-only."""
    texture = None
    if scene_settings.paper_texture != "NONE" and scene_settings.paper_strength > 0.0:
        texture = "paper_grain" if scene_settings.paper_texture == "GRAIN" else (
            "image:" + scene_settings.paper_image.name if scene_settings.paper_image else None)
        if texture is None:
            raise LiveCanvasError("the paper texture is set to Image but no paper image is chosen")
    color = tuple(float(c) for c in scene_settings.paper_color[:3])
    key = (color, width, height, texture, textures.content_key(texture) if texture else None,
           float(scene_settings.paper_scale), float(scene_settings.paper_strength))
    if key in _papers:
        return _papers[key]
    while len(_papers) >= 2:
        _papers.pop(next(iter(_papers)))
    image = mapped_array((height, width, 4))  # kept: see mapped_array
    image[:, :, :3] = np.asarray(color, np.float32)
    image[:, :, 3] = 1.0
    if texture is not None:
        image[:, :, :3] *= _grain(texture, scene_settings, width, height)[:, :, None]
    image.flags.writeable = False  # shared by every frame made with this look
    _papers[key] = image
    return image


def _grain(texture, scene_settings, width, height):
    """(H, W) grain factor of a paper texture around 1, tiled over the frame in screen space."""
    tex = textures.pixels(texture)
    grey = tex[:, :, 0] * 0.2126 + tex[:, :, 1] * 0.7152 + tex[:, :, 2] * 0.0722
    grey = grey / max(float(grey.mean()), 1e-6)  # around 1, so the paper keeps its colour on average
    scale = max(scene_settings.paper_scale, 1e-3)
    ys = (np.floor(np.arange(height) * scale).astype(np.int64)) % grey.shape[0]
    xs = (np.floor(np.arange(width) * scale).astype(np.int64)) % grey.shape[1]
    grain = grey[ys][:, xs]
    strength = float(scene_settings.paper_strength)
    return np.clip(1.0 - strength + strength * grain, 0.0, 2.0).astype(np.float32)


def _draw_item(lc, frame, item, samples, threads):
    for call in item.calls:
        if isinstance(call, Faces):
            if len(call.triangles):
                lc.composite_faces(frame, call.pixels, call.triangles, call.colors, samples)
        elif isinstance(call, Dots):
            if len(call.radii):
                lc.draw_dots(frame, call.centers, call.radii, call.colors, threads=threads)
        elif isinstance(call, Lines):
            if len(call.widths):
                lc.draw_lines(frame, call.a, call.b, call.widths, call.colors, threads=threads)
        elif isinstance(call, Stamps):
            if len(call.centers):
                lc.draw_stamps(frame, call.centers, call.axes, call.colors, call.texture_index,
                               textures.texture_set(call.textures), threads=threads)
        elif isinstance(call, Strokes):
            if len(call.first) > 1:
                lc.draw_strokes(frame, call.points, call.widths, call.first, call.colors, threads=threads)
        else:
            raise LiveCanvasError(f"unknown draw call {type(call).__name__}")


def draw_layers(lc, items, width, height, samples, threads, want_index=False, should_stop=None, progress=None,
                buffers=None):
    """Layers of one frame from draw items in draw order; None when should_stop() says so.
    buffers: a FrameBuffers to draw into (its earlier frames are overwritten), or None for
    new arrays."""
    frame = (lambda slot, shape: buffers.get(slot, shape, zero=True)) if buffers is not None else _fresh
    strokes = frame("strokes", (height, width, 4))
    index = frame("index", (height, width)) if want_index else None
    for number, item in enumerate(items):
        if should_stop is not None and should_stop():
            return None
        if progress is not None:
            progress(number, len(items), item.name)
        try:
            if index is None:
                _draw_item(lc, strokes, item, samples, threads)
            else:
                # The object alone, then over the rest: where it covers at least half a pixel,
                # the pixel is its.
                layer = frame("object", strokes.shape)
                _draw_item(lc, layer, item, samples, threads)
                strokes *= 1.0 - layer[:, :, 3:4]
                strokes += layer
                index[layer[:, :, 3] >= 0.5] = float(item.pass_index)
        except ValueError as error:
            raise LiveCanvasError(f"object '{item.name}': {error}") from None
    return Layers(strokes, index)

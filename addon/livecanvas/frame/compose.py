"""Draw calls → the layers of a frame: the strokes (premultiplied RGBA over nothing) and the
object index where objects cover a pixel; then the strokes over the paper."""
import numpy as np

from .. import native
from ..core.draw_calls import Blend, Dots, Faces, Lines, Stamps, Strokes
from ..core.errors import LiveCanvasError
from . import textures


def _fresh(slot, shape, zero=True):
    return np.zeros(shape, np.float32) if zero else np.empty(shape, np.float32)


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
        native.module().composite_over(out, self.strokes, threads, below=paper)  # the paper read, not copied
        return out


def _draw_item(lc, frame, item, samples, threads, images, blank=False):
    if not _draw_calls(lc, frame, item.calls, samples, threads, images, blank):
        frame.fill(0.0)  # nothing drawn: still cleared


def _hide_behind(lc, strokes, item, samples, threads, coverage):
    """Clears what is drawn so far where the item's mesh covers (Hide Behind): an overlapping
    part drawn before it no longer shows through its strokes. coverage: a zeroed scratch frame."""
    if len(item.triangles) == 0:
        return
    lc.composite_faces(coverage, item.pixels, item.triangles, np.ones((len(item.triangles), 4), np.float32), samples,
                       threads)
    strokes *= 1.0 - coverage[:, :, 3:4]


def _clear_if_blank(frame, blank):
    """For a call that composites over what the frame holds (faces, blends): a blank frame is
    cleared first. Returns False, as the frame is no longer blank either way."""
    if blank:
        frame.fill(0.0)
    return False


def _draw_calls(lc, frame, calls, samples, threads, images, blank=False):
    """Draws the calls in order into frame. blank: frame's pixels are stale, to be taken as
    transparent: the first stamps, dots, lines or strokes drawn clear them as they draw (the
    native draw calls' blank=True), sparing a pass over the frame's memory; faces and blends
    clear them first. Returns False where the frame is still blank (no call drew)."""
    for call in calls:
        if isinstance(call, Blend):
            blank = _clear_if_blank(frame, blank)
            mix = np.zeros_like(frame)
            for layer_calls, weight in call.layers:
                layer = np.zeros_like(frame)
                _draw_calls(lc, layer, layer_calls, samples, threads, images)
                mix += np.float32(weight) * layer
            lc.composite_over(frame, mix, threads)
        elif isinstance(call, Faces):
            if len(call.triangles):
                blank = _clear_if_blank(frame, blank)
                lc.composite_faces(frame, call.pixels, call.triangles, call.colors, samples, threads)
        elif isinstance(call, Dots):
            if len(call.radii):
                lc.draw_dots(frame, call.centers, call.radii, call.colors, threads=threads, blank=blank)
                blank = False
        elif isinstance(call, Lines):
            if len(call.widths):
                lc.draw_lines(frame, call.a, call.b, call.widths, call.colors, threads=threads, blank=blank)
                blank = False
        elif isinstance(call, Stamps):
            if len(call.centers):
                lc.draw_stamps(frame, call.centers, call.axes, call.colors, call.texture_index,
                               textures.texture_set(call.textures, images), threads=threads, blank=blank)
                blank = False
        elif isinstance(call, Strokes):
            if len(call.first) > 1:
                lc.draw_strokes(frame, call.points, call.widths, call.first, call.colors, threads=threads, blank=blank)
                blank = False
        else:
            raise LiveCanvasError(f"unknown draw call {type(call).__name__}")
    return not blank


def draw_layers(lc, items, width, height, samples, threads, images, want_index=False, should_stop=None,
                progress=None, buffers=None):
    """Layers of one frame from draw items in draw order; None when should_stop() says so.
    buffers: a FrameBuffers to draw into (its earlier frames are overwritten), or None for
    new arrays. images: the snapshot's, for stamps textured by Blender images."""
    frame = (lambda slot, shape, zero=True: buffers.get(slot, shape, zero=zero)) if buffers is not None else _fresh
    # The strokes' old pixels are left for the first item's drawing to clear (see _draw_calls)
    # where nothing reads them before: no Hide Behind first, no object layers to add up.
    blank = bool(items) and not items[0].hides_behind and not want_index
    strokes = frame("strokes", (height, width, 4), zero=not blank)
    index = frame("index", (height, width)) if want_index else None
    for number, item in enumerate(items):
        if should_stop is not None and should_stop():
            return None
        if progress is not None:
            progress(number, len(items), item.name)
        try:
            if item.hides_behind:
                _hide_behind(lc, strokes, item, samples, threads, frame("coverage", strokes.shape))
            if index is None:
                _draw_item(lc, strokes, item, samples, threads, images, blank=blank and number == 0)
            else:
                # The object alone, then over the rest: where it covers at least half a pixel,
                # the pixel is its.
                layer = frame("object", strokes.shape, zero=False)
                _draw_item(lc, layer, item, samples, threads, images, blank=True)
                strokes *= 1.0 - layer[:, :, 3:4]
                strokes += layer
                index[layer[:, :, 3] >= 0.5] = float(item.pass_index)
        except ValueError as error:
            raise LiveCanvasError(f"object '{item.name}': {error}") from None
    return Layers(strokes, index)

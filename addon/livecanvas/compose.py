"""Draw items → layers of a frame: the strokes (premultiplied RGBA over nothing), the object
index where objects cover a pixel, and the strokes over the paper. Shared by F12 renders and
the viewport preview, so that both show the same picture.
"""
import numpy as np

from .core.errors import LiveCanvasError
from .core.render_plan import face_colors


class Layers:
    def __init__(self, strokes, index):
        self.strokes = strokes  # (H, W, 4) float32 premultiplied, transparent where nothing is drawn
        self.index = index      # (H, W) float32 object pass index of the top object, or None

    def combined(self, paper_color, transparent):
        """The strokes over the paper (or over nothing with a transparent film)."""
        if transparent:
            return self.strokes
        out = np.empty_like(self.strokes)
        keep = 1.0 - self.strokes[:, :, 3:4]
        out[:, :, :3] = self.strokes[:, :, :3] + np.asarray(paper_color[:3], np.float32) * keep
        out[:, :, 3] = 1.0
        return out


def _draw_item(lc, frame, item, samples, threads):
    if item.style == "DOTS":
        centers, radii, colors = item.dots
        if len(radii):
            lc.draw_dots(frame, centers, radii, colors, threads=threads)
    elif item.style == "MESH":
        a, b, widths, colors = item.lines
        if len(widths):
            lc.draw_lines(frame, a, b, widths, colors, threads=threads)
    else:
        lc.composite_faces(frame, item.pixels, item.triangles, face_colors(item.color, len(item.triangles)), samples)


def draw_layers(lc, items, width, height, samples, threads, want_index=False, should_stop=None, progress=None):
    """Layers of one frame from draw items in draw order; None when should_stop() says so."""
    strokes = np.zeros((height, width, 4), dtype=np.float32)
    index = np.zeros((height, width), dtype=np.float32) if want_index else None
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
                layer = np.zeros_like(strokes)
                _draw_item(lc, layer, item, samples, threads)
                strokes *= 1.0 - layer[:, :, 3:4]
                strokes += layer
                index[layer[:, :, 3] >= 0.5] = float(item.pass_index)
        except ValueError as error:
            raise LiveCanvasError(f"object '{item.name}': {error}") from None
    return Layers(strokes, index)

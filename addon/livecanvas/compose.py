"""Draw items → layers of a frame: the strokes (premultiplied RGBA over nothing), the object
index where objects cover a pixel, and the strokes over the paper. Shared by F12 renders and
the viewport preview, so that both show the same picture.
"""
import numpy as np

from . import textures
from .core.draw_calls import Dots, Faces, Lines, Stamps, Strokes
from .core.errors import LiveCanvasError
from .engine import native


class Layers:
    def __init__(self, strokes, index):
        self.strokes = strokes  # (H, W, 4) float32 premultiplied, transparent where nothing is drawn
        self.index = index      # (H, W) float32 object pass index of the top object, or None

    def combined(self, paper_color, transparent, paper_texture=None, threads=0):
        """The strokes over the paper (or over nothing with a transparent film). paper_texture:
        (H, W) float32 factor multiplied into the paper colour (paper grain), or None."""
        if transparent:
            return self.strokes
        out = np.empty_like(self.strokes)
        paper = np.asarray(paper_color[:3], np.float32)
        if paper_texture is not None:
            np.multiply(paper_texture[:, :, None], paper, out=out[:, :, :3])
        else:
            out[:, :, :3] = paper
        out[:, :, 3] = 1.0
        native().composite_over(out, self.strokes, threads)  # the strokes over the paper
        return out


def paper_factor(scene_settings, width, height):
    """(H, W) grain factor of the paper texture, tiled over the frame in screen space, or None."""
    if scene_settings.paper_texture == "NONE" or scene_settings.paper_strength <= 0.0:
        return None
    name = "paper_grain" if scene_settings.paper_texture == "GRAIN" else (
        "image:" + scene_settings.paper_image.name if scene_settings.paper_image else None)
    if name is None:
        raise LiveCanvasError("the paper texture is set to Image but no paper image is chosen")
    tex = textures.pixels(name)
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

"""What a frame draws and in which order: the pure part of the render engine."""
from dataclasses import dataclass

import numpy as np

from .errors import LiveCanvasError

MAX_RENDER_SIDE = 16384


@dataclass
class DrawItem:
    """One LiveCanvas object, ready for the rasteriser."""

    name: str
    order_offset: int
    depth: float          # distance of the object's origin in front of the camera
    pixels: np.ndarray    # (V, 2) float64
    triangles: np.ndarray  # (F, 3) int32, only triangles wholly in front of the camera
    style: str = "FACES"  # see styles.STYLES
    pass_index: int = 0   # Blender's object pass index, for the IndexOB pass
    calls: list = None    # what to draw, in order (core/draw_calls.py)
    hides_behind: bool = False  # what is drawn before it does not show through it (Hide Behind)


def check_render_size(width, height):
    if width < 1 or height < 1:
        raise LiveCanvasError(f"render size {width} x {height} has no pixels")
    if width > MAX_RENDER_SIDE or height > MAX_RENDER_SIDE:
        raise LiveCanvasError(
            f"render size {width} x {height} is over the {MAX_RENDER_SIDE} px limit per side")


def draw_order(items):
    """Back to front: lower order offset first, then farther from the camera first; the
    object name breaks ties so that the order never depends on Blender's iteration order."""
    return sorted(items, key=lambda it: (it.order_offset, -it.depth, it.name))


def visible_triangles(triangles, in_front):
    """Triangles whose three vertices are in front of the camera."""
    triangles = np.asarray(triangles, dtype=np.int32).reshape(-1, 3)
    return triangles[np.all(in_front[triangles], axis=1)]


def face_colors(color, count):
    """(count, 4) float32 premultiplied colours for FACES (one flat colour per object until
    background references exist)."""
    r, g, b, a = (float(c) for c in color)
    return np.tile(np.array([r * a, g * a, b * a, a], dtype=np.float32), (count, 1))


def background(width, height, paper_color, transparent):
    """The frame before any object: transparent, or the opaque paper colour."""
    frame = np.zeros((height, width, 4), dtype=np.float32)
    if not transparent:
        frame[:, :, :3] = np.asarray(paper_color[:3], dtype=np.float32)
        frame[:, :, 3] = 1.0
    return frame

"""Temporal coherence, measured on rendered frames: how much of the change from frame t to
frame t+1 the motion of the mesh does not explain.

Frame t is warped by the mesh's deformation — each pixel of frame t+1 inside the object is
traced back through its deformed triangle to where that point of the drawing was at t — and
compared with frame t+1. Strokes that ride the mesh leave only resampling error; strokes that
are re-seeded every frame (boil = 1, the shower-door baseline) leave everything.
"""
import numpy as np


def bilinear(frame, xy):
    """(N, 4) samples of an (H, W, 4) frame at pixel coordinates xy (pixel (i, j) centre at
    (i + ½, j + ½)), clamped at the edges."""
    h, w = frame.shape[:2]
    x = np.clip(xy[:, 0] - 0.5, 0, w - 1)
    y = np.clip(xy[:, 1] - 0.5, 0, h - 1)
    x0, y0 = np.floor(x).astype(np.int64), np.floor(y).astype(np.int64)
    x1, y1 = np.minimum(x0 + 1, w - 1), np.minimum(y0 + 1, h - 1)
    fx, fy = (x - x0)[:, None], (y - y0)[:, None]
    top = frame[y0, x0] * (1 - fx) + frame[y0, x1] * fx
    bottom = frame[y1, x0] * (1 - fx) + frame[y1, x1] * fx
    return top * (1 - fy) + bottom * fy


def soften(frame):
    """A [1 2 1]/4 filter along both axes: resampling a stroke's antialiased edge half a pixel
    off is an error of the warp, not a change of the picture; this keeps it from dominating."""
    f = np.asarray(frame, dtype=np.float64)
    padded = np.pad(f, ((1, 1), (1, 1), (0, 0)), mode="edge")
    rows = 0.25 * padded[:-2] + 0.5 * padded[1:-1] + 0.25 * padded[2:]
    return 0.25 * rows[:, :-2] + 0.5 * rows[:, 1:-1] + 0.25 * rows[:, 2:]


def unexplained_change(lc, frame_t, frame_t1, pixels_t, pixels_t1, triangles):
    """Mean absolute difference (over RGBA, over the pixels the object covers at t+1) between
    frame t+1 and frame t warped by the mesh motion, both softened (see soften).

    frame_t, frame_t1    (H, W, 4) float renders
    pixels_t, pixels_t1  (V, 2) the mesh's vertices in pixels at t and t+1
    triangles            (F, 3)
    lc                   the native module (locate_particles, map_particles)
    """
    h, w = frame_t1.shape[:2]
    jj, ii = np.mgrid[0:h, 0:w]
    centres = np.stack([ii.ravel() + 0.5, jj.ravel() + 0.5], axis=1).astype(np.float64)
    located = lc.locate_particles(np.ascontiguousarray(pixels_t1, dtype=np.float64), triangles, centres, 0)
    if len(located["triangle"]) == 0:
        raise ValueError("the object covers no pixel of frame t+1")
    back = lc.map_particles(np.ascontiguousarray(pixels_t, dtype=np.float64), triangles, located)
    source = located["source"]
    now = soften(frame_t1).reshape(-1, 4)[source]
    before = bilinear(soften(frame_t), back)
    return float(np.abs(now - before).mean())

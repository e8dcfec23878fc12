"""Curves flattened into polygons: Bézier splines sampled like Blender's resolution_u."""
import numpy as np


def flatten_bezier(co, handle_left, handle_right, resolution, cyclic=True):
    """Samples a Bézier spline into an (N, 3) polyline.

    co, handle_left, handle_right: (P, 3) control points and their handles.
    resolution: samples per segment (Blender's resolution_u), >= 1.
    A cyclic spline gets its closing segment; the last point is not repeated.
    """
    co = np.asarray(co, dtype=np.float64).reshape(-1, 3)
    hl = np.asarray(handle_left, dtype=np.float64).reshape(-1, 3)
    hr = np.asarray(handle_right, dtype=np.float64).reshape(-1, 3)
    resolution = max(1, int(resolution))
    n = co.shape[0]
    segments = n if cyclic else n - 1
    if n == 0 or segments <= 0:
        return co.copy()
    i = np.arange(segments)
    j = (i + 1) % n
    t = (np.arange(resolution) / resolution)[None, :, None]
    p0, p1, p2, p3 = co[i][:, None], hr[i][:, None], hl[j][:, None], co[j][:, None]
    s = 1.0 - t
    pts = s ** 3 * p0 + 3 * s * s * t * p1 + 3 * s * t * t * p2 + t ** 3 * p3
    pts = pts.reshape(-1, 3)
    if not cyclic:
        pts = np.vstack([pts, co[-1:]])
    return pts

"""CONTOUR (beyond the thesis): sketchy outline strokes along the region's boundary loops —
cartoon outlines. Control points are placed once on the rest boundary, each with its own
fixed wobble and each pass with its own start and overshoot, and ride the mesh."""
import numpy as np

from ...core import strokes
from ...core import work_counts
from ...core.boundary_loops import chain_loops
from ...core.deterministic import stream
from ...core.draw_calls import Strokes
from ..cache import BoundedCache

_plans = BoundedCache("contour plans", max_bytes=128 << 20, max_entries=16)


def _boundary_points(rest, spacing):
    """[(points (N, 2), triangle (N,), barycentric (N, 3))] per boundary loop, resampled every
    `spacing` rest units along the loop."""
    tris = rest.triangles
    edges = np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]])
    owner = np.tile(np.arange(len(tris)), 3)
    key = np.sort(edges, axis=1)
    _, inverse, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    boundary = counts[inverse] == 1
    edge_triangle = {tuple(e): t for e, t in zip(key[boundary], owner[boundary])}
    loops = []
    for loop in chain_loops(key[boundary]):
        loop = np.asarray(loop)
        a, b = rest.xy[loop], rest.xy[np.roll(loop, -1)]
        lengths = np.linalg.norm(b - a, axis=1)
        total = lengths.sum()
        count = max(8, int(np.ceil(total / spacing)))
        s = np.arange(count) * total / count
        edge = np.minimum(np.searchsorted(np.cumsum(lengths), s, side="right"), len(loop) - 1)
        t = (s - (np.cumsum(lengths) - lengths)[edge]) / np.maximum(lengths[edge], 1e-300)
        va, vb = loop[edge], np.roll(loop, -1)[edge]
        tri = np.array([edge_triangle[(min(x, y), max(x, y))] for x, y in zip(va, vb)])
        bary = np.zeros((count, 3))
        corners = tris[tri]
        bary[np.arange(count), np.argmax(corners == va[:, None], axis=1)] = 1.0 - t
        bary[np.arange(count), np.argmax(corners == vb[:, None], axis=1)] += t
        loops.append((a[edge] + (b[edge] - a[edge]) * t[:, None], tri, bary))
    return loops


def _plan(f):
    s = f.stroke
    seed = s.stroke_seed + f.seed_offset()
    key = ("CONTOUR", f.rest.digest, s.contour_passes, round(s.wobble, 9), round(s.length, 9), seed)
    cached = _plans.get(key)
    if cached is not None:
        return cached
    work_counts.note("plan CONTOUR")
    spacing = max(s.length / 6.0, 1e-6)
    random = stream(seed)
    tri, bary, offsets, first = [], [], [], [0]
    for points, t, b in _boundary_points(f.rest, spacing):
        count = len(points)
        tangent = np.roll(points, -1, axis=0) - np.roll(points, 1, axis=0)
        normal = np.stack([-tangent[:, 1], tangent[:, 0]], axis=1)
        normal /= np.maximum(np.linalg.norm(normal, axis=1, keepdims=True), 1e-300)
        for _ in range(s.contour_passes):
            # Each pass starts somewhere along the loop and overshoots its start a little.
            start = int(random.random() * count)
            run = (start + np.arange(count + max(1, count // 12))) % count
            # Smooth wobble: random offsets at every 4th point, interpolated between.
            knots = random.random(len(run) // 4 + 2) * 2 - 1
            wobble = np.interp(np.arange(len(run)) / 4.0, np.arange(len(knots)), knots) * s.wobble
            tri.append(t[run])
            bary.append(b[run])
            offsets.append(normal[run] * wobble[:, None])
            first.append(first[-1] + len(run))
    plan = {"triangle": np.concatenate(tri).astype(np.int32), "barycentric": np.concatenate(bary),
            "offset": np.concatenate(offsets), "first": np.asarray(first, np.int64)}
    plan["random"] = np.zeros((len(plan["triangle"]), 5), np.float32)
    return _plans.put(key, plan)


def draw(f):
    s = f.stroke
    plan = _plan(f)
    everything = np.arange(len(plan["triangle"]))
    tri = plan["triangle"]
    # Each point's wobble is a rest-space offset, carried by its triangle's map.
    points = f.positions(plan, everything) + strokes.apply_jacobians(f.jacobians[tri], plan["offset"])
    first = plan["first"]
    lengths = np.diff(first)
    along = everything - np.repeat(first[:-1], lengths)
    u = along / np.maximum(np.repeat(lengths, lengths) - 1, 1)
    taper = 1.0 - s.taper * (2.0 * np.abs(u - 0.5)) ** 2  # thin ends, full middle
    widths = s.width * f.scales[tri] * taper
    visible = np.logical_and.reduceat(f.visible[tri], first[:-1])
    if not visible.any():
        return []
    keep = np.flatnonzero(np.repeat(visible, lengths))
    sub_first = np.concatenate([[0], np.cumsum(lengths[visible])]).astype(np.int32)
    rgba = np.asarray(s.pencil_color, np.float32).copy()
    rgba[3] *= s.opacity
    colors = np.tile(strokes.premultiplied(rgba[None])[0], (int(visible.sum()), 1))
    pts, w, sf = f.lc.smooth_strokes(np.ascontiguousarray(points[keep], np.float64), widths[keep], sub_first, 2)
    return [Strokes(pts, w, sf, colors)]

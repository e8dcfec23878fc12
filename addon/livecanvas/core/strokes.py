"""Stroke geometry from particles: dots, oriented lines, and the rest-space rectangles of stamps
(which the native carried_stamps carries to pixels each frame). A stroke's shape is defined in
rest space and carried by its triangle's affine map.

Pure numpy. Everything a dot looks like comes from its particle's own random attributes and
its reference colour, both fixed at birth, and from its triangle's current affine map — so a
dot rides the drawing and changes only as the drawing does (DESIGN.md §3).
"""
import numpy as np

# Columns of a particle's `random` attributes (native ParticleAttribute).
SIZE, ANGLE, COLOR, ORDER, KEEP = range(5)


def triangle_scales(jacobians):
    """(F,) how much each triangle magnifies lengths, rest units → pixels: √|det J|."""
    j = np.asarray(jacobians, dtype=np.float64).reshape(-1, 4)
    return np.sqrt(np.abs(j[:, 0] * j[:, 3] - j[:, 1] * j[:, 2]))


def jittered(values, random, amount):
    """values × (1 + amount · (2u − 1)), u the particle's own uniform number in [0, 1)."""
    return values * (1.0 + amount * (2.0 * np.asarray(random, dtype=np.float64) - 1.0))


def premultiplied(colors):
    c = np.asarray(colors, dtype=np.float32).copy()
    c[:, :3] *= c[:, 3:4]
    return c


def dot_primitives(positions, scales, colors, random, dot_size, size_jitter=0.0, size_by_tone=False, color_jitter=0.0,
                   darkness=None):
    """Centres (N, 2), radii (N,) in pixels and premultiplied colours (N, 4) of DOTS.

    positions  (N, 2) particle positions in pixels
    scales     (N,) the magnification of each particle's triangle (triangle_scales)
    colors     (N, 4) straight linear RGBA from the references
    random     (N, 5) the particles' random attributes
    dot_size   radius in rest units
    darkness   (N,) tone at each particle, needed when size_by_tone
    """
    radii = jittered(dot_size * np.asarray(scales, dtype=np.float64), random[:, SIZE], size_jitter)
    if size_by_tone:
        radii = radii * np.sqrt(np.clip(np.asarray(darkness, dtype=np.float64), 0.0, 1.0))  # dot area ∝ darkness
    rgba = np.asarray(colors, dtype=np.float32).copy()
    if color_jitter > 0.0:
        factor = jittered(np.ones(len(rgba)), random[:, COLOR], 0.5 * color_jitter).astype(np.float32)
        rgba[:, :3] *= factor[:, None]
    # Radii snapped to 1/4096 px, as the rasteriser snaps centres to 1/256 px: a deformation that
    # moves everything by whole pixels leaves rounding noise (~1e-13 px) in the triangle maps,
    # which must not reach the coverage's last bit.
    radii = np.round(np.maximum(radii, 0.0) * 4096.0) / 4096.0
    return np.ascontiguousarray(positions, dtype=np.float64), radii, premultiplied(rgba)


def mesh_edges(triangles):
    """(E, 2) unique edges of the triangles, each once, sorted (a stable draw order)."""
    t = np.asarray(triangles, dtype=np.int64).reshape(-1, 3)
    if len(t) == 0:
        return np.zeros((0, 2), dtype=np.int64)
    edges = np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
    edges.sort(axis=1)
    return np.unique(edges, axis=0)


def columns(*values):
    """(N, K) float64 array whose columns are the K given (N,) arrays. Not np.stack(axis=1),
    which numpy 1.24 (Debian 12's) copies row by row (docs/benchmarks.md, "Measurements behind
    the code")."""
    out = np.empty((len(values[0]), len(values)))
    for k, value in enumerate(values):
        out[:, k] = value
    return out


def apply_jacobians(jacobians, vectors):
    """(N, 2) rest-space vectors carried by (N, 4) linear maps (a00, a01, a10, a11)."""
    j = np.asarray(jacobians, dtype=np.float64).reshape(-1, 4)
    v = np.asarray(vectors, dtype=np.float64).reshape(-1, 2)
    return columns(j[:, 0] * v[:, 0] + j[:, 1] * v[:, 1], j[:, 2] * v[:, 0] + j[:, 3] * v[:, 1])


def particle_angles(base, random, jitter):
    """(N,) rest-space stroke angles: base (scalar or (N,)) turned by each particle's own
    `angle` number, up to ± jitter."""
    return np.asarray(base, dtype=np.float64) + jitter * (2.0 * np.asarray(random[:, ANGLE], np.float64) - 1.0)


def rest_rectangles(angles, lengths, widths):
    """(cos·length, sin·length, cos·width, sin·width) of rest-space rectangles lengths × widths
    turned by angles: the part of a stamp's axes that does not change as the mesh moves (the
    native carried_stamps carries them by the triangles' maps each frame)."""
    c, s = np.cos(angles), np.sin(angles)
    return c * lengths, s * lengths, c * widths, s * widths


def line_strokes(centers, jacobians, angles, lengths, widths_px, taper):
    """Three-point strokes (ends, middle) of straight lines through the centres: (P, 2) points,
    (P,) widths and (S + 1,) offsets for a Strokes draw call. The ends are `taper` thinner."""
    n = len(centers)
    c, s = np.cos(angles), np.sin(angles)
    half = apply_jacobians(jacobians, columns(c * lengths, s * lengths)) * 0.5
    points = np.empty((n, 3, 2))
    points[:, 0], points[:, 1], points[:, 2] = centers - half, centers, centers + half
    widths = np.empty((n, 3))
    widths[:, 1] = widths_px
    widths[:, 0] = widths[:, 2] = widths_px * (1.0 - taper)
    return points.reshape(-1, 2), widths.ravel(), np.arange(0, 3 * n + 1, 3, dtype=np.int32)


def smooth_strokes(points, widths, first, samples_per_segment):
    """Catmull–Rom curves through each stroke's control points (ends clamped), k samples per
    segment, widths interpolated linearly: the control points ride the mesh, the curve between
    them is drawn afresh each frame from where they are.

    points (P, 2), widths (P,), first (S + 1,) offsets → the same for the sampled curves.
    """
    points = np.asarray(points, dtype=np.float64)
    widths = np.asarray(widths, dtype=np.float64)
    first = np.asarray(first, dtype=np.int64)
    k = int(samples_per_segment)
    n = np.diff(first)
    out_n = np.where(n > 0, (n - 1) * k + 1, 0)
    out_first = np.concatenate([[0], np.cumsum(out_n)])
    out_points = np.empty((out_first[-1], 2))
    out_widths = np.empty(out_first[-1])
    # The last control point of every stroke closes its curve.
    last = first[1:] - 1
    out_points[out_first[1:] - 1] = points[last]
    out_widths[out_first[1:] - 1] = widths[last]
    segments = np.flatnonzero(np.repeat(n > 1, n) & (np.arange(len(points)) != np.repeat(last, n)))
    if len(segments):
        stroke = np.repeat(np.arange(len(n)), n)[segments]
        local = segments - first[stroke]
        p1 = segments
        p0 = np.maximum(p1 - 1, first[stroke])
        p2 = p1 + 1
        p3 = np.minimum(p1 + 2, last[stroke])
        t = (np.arange(k) / k)[None, :, None]
        a, b, c, d = (points[i][:, None, :] for i in (p0, p1, p2, p3))
        curve = 0.5 * (2 * b + (c - a) * t + (2 * a - 5 * b + 4 * c - d) * t ** 2 + (3 * b - a - 3 * c + d) * t ** 3)
        w = widths[p1][:, None] * (1 - t[:, :, 0]) + widths[p2][:, None] * t[:, :, 0]
        where = (out_first[stroke] + local * k)[:, None] + np.arange(k)[None, :]
        out_points[where.ravel()] = curve.reshape(-1, 2)
        out_widths[where.ravel()] = w.ravel()
    return out_points, out_widths, out_first.astype(np.int32)

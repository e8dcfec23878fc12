"""Per-frame primitives of the DOTS and MESH styles, from particles already mapped to pixels.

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

"""SKETCHY (thesis §2.1.2, fig. 4.4): a pencil line at each particle, along a chosen angle or
the reference's edges, turned by the particle's own jitter; tapered; density by tone when the
pass is a TONE pass."""
import numpy as np

from ...core import strokes
from ...core.draw_calls import Strokes


def draw(f):
    s = f.stroke
    calls = []
    for key, p in f.particle_sets():
        keep = f.visible_in_order(p)
        if len(keep) == 0:
            continue
        random = p["random"][keep]
        tri = p["triangle"][keep]
        angles = strokes.particle_angles(f.base_angles(key, p, keep), random, s.angle_jitter)
        lengths = strokes.jittered(np.full(len(keep), s.length), random[:, strokes.SIZE], s.size_jitter)
        widths = s.width * f.scales[tri]  # rest units → px: the line thickens and thins with the drawing
        points, w, first = strokes.line_strokes(f.positions(p, keep), f.jacobians[tri], angles, lengths, widths, s.taper)
        calls.append(Strokes(points, w, first, strokes.premultiplied(f.stroke_colors(key, p, keep))))
    return calls

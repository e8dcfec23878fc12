"""BRUSH (thesis §2.1.2): a coloured brush texture stamped at each particle, oriented by the
style's angle (or the reference's edges) plus the particle's own jitter, stretched and turned
by its triangle's map."""
import numpy as np

from .. import textures
from ...core import strokes
from ...core.draw_calls import Stamps


def draw(f):
    s = f.stroke
    name = textures.brush_name(s)
    calls = []
    for key, p in f.particle_sets():
        keep = f.visible_in_order(p)
        if len(keep) == 0:
            continue
        random = p["random"][keep]
        angles = strokes.particle_angles(f.base_angles(key, p, keep), random, s.angle_jitter)
        size = strokes.jittered(np.full(len(keep), s.size), random[:, strokes.SIZE], s.size_jitter)
        axes = strokes.oriented_axes(f.jacobians[p["triangle"][keep]], angles, size * s.aspect, size)
        calls.append(Stamps(f.positions(p, keep), axes, strokes.premultiplied(f.stroke_colors(key, p, keep)),
                            np.zeros(len(keep), np.int32), (name,)))
    return calls

"""HALFTONE (thesis ch. 5): evenly spread particles, each a dot whose area follows the tone;
below the threshold, no dot."""
import numpy as np

from ...core import strokes
from ...core.draw_calls import Dots


def draw(f):
    s = f.stroke
    calls = []
    for key, p in f.particle_sets():
        keep = f.visible_in_order(p)
        tone = f.darkness(key, p, keep)
        inked = tone > s.threshold
        keep, tone = keep[inked], tone[inked]
        if len(keep) == 0:
            continue
        # Dot area ∝ darkness above the threshold, so the printed grey follows the reference.
        level = (tone - s.threshold) / max(1.0 - s.threshold, 1e-6)
        centers, radii, rgba = strokes.dot_primitives(
            f.positions(p, keep), f.scales[p["triangle"][keep]], f.stroke_colors(key, p, keep), p["random"][keep],
            s.dot_size, size_by_tone=True, darkness=level)
        calls.append(Dots(centers, radii, rgba))
    return calls

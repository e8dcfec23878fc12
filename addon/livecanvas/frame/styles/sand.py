"""SAND (thesis ch. 5): each particle is dark or light sand by the tone under it (threshold),
drawn as a stamp of grains from the dark- or light-sand texture, turned by its own angle."""
import numpy as np

from ...core import strokes
from ...core.draw_calls import Stamps


def draw(f):
    s = f.stroke
    calls = []
    for key, p in f.particle_sets():
        keep = f.visible_in_order(p)
        if len(keep) == 0:
            continue
        random = p["random"][keep]
        dark = (f.darkness(key, p, keep) > s.threshold).astype(np.int32)  # texture 1 = dark sand
        angles = 2.0 * np.pi * random[:, strokes.ANGLE].astype(np.float64)
        size = strokes.jittered(np.full(len(keep), s.size), random[:, strokes.SIZE], s.size_jitter)
        centers, axes = f.carried_stamps(p["triangle"][keep], p["barycentric"][keep],
                                         strokes.columns(*strokes.rest_rectangles(angles, size, size)))
        tint = np.tile(np.float32([1.0, 1.0, 1.0, s.opacity]), (len(keep), 1))  # the sand's own colours
        calls.append(Stamps(centers, axes, strokes.premultiplied(tint), dark, ("sand_light", "sand_dark")))
    return calls

"""STIPPLE: the particles of STIPPLE passes (weighted Voronoi stippling, Secord 2002) drawn as
ink dots, sized by the tone under them (other passes are drawn the same way)."""
from ...core import strokes
from ...core.draw_calls import Dots


def draw(f):
    s = f.stroke
    calls = []
    for key, p in f.particle_sets():
        keep = f.visible_in_order(p)
        if len(keep) == 0:
            continue
        tone = f.darkness(key, p, keep)
        centers, radii, rgba = strokes.dot_primitives(
            f.positions(p, keep), f.scales[p["triangle"][keep]], f.stroke_colors(key, p, keep), p["random"][keep],
            s.dot_size, size_jitter=0.0, size_by_tone=True, darkness=0.25 + 0.75 * tone)
        calls.append(Dots(centers, radii, rgba))
    return calls

"""BRUSH (thesis §2.1.2): a coloured brush texture stamped at each particle, oriented by the
style's angle (or the reference's edges) plus the particle's own jitter, stretched and turned
by its triangle's map."""
import numpy as np

from .. import references, textures
from ..cache import BoundedCache
from ...core import strokes, work_counts
from ...core.draw_calls import Stamps
from .context import same_source

# (object name, pass key) → what its stamps keep while only the mesh moves (see _rest_stamps).
_rest = BoundedCache("brush stamps at rest", max_bytes=256 << 20, max_entries=64,
                     size=lambda entry: sum(a.nbytes for a in entry[3]))


def draw(f):
    s = f.stroke
    name = textures.brush_name(s, f.images, f.problems, f.object.name)
    calls = []
    for key, p in f.particle_sets():
        keep = f.visible_in_order(p)
        if len(keep) == 0:
            continue
        rest, colors, triangle, barycentric = _rest_stamps(f, key, p, keep)
        centers, axes = f.carried_stamps(triangle, barycentric, rest)
        calls.append(Stamps(centers, axes, colors, np.zeros(len(keep), np.int32), (name,)))
    return calls


def _rest_stamps(f, key, p, keep):
    """The stamps' rest-space rectangles ((K, 4) rows of strokes.rest_rectangles), premultiplied
    colours, and their particles' triangles and barycentric coordinates gathered in draw order:
    what a drag or a scrub leaves as it is, read in order by carried_stamps each frame. Made
    again when a setting, the particles, the visible particles or the colour and angle sources
    (the references' cached arrays, compared by identity and kept alive here) change."""
    s = f.stroke
    # The arrays the colours and angles come from; asking for them also reports their problems.
    color_source = f.color_source(key, p)
    angle_source = (references.edge_angles(f.object, key, p, f.images, f.problems) if s.follow_reference
                    else float(s.angle))
    values = (s.angle_jitter, s.size, s.size_jitter, s.aspect, s.color_jitter, s.opacity, s.use_reference_color,
              s.follow_reference)
    sources = (p, p["random"], color_source, angle_source)
    cache_key = (f.object.name, key)
    cached = _rest.get(cache_key)
    if cached is not None:
        c_values, c_sources, c_keep, result = cached
        if (c_values == values and all(same_source(a, b) for a, b in zip(c_sources, sources))
                and len(c_keep) == len(keep) and np.array_equal(c_keep, keep)):
            return result
    work_counts.note("brush stamps at rest")
    random = p["random"][keep]
    base = np.full(len(keep), float(s.angle)) if not s.follow_reference else angle_source[keep]
    angles = strokes.particle_angles(base, random, s.angle_jitter)
    size = strokes.jittered(np.full(len(keep), s.size), random[:, strokes.SIZE], s.size_jitter)
    rest = strokes.columns(*strokes.rest_rectangles(angles, size * s.aspect, size))
    colors = strokes.premultiplied(f.stroke_colors(key, p, keep))
    result = (rest, colors, p["triangle"][keep], p["barycentric"][keep])
    for array in result:
        array.flags.writeable = False  # shared by every frame until remade
    _rest.put(cache_key, (values, sources, keep, result))
    return result

"""FACES (flat-filled triangles), DOTS (a dot per particle) and MESH (the wireframe)."""
import numpy as np

from ...core import strokes
from ...core.draw_calls import Dots, Faces, Lines
from ...core.references import darkness
from ...core.render_plan import face_colors


def faces(f):
    return [Faces(f.pixels, f.visible_triangles, face_colors(f.settings.color, len(f.visible_triangles)))]


def dots(f):
    s = f.settings
    calls = []
    for key, p in f.particle_sets():
        keep = f.visible_in_order(p)
        if len(keep) == 0:
            continue
        colors = f.colors(key, p)[keep]
        tone = darkness(colors) if s.dot_size_by_tone else None
        centers, radii, rgba = strokes.dot_primitives(
            f.positions(p, keep), f.scales[p["triangle"][keep]], colors, p["random"][keep], s.dot_size,
            s.dot_size_jitter, s.dot_size_by_tone, s.color_jitter, tone)
        calls.append(Dots(centers, radii, rgba))
    return calls


def mesh(f):
    edges = strokes.mesh_edges(f.visible_triangles)
    color = strokes.premultiplied(np.asarray([f.settings.color], np.float32))
    return [Lines(np.ascontiguousarray(f.pixels[edges[:, 0]]), np.ascontiguousarray(f.pixels[edges[:, 1]]),
                  np.full(len(edges), float(f.settings.line_width)), np.repeat(color, len(edges), axis=0))]

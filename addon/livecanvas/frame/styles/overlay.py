"""The mesh overlay (thesis figs. 4.7 and 5.x): a region's deformed wireframe and its handles'
vertices drawn over its style, so that a render shows how the mesh and the control points move
the strokes. Sizes are in pixels, so the overlay reads the same at any resolution."""
import numpy as np

from ...core import strokes
from ...core.draw_calls import Dots, Lines

WIRE = (0.10, 0.16, 0.32, 0.55)     # dark blue, see-through: the strokes stay readable under it
HANDLE = (0.85, 0.10, 0.08, 1.0)    # control points in red, as the thesis draws them


def overlay_calls(pixels, triangles, handle_sets, height):
    """Draw calls for the wireframe of triangles (F, 3) at pixels (V, 2) and a dot on every
    vertex of each handle set [(n,) int]; height: the frame's, in pixels."""
    scale = max(height / 720.0, 0.25)
    edges = strokes.mesh_edges(triangles)
    calls = []
    if len(edges):
        wire = strokes.premultiplied(np.asarray([WIRE], np.float32))
        calls.append(Lines(np.ascontiguousarray(pixels[edges[:, 0], :2]), np.ascontiguousarray(pixels[edges[:, 1], :2]),
                           np.full(len(edges), 1.2 * scale), np.repeat(wire, len(edges), axis=0)))
    vertices = np.unique(np.concatenate([np.asarray(h, np.int64) for h in handle_sets])) if handle_sets else []
    if len(vertices):
        dot = strokes.premultiplied(np.asarray([HANDLE], np.float32))
        calls.append(Dots(np.ascontiguousarray(pixels[vertices, :2]), np.full(len(vertices), 4.0 * scale),
                          np.repeat(dot, len(vertices), axis=0)))
    return calls

"""Boundary loops of a mesh: the closed chains of edges used by exactly one face.

A faceless mesh (e.g. a circle primitive without fill) is taken as its edges alone.
"""
import numpy as np

from .errors import LiveCanvasError


def polygon_edges(loop_starts, loop_totals, loop_vertices):
    """All polygon sides as an (L, 2) array of vertex index pairs, in polygon order."""
    loop_starts = np.asarray(loop_starts, dtype=np.int64)
    loop_totals = np.asarray(loop_totals, dtype=np.int64)
    loop_vertices = np.asarray(loop_vertices, dtype=np.int64)
    if loop_vertices.size == 0:
        return np.zeros((0, 2), dtype=np.int64)
    # The next loop within each polygon, wrapping at its end.
    index = np.arange(loop_vertices.size)
    poly_of_loop = np.repeat(np.arange(loop_starts.size), loop_totals)
    offset = index - loop_starts[poly_of_loop]
    nxt = loop_starts[poly_of_loop] + (offset + 1) % loop_totals[poly_of_loop]
    return np.stack([loop_vertices, loop_vertices[nxt]], axis=1)


def boundary_edges(edges, loop_starts=(), loop_totals=(), loop_vertices=()):
    """Edges used by exactly one polygon; all edges when the mesh has no polygons."""
    sides = polygon_edges(loop_starts, loop_totals, loop_vertices)
    if sides.shape[0] == 0:
        return np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    key = np.sort(sides, axis=1)
    unique, counts = np.unique(key, axis=0, return_counts=True)
    return unique[counts == 1]


def chain_loops(edges):
    """Chains undirected edges into closed loops of vertex indices.

    Every vertex on the boundary must have exactly two boundary edges; anything else (an open
    chain, a vertex where loops touch) is not a region boundary and raises LiveCanvasError.
    Loops start at their smallest vertex index, so the result is deterministic.
    """
    edges = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    if edges.shape[0] == 0:
        raise LiveCanvasError("the mesh has no boundary edges")
    neighbours = {}
    for a, b in edges.tolist():
        if a == b:
            continue
        neighbours.setdefault(a, []).append(b)
        neighbours.setdefault(b, []).append(a)
    for v, ns in neighbours.items():
        if len(ns) != 2:
            kind = "an open end" if len(ns) == 1 else "a vertex where boundaries touch"
            raise LiveCanvasError(
                f"vertex {v} is {kind} ({len(ns)} boundary edges); "
                "a region boundary must be closed loops that do not touch")
    loops, seen = [], set()
    for start in sorted(neighbours):
        if start in seen:
            continue
        loop, prev, cur = [start], None, start
        seen.add(start)
        while True:
            a, b = neighbours[cur]
            nxt = b if a == prev else a
            if nxt == start:
                break
            loop.append(nxt)
            seen.add(nxt)
            prev, cur = cur, nxt
        loops.append(np.array(loop, dtype=np.int64))
    return loops

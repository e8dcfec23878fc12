import numpy as np
import pytest

from core.boundary_loops import boundary_edges, chain_loops
from core.errors import LiveCanvasError


def grid_quads(n):
    """An n x n grid of quads as Blender stores polygons: starts, totals, loop vertices."""
    verts = lambda r, c: r * (n + 1) + c
    loops = []
    for r in range(n):
        for c in range(n):
            loops += [verts(r, c), verts(r, c + 1), verts(r + 1, c + 1), verts(r + 1, c)]
    starts = np.arange(n * n) * 4
    return starts, np.full(n * n, 4), np.array(loops)


def test_grid_boundary_is_one_loop_around_the_outside():
    starts, totals, loops = grid_quads(3)
    edges = boundary_edges(np.zeros((0, 2)), starts, totals, loops)
    assert len(edges) == 12
    (loop,) = chain_loops(edges)
    assert len(loop) == 12
    assert loop[0] == 0  # starts at the smallest vertex index
    inner = {5, 6, 9, 10}
    assert not inner & set(loop.tolist())


def test_faceless_mesh_uses_its_edges():
    edges = np.array([[0, 1], [1, 2], [2, 3], [3, 0], [4, 5], [5, 6], [6, 4]])
    loops = chain_loops(boundary_edges(edges))
    assert [len(l) for l in loops] == [4, 3]


def test_open_chain_is_a_clear_error():
    with pytest.raises(LiveCanvasError, match="vertex 0 is an open end"):
        chain_loops(np.array([[0, 1], [1, 2]]))


def test_touching_loops_are_a_clear_error():
    edges = np.array([[0, 1], [1, 2], [2, 0], [0, 3], [3, 4], [4, 0]])
    with pytest.raises(LiveCanvasError, match="where boundaries touch"):
        chain_loops(edges)

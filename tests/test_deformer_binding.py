"""The Deformer binding's per-frame path: positions written into the caller's float32 array,
and the inverted-triangle count of those positions in the same call (what the live shape key
and the panel's fold count use)."""
import math

import numpy as np
import pytest

from livecanvas import native


def bar():
    lc = native.module()
    rect = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 2.0], [0.0, 2.0]])
    m = lc.mesh_region([rect], vertex_budget=1500, lloyd_iterations=5, seed=1)
    v = np.ascontiguousarray(m["vertices"], np.float64)
    tri = np.ascontiguousarray(m["triangles"], np.int32)
    handles = [np.flatnonzero(v[:, 0] < 0.5).astype(np.int32), np.flatnonzero(v[:, 0] > 9.5).astype(np.int32)]
    return lc, v, tri, handles


def maps(turn_degrees, x, y):
    """The left handle held, the right one turned about its centre (10, 1) and moved by (x, y)."""
    c, s = math.cos(math.radians(turn_degrees)), math.sin(math.radians(turn_degrees))
    centre = np.array([10.0, 1.0])
    shift = centre - np.array([[c, -s], [s, c]]) @ centre + (x, y)
    return np.array([[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], [[c, -s, shift[0]], [s, c, shift[1]]]])


@pytest.mark.parametrize("kind", ["ARAP", "TPS"])
def test_the_count_of_a_solve_is_that_of_the_positions_it_wrote(kind):
    lc, v, tri, handles = bar()
    d = lc.Deformer(kind, v, tri, handles)
    out = np.zeros((len(v), 3), np.float32)
    out[:, 2] = 7.0
    for pose, folds in (((0.0, 0.0, 0.0), False), ((180.0, -6.0, 0.3), True)):
        got, inverted = d.solve_transforms(maps(*pose), out=out, count_inverted=True)
        assert got is out and np.all(out[:, 2] == 7.0), "z must be left as it was"
        expected = lc.count_inverted_triangles(v, out[:, :2].astype(np.float64), tri)
        assert inverted == expected
        assert (inverted > 0) == folds, (pose, inverted)
        # The same positions as the call without the count.
        again = np.zeros_like(out)
        d.solve_transforms(maps(*pose), out=again)
        assert np.array_equal(again[:, :2], out[:, :2])


def test_a_count_needs_the_array_it_counts():
    lc, v, tri, handles = bar()
    d = lc.Deformer("ARAP", v, tri, handles)
    with pytest.raises(ValueError, match="count_inverted needs out="):
        d.solve_transforms(maps(0.0, 0.0, 0.0), count_inverted=True)


@pytest.mark.parametrize("kind", ["ARAP", "TPS", "FEATURE"])
def test_a_pose_from_maps_is_the_pose_from_the_targets_they_make(kind):
    # ARAP and TPS solve a pose from their precomputed responses to the handles' maps; it
    # must be the deformation of the handle vertices those maps move.
    lc, v, tri, handles = bar()
    d = lc.Deformer(kind, v, tri, handles)
    pose = maps(35.0, -2.0, 1.5)
    targets = np.concatenate([v[h] @ pose[i][:, :2].T + pose[i][:, 2] for i, h in enumerate(handles)])
    from_maps, from_targets = d.solve_transforms(pose), d.solve(targets)
    assert np.abs(from_maps - from_targets).max() < 1e-9
    moved = np.abs(from_maps - v).max()
    assert moved > 1.0, moved

"""locate_points, the plan picture's lookup of where each pixel centre lies on the rest mesh,
finds what locate_particles finds, in point order, without its random attributes or sorting."""
import numpy as np
import pytest

from livecanvas import native


def test_located_points_are_the_located_particles_in_point_order():
    lc = native.module()
    rect = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 2.0], [0.0, 2.0]])
    mesh = lc.mesh_region([rect], vertex_budget=400, seed=1)
    jj, ii = np.mgrid[0:220, 0:420]
    centres = np.stack([-0.1 + (ii.ravel() + 0.5) * 0.01, -0.1 + (jj.ravel() + 0.5) * 0.01], axis=1)
    particles = lc.locate_particles(mesh["vertices"], mesh["triangles"], centres, 0)
    located = lc.locate_points(mesh["vertices"], mesh["triangles"], centres)
    order = np.argsort(particles["source"], kind="stable")
    assert 0 < len(located["point"]) < len(centres)  # the centres outside the rectangle are left out
    assert (located["point"] == particles["source"][order]).all()
    assert (located["triangle"] == particles["triangle"][order]).all()
    assert located["barycentric"].tobytes() == particles["barycentric"][order].tobytes()
    again = lc.locate_points(mesh["vertices"], mesh["triangles"], centres, threads=1)
    assert all(again[key].tobytes() == located[key].tobytes() for key in located)
    centres[3, 0] = np.nan
    with pytest.raises(ValueError, match="a point is not finite"):
        lc.locate_points(mesh["vertices"], mesh["triangles"], centres)

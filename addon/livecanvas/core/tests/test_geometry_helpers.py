import numpy as np
import pytest

from core.camera import project_to_pixels, render_size
from core.curves import flatten_bezier
from core.errors import LiveCanvasError
from core.grid_mesh import grid_mesh, grid_rows_for
from core.mesh_settings import mesh_arguments
from core.planar import planar_loops, transform_points
from core.render_plan import DrawItem, background, check_render_size, draw_order, face_colors, visible_triangles


def test_bezier_circle_approximation_stays_on_the_circle():
    # Blender's 4-point Bézier circle: handles at kappa = 0.5523 of the radius.
    k = 0.5522847498
    co = np.array([[1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0]], float)
    tangent = np.array([[0, 1, 0], [-1, 0, 0], [0, -1, 0], [1, 0, 0]], float)
    pts = flatten_bezier(co, co - k * tangent, co + k * tangent, 12, cyclic=True)
    assert pts.shape == (48, 3)
    r = np.linalg.norm(pts[:, :2], axis=1)
    assert np.all(np.abs(r - 1.0) < 3e-4)


def test_open_bezier_keeps_its_last_point():
    co = np.array([[0, 0, 0], [1, 0, 0]], float)
    pts = flatten_bezier(co, co, co, 4, cyclic=False)
    assert pts.shape == (5, 3) and np.allclose(pts[-1], [1, 0, 0])


def test_planar_loops_keep_the_xy_plane_and_find_any_other():
    square = np.array([[0, 0], [2, 0], [2, 1], [0, 1]], float)
    loops, frame = planar_loops([np.c_[square, np.full(4, 2.0)]], "curve 'A'")
    assert np.array_equal(frame, np.eye(4)) and np.array_equal(loops[0], square)
    # The 2D Animation template draws in the XZ plane: x stays X, y is Z, the normal faces -Y.
    xz = np.c_[square[:, 0], np.zeros(4), square[:, 1]]
    loops, frame = planar_loops([xz], "Grease Pencil 'Stroke'")
    assert np.allclose(frame[:3, 0], [1, 0, 0]) and np.allclose(frame[:3, 1], [0, 0, 1])
    assert np.allclose(frame[:3, 2], [0, -1, 0])
    assert np.allclose(transform_points(np.c_[loops[0], np.zeros(4)], frame), xz)
    # A tilted plane: the loops keep their shape (area) and map back onto the points.
    tilt = np.array([[1, 0, 0], [0, np.cos(0.7), np.sin(0.7)], [0, -np.sin(0.7), np.cos(0.7)]])
    points = np.c_[square, np.zeros(4)] @ tilt.T + [3, 1, -2]
    loops, frame = planar_loops([points], "curve 'T'")
    x, y = loops[0][:, 0], loops[0][:, 1]
    assert abs(0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))) - 2.0) < 1e-12
    assert np.allclose(transform_points(np.c_[loops[0], np.zeros(4)], frame), points)
    assert np.allclose(np.linalg.det(frame[:3, :3]), 1.0)


def test_planar_loops_refuse_points_off_one_plane_with_the_deviation():
    with pytest.raises(LiveCanvasError, match=r"curve 'A' is not flat: its points are up to 0\.2"):
        planar_loops([[[0, 0, 0], [1, 0, 0.4], [1, 1, 0], [0, 1, 0.4]]], "curve 'A'")


def test_transform_points_applies_translation_and_rotation():
    m = np.array([[0, -1, 0, 5], [1, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], float)
    assert np.allclose(transform_points([[1, 0, 0]], m), [[5, 1, 0]])


def test_orthographic_projection_maps_frame_corners():
    # Orthographic camera looking down -Z with scale 4 (x in [-2, 2]) on a 200 x 100 frame.
    projection = np.diag([0.5, 1.0, -0.1, 1.0])
    projection[2, 3] = -1.0
    view = np.eye(4)
    view[2, 3] = -10.0  # camera at z = 10
    px, depth, front = project_to_pixels([[-2, -1, 0], [2, 1, 0], [0, 0, 0]], np.eye(4), view, projection, 200, 100)
    assert np.allclose(px, [[0, 0], [200, 100], [100, 50]])
    assert np.allclose(depth, 10.0) and front.all()


def test_perspective_projection_flags_points_behind():
    f = 2.0
    projection = np.array([[f, 0, 0, 0], [0, f, 0, 0], [0, 0, -1, -0.2], [0, 0, -1, 0]], float)
    px, depth, front = project_to_pixels([[0, 0, -5], [0, 0, 5]], np.eye(4), np.eye(4), projection, 100, 100)
    assert front.tolist() == [True, False]
    assert np.allclose(px[0], [50, 50]) and depth[0] == pytest.approx(5.0)
    tris = visible_triangles([[0, 0, 0], [0, 0, 1]], front)
    assert tris.shape == (1, 3)


def test_render_size_and_limits():
    assert render_size(1920, 1080, 50) == (960, 540)
    check_render_size(16384, 1)
    with pytest.raises(LiveCanvasError, match="over the 16384 px limit"):
        check_render_size(16385, 10)


def test_draw_order_is_back_to_front_and_deterministic():
    mk = lambda name, off, depth: DrawItem(name, off, depth, np.zeros((0, 2)), np.zeros((0, 3), np.int32))
    items = [mk("near", 0, 1.0), mk("far", 0, 9.0), mk("top", 1, 50.0), mk("b", 0, 5.0), mk("a", 0, 5.0)]
    assert [i.name for i in draw_order(items)] == ["far", "a", "b", "near", "top"]


def test_face_colors_are_premultiplied_and_background_is_paper_or_clear():
    c = face_colors((1.0, 0.5, 0.0, 0.5), 3)
    assert c.dtype == np.float32 and c.shape == (3, 4)
    assert np.allclose(c[0], [0.5, 0.25, 0.0, 0.5])
    assert np.allclose(background(2, 1, (0.9, 0.8, 0.7), False)[0, 0], [0.9, 0.8, 0.7, 1.0])
    assert not background(2, 1, (0.9, 0.8, 0.7), True).any()


def test_grid_mesh_covers_the_image_with_ccw_triangles():
    v, f = grid_mesh(4.0, 2.0, 4, grid_rows_for(4, 400, 200))
    assert v.shape == (15, 2) and f.shape == (16, 3)
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    cross = (b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0]
    assert np.all(cross > 0)
    assert 0.5 * cross.sum() == pytest.approx(8.0)
    with pytest.raises(LiveCanvasError, match="at least 1 column"):
        grid_mesh(1, 1, 0, 1)


def test_mesh_arguments_validation():
    assert mesh_arguments("DENSITY", 50.0, 0, 30, 1) == dict(density=50.0, lloyd_iterations=30, seed=1)
    assert mesh_arguments("BUDGET", 0, 500, 10, 0)["vertex_budget"] == 500
    with pytest.raises(LiveCanvasError, match="vertex budget 0 is too small"):
        mesh_arguments("BUDGET", 0, 0, 30, 0)
    with pytest.raises(LiveCanvasError, match="over the limit"):
        mesh_arguments("BUDGET", 0, 10**9, 30, 0)
    with pytest.raises(LiveCanvasError, match="density must be a positive"):
        mesh_arguments("DENSITY", 0.0, 0, 30, 0)

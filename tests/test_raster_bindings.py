"""The native module's frame-path bindings give the numbers the add-on's numpy code gave before
them, to the bit: a BRUSH frame's stamps (carried_stamps), the paper under the strokes
(composite_over's below), the stamps read in place (draw_stamps), the reference samples
(bilinear_samples) and the UVs they are taken at (frame/references.py uvs_at); and filled faces (composite_faces) give the same bits on any thread count."""
import numpy as np

from livecanvas import native
from livecanvas.core import strokes


def _scene(count=20000, seed=3):
    lc = native.module()
    rect = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 2.0], [0.0, 2.0]])
    mesh = lc.mesh_region([rect], vertex_budget=400, seed=1)
    rest, triangles = mesh["vertices"], mesh["triangles"]
    x, y = rest[:, 0], rest[:, 1]
    pixels = np.stack([100.0 + 130.0 * x - 25.0 * y + 6.0 * x * y, 80.0 + 20.0 * x + 140.0 * y - 3.0 * x * x], axis=1)
    particles = lc.particles("UNIFORM", rest, triangles, count, seed)
    rng = np.random.default_rng(seed)
    keep = rng.permutation(count)[: count // 2]  # a draw order of half of them
    angles = rng.uniform(-3.2, 3.2, len(keep))
    lengths = rng.uniform(0.02, 0.2, len(keep))
    return lc, rest, triangles, pixels, particles, keep, strokes.rest_rectangles(angles, lengths, 0.4 * lengths)


def test_carried_stamps_are_the_particles_mapped_and_the_rectangles_carried_by_numpy():
    lc, rest, triangles, pixels, particles, keep, rectangles = _scene()
    jacobians = lc.triangle_jacobians(rest, pixels, triangles)
    inputs = [particles["triangle"][keep], particles["barycentric"][keep], strokes.columns(*rectangles)]
    for array in inputs:
        array.flags.writeable = False  # as BRUSH keeps them from frame to frame
    centers, axes = lc.carried_stamps(pixels, triangles, jacobians, *inputs)
    expected_centers = lc.map_particles(pixels, triangles, particles, indices=keep)
    # What the add-on computed in numpy before: u = J·(c, s)·length, v = J·(−s, c)·width.
    j = jacobians[particles["triangle"][keep]]
    cl, sl, cw, sw = rectangles
    expected_axes = strokes.columns(j[:, 0] * cl + j[:, 1] * sl, j[:, 2] * cl + j[:, 3] * sl,
                                    j[:, 1] * cw - j[:, 0] * sw, j[:, 3] * cw - j[:, 2] * sw)
    assert centers.tobytes() == expected_centers.tobytes()
    assert axes.tobytes() == expected_axes.tobytes()


def test_carried_stamps_refuses_a_triangle_the_mesh_does_not_have():
    lc, rest, triangles, pixels, particles, keep, rectangles = _scene(count=200)
    jacobians = lc.triangle_jacobians(rest, pixels, triangles)
    triangle = particles["triangle"][keep].copy()
    triangle[3] = len(triangles)
    try:
        lc.carried_stamps(pixels, triangles, jacobians, triangle, particles["barycentric"][keep],
                          strokes.columns(*rectangles))
    except ValueError as error:
        assert f"stamp 3 names triangle {len(triangles)}" in str(error)
    else:
        raise AssertionError("an out-of-range triangle was accepted")


def test_the_paper_below_gives_the_bits_of_copying_it_first_and_is_only_read():
    lc = native.module()
    rng = np.random.default_rng(5)
    paper = np.ones((90, 160, 4), np.float32)
    paper[:, :, :3] = rng.uniform(0.6, 1.0, (90, 160, 3))
    paper.flags.writeable = False  # as frame/paper.py keeps it
    alpha = rng.uniform(0.0, 1.0, (90, 160, 1)).astype(np.float32) * (rng.uniform(size=(90, 160, 1)) > 0.3)
    layer = (rng.uniform(size=(90, 160, 4)).astype(np.float32) * alpha)
    layer[:, :, 3:] = alpha
    paper_before = paper.tobytes()
    copied = paper.copy()
    lc.composite_over(copied, layer, 2)
    out = np.full((90, 160, 4), 7.0, np.float32)
    lc.composite_over(out, layer, 2, below=paper)
    assert out.tobytes() == copied.tobytes()
    assert paper.tobytes() == paper_before
    in_place = paper.copy()  # below may be dst itself: then it is composite_over in place
    lc.composite_over(in_place, layer, 2, below=in_place)
    assert in_place.tobytes() == copied.tobytes()
    for below, message in ((paper[:, :80], "the frame below is 80 by 90"), (out[1:], "the frame below is 160 by 89"),
                           (layer, "src shares pixels")):
        try:
            lc.composite_over(out, layer, 2, below=below)
        except ValueError as error:
            assert message in str(error)
        else:
            raise AssertionError(f"{message}: accepted")
    overlapping = np.zeros((91, 160, 4), np.float32)
    try:
        lc.composite_over(overlapping[1:], layer, 2, below=overlapping[:90])
    except ValueError as error:
        assert "share some pixels" in str(error)
    else:
        raise AssertionError("a frame below overlapping dst was accepted")


def test_stamps_read_in_place_or_converted_draw_the_same_frame():
    lc = native.module()
    rng = np.random.default_rng(7)
    n = 300
    centers = rng.uniform(0, 64, (n, 2))
    axes = np.column_stack([rng.uniform(3, 9, n), rng.uniform(-2, 2, n), rng.uniform(-2, 2, n), rng.uniform(2, 6, n)])
    colors = rng.uniform(0, 0.5, (n, 4)).astype(np.float32)
    index = np.zeros(n, np.int32)
    textures = lc.TextureSet([np.ones((8, 8, 4), np.float32)])
    for array in (centers, axes, colors, index):
        array.flags.writeable = False  # as BRUSH keeps its colours from frame to frame
    in_place = np.zeros((64, 64, 4), np.float32)
    lc.draw_stamps(in_place, centers, axes, colors, index, textures, threads=2)
    converted = np.zeros((64, 64, 4), np.float32)
    # Other layouts and types: converted (Fortran order, float64 colours, int64 indices), or
    # read in place with a row stride (every other group of four columns).
    lc.draw_stamps(converted, np.asfortranarray(centers), np.hstack([axes, axes])[:, :4], colors.astype(np.float64),
                   index.astype(np.int64), textures, threads=2)
    assert in_place.any()
    assert converted.tobytes() == in_place.tobytes()


def test_bilinear_samples_are_the_numpy_samples_to_the_bit_on_any_thread_count():
    from livecanvas.core import references

    lc = native.module()
    rng = np.random.default_rng(11)
    for height, width in ((37, 53), (1, 9), (6, 1), (1, 1), (256, 300), (2, 40000)):  # wider than frames go
        pixels = rng.uniform(-0.5, 4.0, (height, width, 4)).astype(np.float32)
        uv = np.concatenate([
            rng.uniform(-0.3, 1.3, (5000, 2)),                        # inside and past the edges
            (rng.integers(0, 2 * width + 1, (200, 2)) / (2.0 * width)),  # on pixel centres and borders
            [[np.inf, 0.5], [-np.inf, 0.5], [0.5, np.inf], [-1e300, 1e300], [0.0, 1.0], [1.0, 0.0]],
        ])
        want = references.sample_image_bilinear(pixels, uv)
        for threads in (1, 2, 7):
            got = lc.bilinear_samples(pixels, uv, threads=threads)
            assert got.dtype == np.float32 and got.shape == (len(uv), 4)
            assert np.array_equal(got, want), (height, width, threads)


def test_uvs_at_points_are_the_numpy_uvs_to_the_bit():
    from types import SimpleNamespace

    from livecanvas.core import references
    from livecanvas.frame.references import uvs_at

    lc, rest, triangles, pixels, particles, _keep, _rectangles = _scene(count=30000, seed=5)
    rng = np.random.default_rng(5)
    # One loop per triangle corner, as Blender's UV maps have: a seam on every edge, some UVs
    # negative or far past the image, some coordinates -0.0.
    triangle_loops = np.arange(3 * len(triangles), dtype=np.int32).reshape(-1, 3)
    loop_uv = rest[triangles.ravel()] / 4.0 + rng.normal(0.0, 0.01, (triangle_loops.size, 2))
    loop_uv[::7] *= -3.0
    loop_uv[::11] = -0.0
    loop_uv[::13] *= 1e6
    layout = SimpleNamespace(triangle_loops=triangle_loops)
    located = lc.locate_points(rest, triangles, rng.uniform([-0.1, -0.1], [4.1, 2.1], (20000, 2)))
    corners = np.repeat(np.arange(len(triangles), dtype=np.int32), 3)  # points on the corners themselves
    at_corners = (corners, np.tile(np.eye(3), (len(triangles), 1)))
    for triangle, barycentric in ((particles["triangle"], particles["barycentric"]),
                                  (located["triangle"], located["barycentric"]), at_corners):
        want = references.barycentric_uv(loop_uv, triangle_loops, triangle, barycentric)
        got = uvs_at(layout, loop_uv, triangle, barycentric)
        assert got.dtype == np.float64 and got.shape == (len(triangle), 2)
        assert np.array_equal(got, want)  # -0.0 and 0.0 compare equal: their samples are the same
    assert np.array_equal(uvs_at(layout, loop_uv, *at_corners), loop_uv)


def test_bilinear_samples_refuse_what_they_cannot_sample():
    lc = native.module()
    pixels = np.zeros((4, 4, 4), np.float32)
    for uv, message in (([[0.5, np.nan]], "texture coordinate 0 is not a number"),
                        (np.zeros((3, 2)), None)):
        if message is None:
            assert lc.bilinear_samples(pixels, uv).shape == (3, 4)
            continue
        try:
            lc.bilinear_samples(pixels, uv)
        except ValueError as error:
            assert message in str(error)
        else:
            raise AssertionError("a NaN coordinate was sampled")
    for bad, message in ((np.zeros((4, 4, 3), np.float32), "the image must be an array (H, W, 4)"),
                         (np.zeros((0, 4, 4), np.float32), "image size must be in [1, 1048576] per side, got 4 by 0")):
        try:
            lc.bilinear_samples(bad, [[0.5, 0.5]])
        except ValueError as error:
            assert message in str(error), str(error)
        else:
            raise AssertionError("a bad image was sampled")


def test_faces_give_the_same_bits_on_any_thread_count_and_refuse_a_negative_one():
    lc, rest, triangles, pixels, *_ = _scene(count=10)
    colors = np.random.default_rng(5).uniform(0.1, 1.0, (len(triangles), 4)).astype(np.float32)
    colors[:, :3] *= colors[:, 3:]
    frames = []
    for threads in (1, 2, 5, 0):
        frame = np.full((400, 640, 4), 0.25, np.float32)
        lc.composite_faces(frame, pixels, triangles, colors, 4, threads)
        frames.append(frame)
    assert frames[0][200, 300, 3] > 0.3 and (frames[0][0, 0] == 0.25).all()  # the mesh covers the middle only
    assert all(frame.tobytes() == frames[0].tobytes() for frame in frames[1:])
    frame = np.zeros((40, 40, 4), np.float32)
    try:
        lc.composite_faces(frame, pixels, triangles, colors, 4, -1)
    except ValueError as error:
        assert "thread count must be >= 0" in str(error)
    else:
        raise AssertionError("a negative thread count was taken")
    assert not frame.any()

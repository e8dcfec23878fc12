import numpy as np
import pytest

from core.errors import LiveCanvasError
from core.references import (barycentric_uv, blend_by_index, darkness, fit_uv, sample_gradient,
                                        sample_image_bilinear, srgb_to_linear)


def test_bilinear_sampling_hits_pixel_centres_and_interpolates_between():
    pixels = np.zeros((2, 2, 4), np.float32)
    pixels[0, 0] = (1, 0, 0, 1)  # bottom-left red
    pixels[0, 1] = (0, 1, 0, 1)  # bottom-right green
    pixels[1, :] = (0, 0, 1, 1)  # top row blue
    s = sample_image_bilinear(pixels, [[0.25, 0.25], [0.75, 0.25], [0.5, 0.25], [0.25, 0.75], [-3, -3]])
    assert np.allclose(s[0], (1, 0, 0, 1)) and np.allclose(s[1], (0, 1, 0, 1))
    assert np.allclose(s[2], (0.5, 0.5, 0, 1))  # half-way between the two bottom centres
    assert np.allclose(s[3], (0, 0, 1, 1))
    assert np.allclose(s[4], (1, 0, 0, 1))  # outside clamps to the edge


def test_srgb_decoding_matches_the_standard():
    assert np.allclose(srgb_to_linear([0.0, 0.5, 1.0]), [0.0, 0.21404, 1.0], atol=1e-4)


def test_gradients_run_from_start_to_end():
    uv = [[0, 0], [0.5, 0], [1, 0], [2, 0]]
    lin = sample_gradient("LINEAR", uv, (0, 0, 0, 1), (1, 1, 1, 1), (0, 0), (1, 0))
    assert np.allclose(lin[:, 0], [0, 0.5, 1, 1])
    rad = sample_gradient("RADIAL", [[0.5, 0.5], [0.5, 0.75], [0.5, 1.5]], (1, 0, 0, 1), (0, 0, 1, 1), (0.5, 0.5), (0.5, 1.0))
    assert np.allclose(rad[:, 0], [1, 0.5, 0])
    with pytest.raises(LiveCanvasError, match="different places"):
        sample_gradient("LINEAR", uv, (0, 0, 0, 1), (1, 1, 1, 1), (1, 1), (1, 1))


def test_fractional_index_blends_neighbours_and_clamps():
    a, b, c = (np.full((3, 4), v, np.float32) for v in (0.0, 1.0, 3.0))
    assert np.allclose(blend_by_index([a, b, c], 0.25), 0.25)
    assert np.allclose(blend_by_index([a, b, c], 1.5), 2.0)
    assert blend_by_index([a, b, c], 1.0) is b
    assert blend_by_index([a, b, c], 7.0) is c and blend_by_index([a, b, c], -1) is a


def test_darkness_of_black_white_and_empty():
    assert np.allclose(darkness([[0, 0, 0, 1], [1, 1, 1, 1], [0, 0, 0, 0]]), [1, 0, 0])


def test_alignment_options_keep_or_ignore_aspect():
    corners = [[0, 0], [4, 2]]  # a box twice as wide as high, on a square image
    assert np.allclose(fit_uv(corners, (0, 0), (4, 2), "STRETCH"), [[0, 0], [1, 1]])
    assert np.allclose(fit_uv(corners, (0, 0), (4, 2), "FIT"), [[0, 0.25], [1, 0.75]])
    assert np.allclose(fit_uv(corners, (0, 0), (4, 2), "FILL"), [[-0.5, 0], [1.5, 1]])
    with pytest.raises(LiveCanvasError):
        fit_uv(corners, (0, 0), (4, 0), "FIT")


def test_particle_uvs_interpolate_their_triangle_corners():
    loop_uv = np.array([[0, 0], [1, 0], [0, 1]], float)
    uv = barycentric_uv(loop_uv, np.array([[0, 1, 2]]), np.array([0, 0]), np.array([[1, 0, 0], [0.2, 0.3, 0.5]]))
    assert np.allclose(uv, [[0, 0], [0.3, 0.5]])


def test_srgb_decoding_of_bytes_is_the_same_bits_wherever_the_array_lies():
    # Found by the bad-input sweep: a reference decoded before and after an undo differed by one
    # unit in the last place (numpy's vectorised power depends on its temporaries' addresses).
    codes = np.arange(256, dtype=np.float32) / np.float32(255.0)
    expected = srgb_to_linear(codes)
    for offset in range(1, 16):
        buffer = np.zeros(256 + 16, np.float32)
        shifted = buffer[offset:offset + 256]
        shifted[:] = codes
        assert srgb_to_linear(shifted).tobytes() == expected.tobytes()
    assert srgb_to_linear(np.float32(213) / np.float32(255)) == np.float32(((213 / 255 + 0.055) / 1.055) ** 2.4)

"""The native smooth_strokes (what PAINTERLY and CONTOUR draw each frame) against the numpy
reference in core/strokes.py: the same curves, bit for bit at 2 samples per segment (the
styles' choice), to rounding at others; and clear errors for bad input."""
import numpy as np
import pytest

from livecanvas import native
from livecanvas.core import strokes


def random_strokes(seed, count=400):
    rng = np.random.default_rng(seed)
    lengths = rng.integers(0, 9, count)  # empty strokes and single points included
    first = np.concatenate([[0], np.cumsum(lengths)]).astype(np.int32)
    points = rng.normal(size=(first[-1], 2)) * 50.0
    widths = rng.uniform(0.1, 30.0, first[-1])
    return points, widths, first


@pytest.mark.parametrize("samples", [1, 2, 3, 5])
def test_native_curves_are_the_numpy_curves(samples):
    points, widths, first = random_strokes(samples)
    ours = native.module().smooth_strokes(points, widths, first, samples)
    reference = strokes.smooth_strokes(points, widths, first, samples)
    assert np.array_equal(ours[2], reference[2])
    if samples <= 2:  # t in {0, 1/2}: every power exact, so the same bits
        assert np.array_equal(ours[0], reference[0]) and np.array_equal(ours[1], reference[1])
    else:
        assert np.allclose(ours[0], reference[0], rtol=0, atol=1e-12)
        assert np.allclose(ours[1], reference[1], rtol=0, atol=1e-12)
    # The curves pass through their control points.
    n = np.diff(first)
    for s in np.flatnonzero(n > 0)[:50]:
        at = ours[2][s] + np.arange(n[s]) * samples
        assert np.array_equal(ours[0][at], points[first[s]:first[s + 1]])


def test_bad_input_is_refused_with_a_reason():
    lc = native.module()
    points, widths, first = random_strokes(1, count=5)
    with pytest.raises(ValueError, match="samples_per_segment"):
        lc.smooth_strokes(points, widths, first, 0)
    with pytest.raises(ValueError, match="widths for"):
        lc.smooth_strokes(points, widths[:-1], first, 2)
    with pytest.raises(ValueError, match="offsets"):
        lc.smooth_strokes(points, widths, np.append(first, first[-1] + 1).astype(np.int32), 2)
    bad = points.copy()
    bad[0, 0] = np.nan
    with pytest.raises(ValueError, match="finite"):
        lc.smooth_strokes(bad, widths, first, 2)


def test_offsets_are_taken_from_any_integer_array_or_sequence_and_nothing_else():
    # `first` of smooth_strokes and draw_strokes: int32 and int64 arrays (copied in one pass)
    # and plain lists give the same result; floats, 2-D arrays and values beyond int are refused.
    lc = native.module()
    points, widths, first = random_strokes(2, count=50)
    expected = lc.smooth_strokes(points, widths, first, 2)
    frame = np.zeros((64, 64, 4), np.float32)
    colors = np.tile(np.float32([0.5, 0.2, 0.1, 0.5]), (len(first) - 1, 1))
    lc.draw_strokes(frame, points * 0.2 + 32, widths * 0.1, first, colors)
    for same in (first.astype(np.int64), first.tolist()):
        got = lc.smooth_strokes(points, widths, same, 2)
        assert all(np.array_equal(a, b) for a, b in zip(got, expected))
        other = np.zeros_like(frame)
        lc.draw_strokes(other, points * 0.2 + 32, widths * 0.1, same, colors)
        assert np.array_equal(other, frame) and frame.any()
    with pytest.raises(TypeError, match="first must hold integers"):
        lc.smooth_strokes(points, widths, first.astype(np.float64), 2)
    with pytest.raises(TypeError, match="first must be a sequence of integers"):
        lc.draw_strokes(frame, points, widths, ["0", 1], colors)
    with pytest.raises(ValueError, match="first must be 1-D"):
        lc.draw_strokes(frame, points, widths, first[None, :], colors)
    with pytest.raises(ValueError, match=r"first\[1\] = 4294967296 is out of range"):
        lc.smooth_strokes(points, widths, np.array([0, 2**32], np.int64), 2)


def test_the_same_curves_on_any_thread_count_and_from_any_layout():
    # Strokes are smoothed in runs of 512 on the threads: 3000 strokes make several runs.
    # Arrays that cannot be read in place (strided, float32) are copied first: the same curves.
    lc = native.module()
    points, widths, first = random_strokes(7, count=3000)
    expected = lc.smooth_strokes(points, widths, first, 2, threads=1)
    assert len(expected[1]) > 10000
    for threads in (2, 3, 7, 0):
        got = lc.smooth_strokes(points, widths, first, 2, threads=threads)
        assert all(np.array_equal(a, b) for a, b in zip(got, expected)), threads
    wide = np.zeros((len(points), 3))
    wide[:, :2] = points
    for same in (wide[:, :2], np.asfortranarray(points)):
        got = lc.smooth_strokes(same, widths[::1], first, 2)
        assert all(np.array_equal(a, b) for a, b in zip(got, expected))
    halves = (np.float32(0.5) * np.arange(len(points) * 2, dtype=np.float32)).reshape(-1, 2)
    assert np.array_equal(lc.smooth_strokes(halves, widths, first, 2)[0],
                          lc.smooth_strokes(halves.astype(np.float64), widths, first, 2)[0])
    with pytest.raises(ValueError, match=r"threads must be >= 0 \(0 = all cores\), got -1"):
        lc.smooth_strokes(points, widths, first, 2, threads=-1)

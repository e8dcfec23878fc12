import math

import numpy as np

from core.lasso import close_lasso


def shoelace(loop):
    x, y = loop[:, 0], loop[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def circle_stroke(laps, n=60, start=0.0):
    t = start + 2 * math.pi * laps * np.arange(n) / (n - 1)
    return np.stack([np.cos(t), np.sin(t)], axis=1)


def test_a_stroke_that_stops_short_is_kept_as_drawn():
    stroke = circle_stroke(0.95)
    assert np.array_equal(close_lasso(stroke), stroke)


def test_a_stroke_that_runs_past_its_start_closes_at_the_crossing():
    # A wobbly lap and 10 % more: the sampled end crosses the sampled beginning.
    n = 60
    t = 2 * math.pi * 1.1 * np.arange(n) / (n - 1)
    r = 1.0 + 0.08 * np.sin(3 * t) + 0.04 * np.cos(7 * t)
    stroke = np.stack([1.3 * r * np.cos(t), r * np.sin(t)], axis=1)
    closed = close_lasso(stroke)
    assert len(closed) < len(stroke) - 4
    # One lap's area (the same curve sampled densely), not the overlap counted twice.
    dense = np.linspace(0.0, 2 * math.pi, 4000, endpoint=False)
    rd = 1.0 + 0.08 * np.sin(3 * dense) + 0.04 * np.cos(7 * dense)
    lap = shoelace(np.stack([1.3 * rd * np.cos(dense), rd * np.sin(dense)], axis=1))
    assert abs(shoelace(closed) - lap) < 0.01 * lap
    # The closing edge is short: the loop ends next to where it starts.
    assert np.linalg.norm(closed[0] - closed[-1]) < 0.25


def test_a_figure_eight_is_not_an_overshoot():
    t = 2 * math.pi * np.arange(100) / 99
    eight = np.stack([np.sin(t), np.sin(2 * t) / 2], axis=1)[:-1]
    assert np.array_equal(close_lasso(eight), eight)


def test_a_figure_eight_drawn_from_inside_its_small_lobe_keeps_the_lobe():
    # The small lobe drawn quickly (few points) and the stroke started inside it: its end crosses
    # its beginning at the waist, but what lies beyond that crossing is the lobe, not a sliver.
    big = np.linspace(0.0, math.pi, 100, endpoint=False)
    small = np.linspace(math.pi, 2 * math.pi, 12, endpoint=False)
    t = np.concatenate([small[6:], big, small[:6]])
    s = 1.0 + 0.7 * np.sin(t)
    eight = np.stack([np.sin(t) * s, np.sin(2 * t) / 2 * s], axis=1)
    assert np.array_equal(close_lasso(eight), eight)


def test_short_or_broken_strokes_are_returned_unchanged():
    tiny = np.array([[0, 0], [1, 0], [1, 1]], dtype=float)
    assert np.array_equal(close_lasso(tiny), tiny)
    broken = circle_stroke(1.1)
    broken[3, 0] = np.nan
    assert np.isnan(close_lasso(broken)).any()

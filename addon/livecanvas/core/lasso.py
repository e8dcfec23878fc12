"""Closing a hand-drawn lasso the way the hand meant it.

A lasso stroke rarely ends on its start: it stops short (the closing edge from the last point to
the first bridges the gap) or runs past it. Run past, its end nearly retraces its beginning,
crossing it at shallow angles; filled as drawn, that overlap leaves needles a hair wide between
the two passes. So where the stroke's end crosses its beginning, the lasso closes at that
crossing, and what lies beyond it on either side is dropped.
"""
import numpy as np

# How much of the stroke, at each end, is searched for the crossing: an overshoot is a short
# run past the start, not a second lap.
END_FRACTION = 0.25
# What is cut off beyond the crossing is an overshoot only while it is a sliver next to the lap:
# a figure eight drawn from inside its small lobe also crosses its beginning near its end, but
# what lies beyond that crossing is the lobe.
SLIVER_FRACTION = 0.01


def _area(loop):
    x, y = loop[:, 0], loop[:, 1]
    return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


def _crossings(a0, a1, b0, b1):
    """For segments a (A, 2 endpoints) against segments b (B, 2): the (A, B) mask of proper
    crossings and the parameters t along a of the crossing points."""
    da = (a1 - a0)[:, None, :]
    db = (b1 - b0)[None, :, :]
    offset = b0[None, :, :] - a0[:, None, :]
    denominator = da[..., 0] * db[..., 1] - da[..., 1] * db[..., 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (offset[..., 0] * db[..., 1] - offset[..., 1] * db[..., 0]) / denominator
        u = (offset[..., 0] * da[..., 1] - offset[..., 1] * da[..., 0]) / denominator
    mask = (denominator != 0) & (t > 0) & (t < 1) & (u > 0) & (u < 1)
    return mask, t


def close_lasso(points):
    """(N, 2) stroke points → the closed loop the lasso means: cut at the last crossing of the
    stroke's end with its beginning (see the module's docstring), or the points unchanged when
    the end does not cross the beginning."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    n = len(points)
    if n < 6 or not np.isfinite(points).all():
        return points
    span = max(2, int(np.ceil(END_FRACTION * (n - 1))))
    head = np.arange(0, min(span, n - 1))              # segments i: points i → i + 1
    tail = np.arange(max(n - 1 - span, head[-1] + 2), n - 1)
    if len(tail) == 0:
        return points
    mask, t = _crossings(points[head], points[head + 1], points[tail], points[tail + 1])
    if not mask.any():
        return points
    # The crossing latest in the tail, and on that tail segment the earliest in the head: the
    # loop then keeps all of the lap and none of the overlap.
    j = np.flatnonzero(mask.any(axis=0))[-1]
    i = np.flatnonzero(mask[:, j])[0]
    first, last = head[i], tail[j]
    crossing = points[first] + t[i, j] * (points[first + 1] - points[first])
    lap = np.concatenate([crossing[None, :], points[first + 1:last + 1]])
    beyond = np.concatenate([crossing[None, :], points[last + 1:], points[:first + 1]])
    if _area(beyond) > SLIVER_FRACTION * _area(lap):
        return points
    return lap

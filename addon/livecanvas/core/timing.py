"""Timing curves for key frames (thesis §4.3, fig. 4.6): a cubic Bézier from (0, 0) to (1, 1)
with control points (x1, y1) and (x2, y2), turned into Blender key handles."""
from .errors import LiveCanvasError

# (x1, y1, x2, y2) per preset; the thesis's examples are linear {(0,0),(1,1)},
# ease-out {(0,1),(1,1)} and ease-in-out {(1,0),(0,1)}.
PRESETS = {
    "EASE_IN": (1.0, 0.0, 1.0, 1.0),
    "EASE_OUT": (0.0, 1.0, 1.0, 1.0),
    "EASE_IN_OUT": (1.0, 0.0, 0.0, 1.0),
}


def bezier_handles(t0, v0, t1, v1, x1, y1, x2, y2):
    """Right handle of the first key and left handle of the second, as (time, value) pairs,
    for a segment from (t0, v0) to (t1, v1) following the normalised curve."""
    if not (0.0 <= x1 <= 1.0 and 0.0 <= x2 <= 1.0):
        raise LiveCanvasError("timing curve x1 and x2 must be within [0, 1] so time only moves forward")
    dt, dv = t1 - t0, v1 - v0
    return (t0 + x1 * dt, v0 + y1 * dv), (t0 + x2 * dt, v0 + y2 * dv)


def evaluate(x1, y1, x2, y2, x, iterations=60):
    """The curve's value at normalised time x, solving for the Bézier parameter by bisection
    (as the prototype did)."""
    def coord(a, b, s):
        return 3 * (1 - s) ** 2 * s * a + 3 * (1 - s) * s * s * b + s ** 3
    lo, hi = 0.0, 1.0
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        if coord(x1, x2, mid) < x:
            lo = mid
        else:
            hi = mid
    return coord(y1, y2, 0.5 * (lo + hi))


def held_frame(frame, start, hold):
    """The frame whose drawing frame shows when animating on `hold`s (1: every frame, 2: on
    twos…), counted from the scene's start frame: start, start + hold, start + 2·hold, …"""
    hold = max(1, int(hold))
    return start + ((frame - start) // hold) * hold

"""When the Rendered viewport draws coarse and when in full (Cycles' viewport does the same):
while what it shows keeps changing (a handle dragged, the view orbited, the timeline scrubbed),
each picture is drawn at 1/divisor of the view's width and height and stretched over it; once
nothing has changed for SETTLE_S seconds, the picture is drawn once more at full size.

Pure: the viewport (blender/viewport.py) passes the clock in, so tests drive it with their own.
"""
import math

SETTLE_S = 0.3          # no change for this long: the user has let go, draw in full
TARGET_MS = 40.0        # a coarse picture should take at most this (24 per second and more)
MAX_DIVISOR = 4         # coarser than a quarter of the size shows nothing useful


class PreviewSchedule:
    """One viewport's drawing decisions. plan() says what to draw now; drawn() is told how long
    the drawing took, which sets how coarse the next one during a change is."""

    def __init__(self):
        self.key = None             # what the picture on screen shows
        self.divisor = 1            # of the picture on screen (1: full size)
        self.changed_at = -math.inf
        self.coarse_divisor = 2     # the next coarse picture's
        self.cost_ms = {}           # divisor → what its last picture took
        self.recent = []            # the last two divisors drawn, oldest first

    def plan(self, key, now, coarse_allowed=True):
        """The divisor to draw at now (1: full size), or None when the picture on screen stays.
        A change within SETTLE_S of the previous one is drawn coarse; the first change after a
        pause is drawn in full (a single click or frame step shows the final picture at once).
        coarse_allowed False (the scene's Coarse While Moving off): always in full."""
        if key != self.key:
            moving = now - self.changed_at < SETTLE_S
            self.key, self.changed_at = key, now
            return self.coarse_divisor if (moving and coarse_allowed) else 1
        if self.divisor > 1 and now - self.changed_at >= SETTLE_S:
            return 1
        return None

    def drawn(self, divisor, milliseconds):
        """Records the picture just drawn at divisor and what it cost, and picks the next
        coarse divisor: the smallest (2 to MAX_DIVISOR) predicted to take at most TARGET_MS.
        A picture costs a part that does not shrink with its size (the deformation, the
        strokes' setup) and a part per pixel: fitted to the last two sizes drawn, or taken as
        all per pixel while only one size has been drawn."""
        self.divisor = divisor
        self.cost_ms[divisor] = milliseconds
        self.recent = [d for d in self.recent if d != divisor][-1:] + [divisor]
        if len(self.recent) == 2:
            (d1, d2), (t1, t2) = self.recent, (self.cost_ms[d] for d in self.recent)
            a1, a2 = 1.0 / (d1 * d1), 1.0 / (d2 * d2)  # pixel count, as a fraction of full size
            per_pixel = max(0.0, (t1 - t2) / (a1 - a2))
            fixed = max(0.0, t2 - per_pixel * a2)
        else:
            per_pixel, fixed = milliseconds * divisor * divisor, 0.0
        self.coarse_divisor = next((d for d in range(2, MAX_DIVISOR + 1) if fixed + per_pixel / (d * d) <= TARGET_MS),
                                   MAX_DIVISOR)

    def settling(self, now):
        """Seconds until a coarse picture on screen should be drawn in full (0: now), or None
        when the picture on screen is already full size."""
        if self.divisor == 1:
            return None
        return max(0.0, SETTLE_S - (now - self.changed_at))


def coarse_size(width, height, divisor):
    """The size a picture at divisor is drawn at: at least 1 x 1."""
    return max(1, -(-width // divisor)), max(1, -(-height // divisor))

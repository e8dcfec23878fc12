from core.preview_schedule import MAX_DIVISOR, SETTLE_S, PreviewSchedule, coarse_size


def drive(schedule, events, cost_ms):
    """events: (time, key); each planned picture 'takes' cost_ms(divisor). The divisors drawn."""
    drawn = []
    for now, key in events:
        divisor = schedule.plan(key, now)
        if divisor is not None:
            schedule.drawn(divisor, cost_ms(divisor))
            drawn.append(divisor)
    return drawn


def test_a_single_change_after_a_pause_is_drawn_in_full_at_once():
    s = PreviewSchedule()
    assert s.plan("a", 10.0) == 1
    s.drawn(1, 90.0)
    assert s.plan("a", 10.1) is None          # nothing changed: the texture stays
    assert s.plan("b", 20.0) == 1             # a click, long after: full size
    assert s.settling(20.0) is None


def test_a_drag_draws_coarse_then_in_full_once_it_settles():
    s = PreviewSchedule()
    events = [(0.04 * i, f"pose {i}") for i in range(10)]
    drawn = drive(s, events, lambda d: 96.0 / (d * d))
    assert drawn[0] == 1 and all(d >= 2 for d in drawn[1:]), drawn
    last = events[-1][0]
    assert s.settling(last + 0.1) > 0.0        # still coarse, not settled: wait
    assert s.plan("pose 9", last + 0.1) is None
    assert s.settling(last + SETTLE_S + 1e-6) == 0.0
    assert s.plan("pose 9", last + SETTLE_S + 1e-6) == 1   # the refinement
    s.drawn(1, 96.0)
    assert s.plan("pose 9", last + 1.0) is None and s.settling(last + 1.0) is None


def test_the_coarse_divisor_follows_the_cost_and_stays_within_limits():
    s = PreviewSchedule()
    # Cheap pictures: the coarsest useful step is 2.
    drive(s, [(0.02 * i, i) for i in range(6)], lambda d: 10.0)
    assert s.coarse_divisor == 2
    # Expensive ones (400 ms at full size): as coarse as allowed.
    s = PreviewSchedule()
    drawn = drive(s, [(0.02 * i, i) for i in range(8)], lambda d: 400.0 / (d * d))
    assert drawn[-1] == MAX_DIVISOR and max(drawn) <= MAX_DIVISOR


def test_a_cost_that_does_not_shrink_with_the_size_is_learned():
    # 25 ms whatever the size, plus 60 ms per full-size picture's pixels: at 2 (40 ms) the
    # target is met; the pixel-count model alone (all of 85 ms per pixel) would have said 3.
    s = PreviewSchedule()
    drawn = drive(s, [(0.02 * i, i) for i in range(8)], lambda d: 25.0 + 60.0 / (d * d))
    assert drawn[0] == 1 and drawn[-1] == 2, drawn
    # A fixed part above the target: as coarse as allowed, never finer.
    s = PreviewSchedule()
    drawn = drive(s, [(0.02 * i, i) for i in range(8)], lambda d: 45.0 + 60.0 / (d * d))
    assert drawn[-1] == MAX_DIVISOR, drawn


def test_coarse_can_be_turned_off():
    s = PreviewSchedule()
    assert [s.plan(i, 0.01 * i, coarse_allowed=False) for i in range(4)] == [1, 1, 1, 1]


def test_coarse_sizes_round_up_and_never_vanish():
    assert coarse_size(1280, 720, 2) == (640, 360)
    assert coarse_size(1281, 721, 2) == (641, 361)
    assert coarse_size(3, 1, 4) == (1, 1)

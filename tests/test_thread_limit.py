"""The render's thread count caps the native calls that ask for all cores (planning, sampling),
as a farm pinning `blender -b -t N` expects; the frame is the same bytes on any count."""
import os

import numpy as np
import pytest

from livecanvas import native
from livecanvas.frame import cache, render, snapshot_file

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "snapshots")


def test_a_limit_caps_all_cores_on_this_thread_and_comes_off_after():
    lc = native.module()
    everything = lc.threads_for(0)
    assert everything >= 1 and lc.threads_for(3) == 3
    with lc.ThreadLimit(1):
        assert lc.threads_for(0) == 1
        assert lc.threads_for(5) == 5  # an explicit count is taken as asked
        with lc.ThreadLimit(2):
            assert lc.threads_for(0) == min(everything, 2)
        assert lc.threads_for(0) == 1
    assert lc.threads_for(0) == everything
    with pytest.raises(RuntimeError):
        with lc.ThreadLimit(1):
            raise RuntimeError("the limit comes off on the way out")
    assert lc.threads_for(0) == everything
    with pytest.raises(ValueError, match="thread limit must be >= 1, got 0"):
        lc.ThreadLimit(0)
    with pytest.raises(ValueError, match="thread count must be >= 0"):
        lc.threads_for(-1)


@pytest.mark.parametrize("make", [lambda lc: lc.ThreadLimit(1), lambda lc: lc.CancelFlag()])
def test_a_with_block_object_is_refused_while_open_and_reusable_after(make):
    lc = native.module()
    held = make(lc)
    name = type(held).__name__
    with held:
        with pytest.raises(ValueError, match=f"{name}: already entered"):
            with held:
                pass
    with held:  # closed on the way out, so it opens again
        pass


@pytest.mark.parametrize("threads", [1, 2])
def test_a_render_plans_within_its_thread_count_and_draws_the_same_frame(monkeypatch, threads):
    lc = native.module()
    everything = lc.threads_for(0)
    snapshot = snapshot_file.load(os.path.join(HERE, "painterly.npz"))
    cache.clear_all()
    expected = render.render_pixels(snapshot).copy()
    planned_on = []
    plan = lc.painterly_strokes

    def counting_plan(*args, **kwargs):
        planned_on.append(lc.threads_for(kwargs.get("threads", 0)))
        return plan(*args, **kwargs)

    monkeypatch.setattr(lc, "painterly_strokes", counting_plan)
    snapshot.threads = threads
    cache.clear_all()
    pixels = render.render_pixels(snapshot)
    assert planned_on and set(planned_on) == {min(everything, threads)}
    assert np.array_equal(pixels, expected)
    assert lc.threads_for(0) == everything  # no limit left behind

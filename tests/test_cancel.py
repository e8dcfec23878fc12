"""Esc during a render (frame/cancel.py, native cancel.h): native work stops soon after the
render engine says so, the frame is dropped, and nothing half-made is kept for the next frame."""
import dataclasses
import os
import threading
import time

import numpy as np

from livecanvas.frame import cache, render, snapshot_file

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "snapshots")


def big_painterly():
    """The PAINTERLY fixture drawn at 3840 x 2160 (the projection maps to whatever size)."""
    snapshot = snapshot_file.load(os.path.join(HERE, "painterly.npz"))
    return dataclasses.replace(snapshot, width=3840, height=2160)


def test_a_4k_painterly_frame_stops_inside_the_native_work_and_keeps_nothing_half_made():
    cache.clear_all()
    asked = {"at": None, "between_objects": 0}

    def should_stop():
        if threading.current_thread() is threading.main_thread():
            asked["between_objects"] += 1  # render_layers's own check between objects: go on
            return False
        if asked["at"] is None:
            asked["at"] = time.monotonic()  # the watcher, while native work runs: stop now
        return True

    assert render.render_layers(big_painterly(), should_stop=should_stop) is None
    stopped = time.monotonic()
    assert asked["at"] is not None, "the watcher never asked: the frame was not stopped inside native work"
    print(f"stopped {1000 * (stopped - asked['at']):.0f} ms after the render engine said so")
    # Nothing half-made was kept: the frame drawn now is the frame drawn from scratch.
    after_cancel = render.render_pixels(big_painterly()).copy()
    cache.clear_all()
    fresh = render.render_pixels(big_painterly())
    assert np.array_equal(after_cancel, fresh)


def test_a_render_that_is_never_stopped_is_the_same_frame_as_one_without_a_watcher():
    cache.clear_all()
    watched = render.render_layers(big_painterly(), should_stop=lambda: False)
    plain = render.render_layers(big_painterly())
    assert np.array_equal(watched.layers.strokes, plain.layers.strokes)

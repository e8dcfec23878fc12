"""OpenBLAS is kept to one thread while a frame is drawn, and given its count back after."""
import threading

import numpy as np
import pytest

from livecanvas.frame import blas_threads


def loaded_openblas():
    with open("/proc/self/maps") as maps:
        return any("openblas" in line.lower() for line in maps)


def test_one_thread_inside_and_the_count_back_after():
    np.dot(np.ones((4, 4)), np.ones((4, 4)))  # BLAS loaded
    if not loaded_openblas():
        pytest.skip("this numpy uses another BLAS")
    calls = blas_threads.api()
    assert calls is not None, "OpenBLAS is loaded but its thread count could not be found"
    get, set_ = calls
    set_(2)
    with blas_threads.one_thread():
        assert get() == 1
        with blas_threads.one_thread():  # nested (a frame inside a handler)
            assert get() == 1
        assert get() == 1
    assert get() == 2


def test_overlapping_frames_on_two_threads_restore_the_count_once_both_end():
    if not loaded_openblas() or blas_threads.api() is None:
        pytest.skip("no OpenBLAS here")
    get, set_ = blas_threads.api()
    set_(2)
    inside, leave = threading.Event(), threading.Event()

    def other_frame():
        with blas_threads.one_thread():
            inside.set()
            leave.wait(5)

    worker = threading.Thread(target=other_frame)
    worker.start()
    inside.wait(5)
    with blas_threads.one_thread():
        assert get() == 1
    assert get() == 1  # the other frame is still drawing
    leave.set()
    worker.join()
    assert get() == 2

"""Esc during a render: a watcher thread asks should_stop() (the render engine's test_break)
every few milliseconds while the native library works with the GIL released, and sets the
native CancelFlag the work checks between tiles and planning steps (native cancel.h). The work
then raises the native Cancelled, and the caller drops the frame."""
import threading
from contextlib import contextmanager

from .. import native

POLL_S = 0.02


@contextmanager
def stopping_when(should_stop):
    """Native work inside the block stops (raises native Cancelled) soon after should_stop()
    first returns True."""
    lc = native.module()
    flag = lc.CancelFlag()
    done = threading.Event()

    def watch():
        while not done.wait(POLL_S):
            if should_stop():
                flag.cancel()
                return

    watcher = threading.Thread(target=watch, name="LiveCanvas cancel watcher", daemon=True)
    with flag:
        watcher.start()
        try:
            yield flag
        finally:
            done.set()
            watcher.join()


def cancelled_error():
    """The exception native work raises when stopped."""
    return native.module().Cancelled

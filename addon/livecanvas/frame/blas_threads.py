"""NumPy's OpenBLAS kept to one thread while LiveCanvas works on a frame.

After a multi-threaded call, OpenBLAS's worker threads spin (sched_yield) for a while before
they sleep; on a machine with few cores they take the cores that the native library's own
threads draw on (a coarse Rendered-viewport picture took half as long again on 2 cores:
docs/benchmarks.md). LiveCanvas's numpy work is on small arrays, as fast on one thread. The
count is set back when the last frame in progress ends, so other scripts keep theirs.

Where no OpenBLAS is loaded (another BLAS, or no /proc to find it in) this does nothing.
"""
import contextlib
import ctypes
import threading

_lock = threading.Lock()
_depth = 0
_saved = None
_api = None  # (get, set) once looked up; False when there is none


def _lookup():
    """(get_num_threads, set_num_threads) of the OpenBLAS in this process, or None."""
    try:
        with open("/proc/self/maps") as maps:
            paths = list(dict.fromkeys(line.split()[-1] for line in maps
                                       if "openblas" in line.lower() and "/" in line))
    except OSError:
        return None
    for path in paths:
        try:
            lib = ctypes.CDLL(path)
        except OSError:
            continue
        # Debian's OpenBLAS; NumPy wheels' 64-bit-integer builds, renamed by their packagers.
        for prefix, suffix in (("openblas", ""), ("openblas", "64_"), ("scipy_openblas", "64_"), ("scipy_openblas", "")):
            getter = getattr(lib, f"{prefix}_get_num_threads{suffix}", None)
            setter = getattr(lib, f"{prefix}_set_num_threads{suffix}", None)
            if getter is not None and setter is not None:
                getter.restype, setter.argtypes = ctypes.c_int, [ctypes.c_int]
                return getter, setter
    return None


def api():
    """(get, set) of this process's OpenBLAS thread count, or None."""
    global _api
    if _api is None:
        _api = _lookup() or False
    return _api or None


@contextlib.contextmanager
def one_thread():
    """OpenBLAS on one thread inside; the count from before once no frame is in progress."""
    global _depth, _saved
    calls = api()
    if calls is None:
        yield
        return
    get, set_ = calls
    with _lock:
        if _depth == 0:
            _saved = get()
            if _saved != 1:
                set_(1)
        _depth += 1
    try:
        yield
    finally:
        with _lock:
            _depth -= 1
            if _depth == 0 and _saved not in (None, 1):
                set_(_saved)

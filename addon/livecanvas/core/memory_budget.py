"""How much memory one piece of LiveCanvas work may take, estimated before it starts: a frame
that would not fit is refused with a sentence naming the limit, instead of the process being
killed (or a MemoryError after minutes of work).

The limit is 80 % of the memory the machine has available when the work starts (Linux's
MemAvailable), or what the environment variable LIVECANVAS_MEMORY_LIMIT_GB says (a farm that
runs several renders on one machine gives each its share). Figures per unit of work are
measured (docs/reliability.md): the estimates err on the large side.
"""
import os

from .errors import LiveCanvasError

LIMIT_FRACTION = 0.8
ENVIRONMENT = "LIVECANVAS_MEMORY_LIMIT_GB"
# Measured peaks in Blender 3.4 (the process's growth over a render), rounded up.
BYTES_PER_PIXEL = 96        # a render: the strokes, the paper, the combined frame, Blender's result
BYTES_PER_PARTICLE = 1024   # a particle pass drawn in BRUSH (particles, their mapping, the stamps)


def available_bytes():
    """Bytes the machine can give now without swapping, or None where that cannot be read."""
    try:
        with open("/proc/meminfo") as meminfo:
            for line in meminfo:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return None


def limit_bytes(environ=None, available=None):
    """(limit in bytes or None for none known, where it comes from, as words)."""
    environ = os.environ if environ is None else environ
    value = environ.get(ENVIRONMENT, "").strip()
    if value:
        try:
            gib = float(value)
        except ValueError:
            raise LiveCanvasError(f"{ENVIRONMENT} must be a number of GiB, not '{value}'") from None
        if not gib > 0:
            raise LiveCanvasError(f"{ENVIRONMENT} must be more than 0 GiB, not '{value}'")
        return gib * 2 ** 30, f"{ENVIRONMENT}={value}"
    available = available_bytes() if available is None else available
    if available is None:
        return None, "unknown"
    return LIMIT_FRACTION * available, f"80 % of the {gib_text(available)} this machine has available"


def gib_text(n):
    return f"{n / 2 ** 30:.1f} GiB"


def check(needed, what, fix, environ=None, available=None):
    """LiveCanvasError when `what` (words) would need more than the limit; `fix` says what to do."""
    limit, source = limit_bytes(environ, available)
    if limit is not None and needed > limit:
        raise LiveCanvasError(f"{what} would need about {gib_text(needed)} of memory, more than LiveCanvas may take "
                              f"({gib_text(limit)}: {source}); {fix}")

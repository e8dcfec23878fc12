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
from .mesh_settings import MAX_VERTICES

LIMIT_FRACTION = 0.8
ENVIRONMENT = "LIVECANVAS_MEMORY_LIMIT_GB"
# Measured peaks in Blender 3.4 (the process's growth over a render), rounded up.
BYTES_PER_PIXEL = 96        # a render: the strokes, the paper, the combined frame, Blender's result
BYTES_PER_PARTICLE = 1024   # a particle pass drawn in BRUSH (particles, their mapping, the stamps)
BYTES_PER_MESH_VERTEX = 1024  # meshing (~330 B natively) and Blender's mesh with its two shape keys
BYTES_PER_IMAGE_TEXEL = 48    # an image read for a frame: Blender's float copy, ours, premultiplied + mipmaps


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


def outline_area(loops):
    """Sum of the loops' enclosed areas ((N, 2) arrays): at least the region's area."""
    import numpy as np

    total = 0.0
    for loop in loops:
        p = np.asarray(loop, dtype=np.float64).reshape(-1, 2)
        if len(p) >= 3:
            x, y = p[:, 0], p[:, 1]
            total += abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))) / 2.0
    return total


def check_mesh(loops, arguments, environ=None, available=None):
    """Refuses a meshing whose vertex count (the budget, or density x area) would not fit. Past
    the meshing's vertex limit it leaves the refusal to that limit, whose message is clearer."""
    if "vertex_budget" in arguments:
        vertices = float(arguments["vertex_budget"])
    else:
        vertices = outline_area(loops) * float(arguments["density"])
    if vertices <= MAX_VERTICES:
        check(vertices * BYTES_PER_MESH_VERTEX, f"a mesh of about {vertices:,.0f} vertices",
              "use a lower density or vertex budget", environ, available)


def check_image(width, height, name, environ=None, available=None):
    """Refuses reading an image for a frame when it would not fit."""
    check(width * height * BYTES_PER_IMAGE_TEXEL, f"image '{name}' ({width} x {height} px)",
          "use a smaller copy of it", environ, available)

"""Points in an image's pixels as operator arguments (the type lives in properties.py, where the
scene's morph setup keeps them too)."""
from ..properties import LiveCanvasPixelPoint  # noqa: F401  (re-exported for the operators)


def point_list(collection):
    """[(x, y)] of a collection of LiveCanvasPixelPoint."""
    return [tuple(point.co) for point in collection]

"""Points in an image's pixels as operator arguments (Blender passes a collection as a list of
dicts: points=[{"name": "", "co": (x, y)}, ...])."""
import bpy
from bpy.props import FloatVectorProperty


class LiveCanvasPixelPoint(bpy.types.PropertyGroup):
    co: FloatVectorProperty(name="Position", size=2, description="(x, y) in the image's pixels, origin bottom-left")


def point_list(collection):
    """[(x, y)] of a collection of LiveCanvasPixelPoint."""
    return [tuple(point.co) for point in collection]


register, unregister = bpy.utils.register_classes_factory((LiveCanvasPixelPoint,))

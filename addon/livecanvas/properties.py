"""Settings that affect a render live here, in PropertyGroups on ID data, so they are saved in
the .blend, animatable where it makes sense, and the same on a render farm."""
import bpy
from bpy.props import BoolProperty, EnumProperty, FloatProperty, FloatVectorProperty, IntProperty, PointerProperty


class LiveCanvasObjectSettings(bpy.types.PropertyGroup):
    is_region: BoolProperty(
        name="LiveCanvas Region", default=False,
        description="Render this mesh object with LiveCanvas")
    color: FloatVectorProperty(
        name="Color", subtype="COLOR", size=4, min=0.0, soft_max=1.0, default=(0.8, 0.3, 0.2, 1.0),
        description="Fill colour of the FACES style (linear RGBA) until references exist")
    order_offset: IntProperty(
        name="Order Offset", default=0,
        description="Draw order: higher offsets draw on top, whatever their depth")
    # How the mesh was made, kept so that the region can be re-meshed with the same settings.
    density: FloatProperty(name="Density", default=100.0, min=1e-6, options=set(),
                           description="Vertices per unit area used when the mesh was generated")
    seed: IntProperty(name="Seed", default=0, min=0, options=set(),  # seeds are never animatable
                      description="Random seed used when the mesh was generated")


class LiveCanvasSceneSettings(bpy.types.PropertyGroup):
    paper_color: FloatVectorProperty(
        name="Paper", subtype="COLOR", size=3, min=0.0, soft_max=1.0, default=(0.94, 0.92, 0.87),
        description="Canvas colour behind all strokes (ignored with a transparent film)")
    samples: EnumProperty(
        name="Antialiasing", default="4",
        items=[("1", "1 sample", "No antialiasing"), ("2", "4 samples", "2 x 2 per pixel"),
               ("4", "16 samples", "4 x 4 per pixel"), ("8", "64 samples", "8 x 8 per pixel")],
        description="Coverage samples per pixel for filled faces")


_classes = (LiveCanvasObjectSettings, LiveCanvasSceneSettings)


def register():
    for cls in _classes:
        bpy.utils.register_class(cls)
    bpy.types.Object.livecanvas = PointerProperty(type=LiveCanvasObjectSettings)
    bpy.types.Scene.livecanvas = PointerProperty(type=LiveCanvasSceneSettings)


def unregister():
    del bpy.types.Scene.livecanvas
    del bpy.types.Object.livecanvas
    for cls in reversed(_classes):
        bpy.utils.unregister_class(cls)

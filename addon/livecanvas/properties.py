"""Settings that affect a render live here, in PropertyGroups on ID data, so they are saved in
the .blend, animatable where it makes sense, and the same on a render farm."""
import bpy
from bpy.props import (BoolProperty, CollectionProperty, EnumProperty, FloatProperty, FloatVectorProperty,
                       IntProperty, PointerProperty, StringProperty)


def _touch(self, context):
    """Settings that change the deformer: let the live deformation recompute."""
    from . import deform

    deform.refresh(self.id_data)


class LiveCanvasHandle(bpy.types.PropertyGroup):
    """A control handle: a vertex group moved rigidly by a handle object (thesis control points)."""

    object: PointerProperty(name="Handle Object", type=bpy.types.Object,
                            description="The object (usually an Empty) whose transform moves the group")
    vertex_group: StringProperty(name="Vertex Group", description="Vertices this handle moves")
    rest_matrix: FloatVectorProperty(
        name="Rest Matrix", size=(4, 4), subtype="MATRIX", options=set(),
        description="The handle's matrix relative to the region object when it was bound")


class LiveCanvasFeatureLine(bpy.types.PropertyGroup):
    start: IntProperty(name="From Handle", min=0, update=_touch)
    end: IntProperty(name="To Handle", min=0, default=1, update=_touch)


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
    # Deformation (thesis §3.3): handles move the mesh, the deformer fills in the rest.
    deformer: EnumProperty(
        name="Deformer", default="ARAP", update=_touch,
        items=[("NONE", "None", "The mesh stays at rest"),
               ("ARAP", "As Rigid As Possible", "Igarashi et al. 2005: keeps triangles' shapes; for characters"),
               ("TPS", "Thin-Plate Spline", "A smooth warp through every handle vertex; for morphs"),
               ("FEATURE", "Feature Lines", "Beier–Neely warp along lines between handles; for morphs")],
        description="How the handles deform the mesh")
    handles: CollectionProperty(type=LiveCanvasHandle)
    active_handle: IntProperty(name="Active Handle", default=0, min=0)
    tps_regularization: FloatProperty(
        name="Regularization", default=0.0, min=0.0, soft_max=1.0, update=_touch,
        description="TPS smoothing λ: 0 passes exactly through the handles, larger values relax them")
    feature_a: FloatProperty(name="a", default=0.05, min=1e-6, soft_max=10.0, update=_touch,
                             description="Feature lines: smoothness; larger a lessens the effect of distance")
    feature_b: FloatProperty(name="b", default=2.0, min=0.0, soft_max=4.0, update=_touch,
                             description="Feature lines: how fast a line's influence falls off with distance")
    feature_p: FloatProperty(name="p", default=0.5, min=0.0, soft_max=1.0, update=_touch,
                             description="Feature lines: how much a line's length adds to its weight (0 = all equal)")
    feature_uniform_scale: BoolProperty(
        name="Uniform Scale", default=False, update=_touch,
        description="Feature lines: scale distances from a line when it stretches (one line then gives a similarity)")
    feature_lines: CollectionProperty(type=LiveCanvasFeatureLine,
                                      description="Pairs of handles; empty = consecutive handles, as the prototype did")


class LiveCanvasSceneSettings(bpy.types.PropertyGroup):
    paper_color: FloatVectorProperty(
        name="Paper", subtype="COLOR", size=3, min=0.0, soft_max=1.0, default=(0.94, 0.92, 0.87),
        description="Canvas colour behind all strokes (ignored with a transparent film)")
    samples: EnumProperty(
        name="Antialiasing", default="4",
        items=[("1", "1 sample", "No antialiasing"), ("2", "4 samples", "2 x 2 per pixel"),
               ("4", "16 samples", "4 x 4 per pixel"), ("8", "64 samples", "8 x 8 per pixel")],
        description="Coverage samples per pixel for filled faces")


_classes = (LiveCanvasHandle, LiveCanvasFeatureLine, LiveCanvasObjectSettings, LiveCanvasSceneSettings)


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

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


class LiveCanvasParticlePass(bpy.types.PropertyGroup):
    """One set of particles on the rest mesh (thesis §3.1 item 9): born once, carried by the mesh.
    A painterly look wants several, one per brush size."""

    enabled: BoolProperty(name="Enabled", default=True)
    distribution: EnumProperty(
        name="Distribution", default="UNIFORM",
        items=[("UNIFORM", "Uniform", "Area-weighted random points (thesis Algorithm 3)"),
               ("BLUE_NOISE", "Blue Noise", "Evenly spread: no two particles close together"),
               ("TONE", "Tone", "Denser where the tone reference is darker (overlap accounted for)"),
               ("STIPPLE", "Stipple", "Weighted Voronoi stippling of the tone reference (Secord 2002)")],
        description="How particles are spread over the mesh")
    count: IntProperty(name="Count", default=2000, min=0, soft_max=200000, max=50000000, options=set(),
                       description="Particles in this pass (TONE: before thinning by tone)")
    seed: IntProperty(name="Seed", default=0, min=0, options=set(),
                      description="Random seed: the same seed gives the same particles on every machine")
    coverage: FloatProperty(name="Coverage", default=0.9, min=0.01, max=0.99, options=set(),
                            description="TONE: fraction of the paper the dots cover where the reference is black")
    tone_reference: IntProperty(name="Tone Reference", default=0, min=0, options=set(),
                                description="TONE and STIPPLE: which reference's darkness sets the density")
    stipple_iterations: IntProperty(name="Iterations", default=30, min=0, max=500, options=set(),
                                    description="STIPPLE: Lloyd iterations")
    stipple_resolution: IntProperty(name="Resolution", default=512, min=16, max=4096, options=set(),
                                    description="STIPPLE: pixels along the longer side of the density image")


class LiveCanvasReference(bpy.types.PropertyGroup):
    """A background reference (thesis §3.1 items 10–11): where strokes take their colour."""

    kind: EnumProperty(
        name="Kind", default="IMAGE",
        items=[("IMAGE", "Image", "A Blender image: packed, generated, EXR or on disk"),
               ("COLOR", "Colour", "One solid colour"),
               ("LINEAR", "Linear Gradient", "Colour A at Start to colour B at End"),
               ("RADIAL", "Radial Gradient", "Colour A at Start (the centre) to colour B at the distance of End")])
    image: PointerProperty(name="Image", type=bpy.types.Image)
    color: FloatVectorProperty(name="Colour A", subtype="COLOR", size=4, min=0.0, soft_max=1.0,
                               default=(0.8, 0.3, 0.2, 1.0))
    color_b: FloatVectorProperty(name="Colour B", subtype="COLOR", size=4, min=0.0, soft_max=1.0,
                                 default=(0.1, 0.1, 0.4, 1.0))
    gradient_start: FloatVectorProperty(name="Start", size=2, default=(0.0, 0.5),
                                        description="Gradient start in the reference's UV space")
    gradient_end: FloatVectorProperty(name="End", size=2, default=(1.0, 0.5),
                                      description="Gradient end in the reference's UV space")
    uv_map: StringProperty(name="UV Map", description="The UV map that places this reference on the mesh")
    projection: EnumProperty(
        name="Projection", default="BOUNDS",
        items=[("BOUNDS", "Object Bounds", "The mesh's bounding box onto the image"),
               ("CAMERA", "Camera Frame", "The image fills the scene camera's frame")],
        description="How the UV map is projected")
    alignment: EnumProperty(
        name="Alignment", default="FIT",
        items=[("STRETCH", "Stretch", "Bounds fill the image, aspect ignored"),
               ("FIT", "Fit", "Bounds inside the image, centred, aspect kept"),
               ("FILL", "Fill", "Bounds cover the image, centred, aspect kept")])


class LiveCanvasObjectSettings(bpy.types.PropertyGroup):
    is_region: BoolProperty(
        name="LiveCanvas Region", default=False,
        description="Render this mesh object with LiveCanvas")
    color: FloatVectorProperty(
        name="Color", subtype="COLOR", size=4, min=0.0, soft_max=1.0, default=(0.8, 0.3, 0.2, 1.0),
        description="Fill colour of the FACES style (linear RGBA) until references exist")
    style: EnumProperty(
        name="Style", default="FACES",
        items=[("FACES", "Faces", "Flat-filled triangles"),
               ("DOTS", "Dots", "A dot per particle, sized and coloured by the references"),
               ("MESH", "Mesh", "The deformed wireframe, for checking")],
        description="How the object is drawn")
    dot_size: FloatProperty(name="Dot Size", default=0.02, min=0.0, soft_max=1.0, unit="LENGTH",
                            description="DOTS: dot radius in the object's rest units (it scales with the mesh)")
    dot_size_jitter: FloatProperty(name="Size Jitter", default=0.3, min=0.0, max=1.0, subtype="FACTOR",
                                   description="DOTS: each dot's own random size variation")
    dot_size_by_tone: BoolProperty(name="Size by Tone", default=False,
                                   description="DOTS: darker reference, bigger dot (halftone-like)")
    color_jitter: FloatProperty(name="Colour Jitter", default=0.0, min=0.0, max=1.0, subtype="FACTOR",
                                description="Each particle's own random brightness variation")
    line_width: FloatProperty(name="Line Width", default=1.0, min=0.0, soft_max=10.0,
                              description="MESH: wire width in pixels")
    particle_passes: CollectionProperty(type=LiveCanvasParticlePass)
    active_pass: IntProperty(name="Active Pass", default=0, min=0)
    references: CollectionProperty(type=LiveCanvasReference)
    active_reference: IntProperty(name="Active Reference", default=0, min=0)
    reference_index: FloatProperty(
        name="Reference", default=0.0, min=0.0, soft_max=8.0,
        description="Which reference colours the strokes; between two whole values the neighbours blend "
                    "(key it to morph colours between key frames)")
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
    strict_references: BoolProperty(
        name="Strict References", default=False,
        description="A missing or unreadable reference image stops the render instead of showing a placeholder")


class LiveCanvasViewLayerSettings(bpy.types.PropertyGroup):
    use_pass_coverage: BoolProperty(
        name="Stroke Coverage", default=False,
        description="A pass with the strokes' alpha alone, without the paper, for compositing")


_classes = (LiveCanvasHandle, LiveCanvasFeatureLine, LiveCanvasParticlePass, LiveCanvasReference,
            LiveCanvasObjectSettings, LiveCanvasSceneSettings, LiveCanvasViewLayerSettings)


def register():
    for cls in _classes:
        bpy.utils.register_class(cls)
    bpy.types.Object.livecanvas = PointerProperty(type=LiveCanvasObjectSettings)
    bpy.types.Scene.livecanvas = PointerProperty(type=LiveCanvasSceneSettings)
    bpy.types.ViewLayer.livecanvas = PointerProperty(type=LiveCanvasViewLayerSettings)


def unregister():
    del bpy.types.ViewLayer.livecanvas
    del bpy.types.Scene.livecanvas
    del bpy.types.Object.livecanvas
    for cls in reversed(_classes):
        bpy.utils.unregister_class(cls)

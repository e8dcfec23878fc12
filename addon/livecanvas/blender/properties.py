"""Settings that affect a render live here, in PropertyGroups on ID data, so they are saved in
the .blend, animatable where it makes sense, and the same on a render farm."""
import bpy
from bpy.props import (BoolProperty, CollectionProperty, EnumProperty, FloatProperty, FloatVectorProperty,
                       IntProperty, PointerProperty, StringProperty)

from . import live_deform


def _touch(self, context):
    """Settings that change the deformer: let the live deformation recompute."""
    live_deform.refresh(self.id_data)


_OUTLINE_TYPES = {"CURVE", "MESH", "GPENCIL", "GREASEPENCIL"}


def _is_outline(self, obj):
    """What a region can be re-meshed from: a curve, Grease Pencil or mesh, not the region itself."""
    return obj.type in _OUTLINE_TYPES and obj != self.id_data


def _source_changed(self, context):
    """A source picked by hand: all its strokes, in the plane where the region now is (its local
    space through the world into the source's)."""
    if self.source is None:
        return
    self.source_layer, self.source_stroke = "", -1
    to_source = self.source.matrix_world.inverted() @ self.id_data.matrix_world
    self.source_frame = [value for row in to_source for value in row]


def _redraw_views(_self, context):
    """Settings drawn by the 3D View overlay (onion skins): redraw it now."""
    for area in getattr(context.screen, "areas", ()):
        if area.type == "VIEW_3D":
            area.tag_redraw()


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
    """A background reference (thesis §3.1 items 10–11): where strokes take their color."""

    kind: EnumProperty(
        name="Kind", default="IMAGE",
        items=[("IMAGE", "Image", "A Blender image: packed, generated, EXR or on disk"),
               ("COLOR", "Color", "One solid color"),
               ("LINEAR", "Linear Gradient", "Color A at Start to color B at End"),
               ("RADIAL", "Radial Gradient", "Color A at Start (the centre) to color B at the distance of End")])
    image: PointerProperty(name="Image", type=bpy.types.Image)
    color: FloatVectorProperty(name="Color A", subtype="COLOR", size=4, min=0.0, soft_max=1.0,
                               default=(0.8, 0.3, 0.2, 1.0))
    color_b: FloatVectorProperty(name="Color B", subtype="COLOR", size=4, min=0.0, soft_max=1.0,
                                 default=(0.1, 0.1, 0.4, 1.0))
    gradient_start: FloatVectorProperty(name="Start", size=2, default=(0.0, 0.5),
                                        description="Gradient start in the reference's UV space")
    gradient_end: FloatVectorProperty(name="End", size=2, default=(1.0, 0.5),
                                      description="Gradient end in the reference's UV space")
    uv_map: StringProperty(name="UV Map", description="The UV map that places this reference on the mesh")
    projection: EnumProperty(
        name="Projection", default="BOUNDS",
        items=[("BOUNDS", "Object Bounds", "The mesh's bounding box onto the image"),
               ("CAMERA", "Camera Frame", "The image fills the scene camera's frame"),
               ("SHARED", "Shared Bounds", "One box around several regions (in world space) onto the image, "
                "so that one picture spans a character made of parts")],
        description="How the UV map is projected")
    shared_bounds: FloatVectorProperty(
        name="Shared Bounds", size=4, default=(0.0, 0.0, 1.0, 1.0),
        description="Shared Bounds projection: the world-space box (x min, y min, x max, y max) placed on the image")
    alignment: EnumProperty(
        name="Alignment", default="FIT",
        items=[("STRETCH", "Stretch", "Bounds fill the image, aspect ignored"),
               ("FIT", "Fit", "Bounds inside the image, centred, aspect kept"),
               ("FILL", "Fill", "Bounds cover the image, centred, aspect kept")])


_SHIPPED_BRUSHES = [("ROUND", "Round", "A soft round brush"), ("FLAT", "Flat", "A flat bristle brush"),
                    ("SPLATTER", "Splatter", "A dry, broken brush"), ("IMAGE", "Image", "Any Blender image")]


class LiveCanvasStrokeSettings(bpy.types.PropertyGroup):
    """Parameters of the stroke styles (docs/styles.md). Sizes are in the object's rest units
    unless they say px, so strokes scale with the drawing; all are animatable except seeds."""

    # Shared.
    boil: IntProperty(name="Boil", default=0, min=0, soft_max=12, options=set(),
                      description="Re-seed every N frames for deliberate line boil (0 = never: strokes stay put)")
    opacity: FloatProperty(name="Opacity", default=1.0, min=0.0, max=1.0, subtype="FACTOR")
    angle: FloatProperty(name="Angle", default=0.7854, subtype="ANGLE",
                         description="Stroke direction in rest space (SKETCHY, BRUSH)")
    follow_reference: BoolProperty(
        name="Follow Reference", default=False,
        description="Orient strokes along the reference's edges (across its gradient) instead of the fixed angle")
    angle_jitter: FloatProperty(name="Angle Jitter", default=0.2618, min=0.0, max=3.1416, subtype="ANGLE",
                                description="Each stroke's own random turn, up to ± this")
    use_reference_color: BoolProperty(name="Reference Color", default=True,
                                      description="Color strokes from the references (else the pencil color)")
    pencil_color: FloatVectorProperty(name="Pencil", subtype="COLOR", size=4, min=0.0, soft_max=1.0,
                                      default=(0.12, 0.11, 0.13, 1.0))
    # SKETCHY.
    length: FloatProperty(name="Length", default=0.15, min=0.0, soft_max=2.0,
                          description="SKETCHY: line length (rest units)")
    width: FloatProperty(name="Width", default=0.012, min=0.0, soft_max=0.2,
                         description="SKETCHY, CONTOUR: line width (rest units)")
    taper: FloatProperty(name="Taper", default=0.7, min=0.0, max=1.0, subtype="FACTOR",
                         description="SKETCHY, CONTOUR: how much thinner line ends are than their middle")
    # BRUSH, SAND.
    brush: EnumProperty(name="Brush", default="ROUND", items=_SHIPPED_BRUSHES)
    brush_image: PointerProperty(name="Brush Image", type=bpy.types.Image,
                                 description="BRUSH with Image: the texture to stamp (alpha = paint)")
    size: FloatProperty(name="Size", default=0.08, min=0.0, soft_max=1.0,
                        description="BRUSH, SAND: stamp size (rest units)")
    aspect: FloatProperty(name="Aspect", default=2.0, min=0.05, soft_max=8.0,
                          description="BRUSH: stamp length over width")
    size_jitter: FloatProperty(name="Size Jitter", default=0.3, min=0.0, max=1.0, subtype="FACTOR")
    color_jitter: FloatProperty(name="Color Jitter", default=0.1, min=0.0, max=1.0, subtype="FACTOR")
    # HALFTONE, SAND, STIPPLE.
    threshold: FloatProperty(name="Threshold", default=0.1, min=0.0, max=1.0, subtype="FACTOR",
                             description="HALFTONE: darkness below which no dot; SAND: dark/light sand split")
    dot_size: FloatProperty(name="Dot Size", default=0.03, min=0.0, soft_max=0.5,
                            description="HALFTONE, STIPPLE: radius of a full-darkness dot (rest units)")
    # MOSAIC.
    tile_size: FloatProperty(name="Tile Size", default=0.12, min=1e-4, soft_max=1.0,
                             description="MOSAIC: tile side (rest units)")
    grout: FloatProperty(name="Grout", default=0.15, min=0.0, max=0.9, subtype="FACTOR",
                         description="MOSAIC: grout width as a fraction of the tile")
    grout_color: FloatVectorProperty(name="Grout Color", subtype="COLOR", size=4, min=0.0, soft_max=1.0,
                                     default=(0.85, 0.84, 0.80, 1.0))
    mosaic_iterations: IntProperty(name="Iterations", default=20, min=0, max=200, options=set())
    edge_threshold: FloatProperty(name="Edge Threshold", default=0.1, min=0.0, soft_max=1.0, options=set(),
                                  description="MOSAIC, FOLLOW: luminance gradient that counts as an edge")
    # PAINTERLY (Hertzmann 1998).
    brush_radii: FloatVectorProperty(name="Brush Radii", size=3, default=(0.12, 0.06, 0.03), min=0.0, options=set(),
                                     description="PAINTERLY: R1 > R2 > R3 in rest units (0 = unused)")
    error_threshold: FloatProperty(name="Error Threshold", default=0.08, min=0.0, soft_max=1.0, options=set(),
                                   description="PAINTERLY: mean color error T that starts a stroke")
    blur_factor: FloatProperty(name="Blur Factor", default=1.0, min=0.0, soft_max=4.0, options=set())
    grid_factor: FloatProperty(name="Grid Factor", default=1.0, min=0.1, soft_max=4.0, options=set())
    min_length: IntProperty(name="Min Length", default=4, min=1, max=64, options=set())
    max_length: IntProperty(name="Max Length", default=16, min=1, max=256, options=set())
    curvature_filter: FloatProperty(name="Curvature Filter", default=1.0, min=0.0, max=1.0, options=set())
    plan_resolution: IntProperty(name="Plan Resolution", default=512, min=32, max=4096, options=set(),
                                 description="PAINTERLY, MOSAIC: pixels along the longer side of the planning image")
    stroke_seed: IntProperty(name="Seed", default=0, min=0, options=set(),
                             description="PAINTERLY, MOSAIC, CONTOUR: random seed of the planned strokes")
    # CONTOUR.
    contour_passes: IntProperty(name="Passes", default=2, min=1, max=8,
                                description="CONTOUR: overlapping sketchy lines per outline")
    wobble: FloatProperty(name="Wobble", default=0.01, min=0.0, soft_max=0.2,
                          description="CONTOUR: how far each line strays from the outline (rest units)")


class LiveCanvasObjectSettings(bpy.types.PropertyGroup):
    is_region: BoolProperty(
        name="LiveCanvas Region", default=False,
        description="Render this mesh object with LiveCanvas")
    use_onion_skin: BoolProperty(
        name="Onion Skin", default=True, options=set(), update=_redraw_views,
        description="Show this region's ghosts when onion skinning is on (Scene > LiveCanvas Onion Skinning)")
    color: FloatVectorProperty(
        name="Color", subtype="COLOR", size=4, min=0.0, soft_max=1.0, default=(0.8, 0.3, 0.2, 1.0),
        description="Fill color of the FACES style (linear RGBA) until references exist")
    style: EnumProperty(
        name="Style", default="FACES",
        items=[("FACES", "Faces", "Flat-filled triangles"),
               ("DOTS", "Dots", "A dot per particle, sized and colored by the references"),
               ("MESH", "Mesh", "The deformed wireframe, for checking"),
               ("SKETCHY", "Sketchy", "A pencil line at each particle"),
               ("BRUSH", "Brush", "A textured brush stamp at each particle"),
               ("MOSAIC", "Mosaic", "Square tiles along the reference's edges (Hausner 2001)"),
               ("HALFTONE", "Halftone", "Dots sized by tone"),
               ("SAND", "Sand", "Dark and light sand grains"),
               ("PAINTERLY", "Painterly", "Curved brush strokes of several sizes (Hertzmann 1998)"),
               ("STIPPLE", "Stipple", "Weighted Voronoi stipples sized by tone"),
               ("CONTOUR", "Contour", "Sketchy outlines along the region's boundary")],
        description="How the object is drawn")
    dot_size: FloatProperty(name="Dot Size", default=0.02, min=0.0, soft_max=1.0, unit="LENGTH",
                            description="DOTS: dot radius in the object's rest units (it scales with the mesh)")
    dot_size_jitter: FloatProperty(name="Size Jitter", default=0.3, min=0.0, max=1.0, subtype="FACTOR",
                                   description="DOTS: each dot's own random size variation")
    dot_size_by_tone: BoolProperty(name="Size by Tone", default=False,
                                   description="DOTS: darker reference, bigger dot (halftone-like)")
    color_jitter: FloatProperty(name="Dot Color Jitter", default=0.0, min=0.0, max=1.0, subtype="FACTOR",
                                description="DOTS: each dot's own random brightness variation")
    line_width: FloatProperty(name="Line Width", default=1.0, min=0.0, soft_max=10.0,
                              description="MESH: wire width in pixels")
    stroke: PointerProperty(type=LiveCanvasStrokeSettings)
    particle_passes: CollectionProperty(type=LiveCanvasParticlePass)
    active_pass: IntProperty(name="Active Pass", default=0, min=0)
    references: CollectionProperty(type=LiveCanvasReference)
    active_reference: IntProperty(name="Active Reference", default=0, min=0)
    reference_index: FloatProperty(
        name="Reference", default=0.0, min=0.0, soft_max=8.0,
        description="Which reference colors the strokes; between two whole values the neighbours blend "
                    "(key it to morph colors between key frames)")
    hold: IntProperty(
        name="Hold", default=1, min=1, max=24, options=set(),
        description=("Animate on ones, twos, threes…: the deformation, the strokes' motion and boil change only "
                     "every Hold frames, counted from the scene's start frame, as in limited animation"))
    show_mesh_overlay: BoolProperty(
        name="Mesh Overlay", default=False,
        description="Draw the deformed mesh and the handles' vertices over the style, in renders too "
                    "(as the thesis shows a region's mesh and control points)")
    hide_behind: BoolProperty(
        name="Hide Behind", default=False,
        description="What is drawn before this region does not show through its strokes, as if it were cut out of "
                    "paper: for overlapping parts of a character in see-through styles (Sand, Sketchy, Stipple)")
    order_offset: IntProperty(
        name="Order Offset", default=0,
        description="Draw order: higher offsets draw on top, whatever their depth")
    # How the mesh was made, kept so that the region can be re-meshed with the same settings.
    density: FloatProperty(name="Density", default=100.0, min=1e-6, options=set(),
                           description="Vertices per unit area used when the mesh was generated")
    seed: IntProperty(name="Seed", default=0, min=0, options=set(),  # seeds are never animatable
                      description="Random seed used when the mesh was generated")
    mesh_method: StringProperty(name="Method", default="DENSITY", options=set(),
                                description="DENSITY or BUDGET: how the vertex count was chosen")
    mesh_vertex_budget: IntProperty(name="Vertex Budget", default=1000, min=0, options=set(),
                                    description="Vertices asked for, when the method was BUDGET")
    mesh_lloyd_iterations: IntProperty(name="Lloyd Iterations", default=30, min=0, options=set(),
                                       description="Relaxation steps used when the mesh was generated")
    mesh_boundary: StringProperty(name="Boundary", default="EXACT", options=set(),
                                  description="EXACT or UNIFORM: how the outline was resampled")
    mesh_fill_crossings: BoolProperty(name="Fill Crossings", default=True, options=set(),
                                      description="Whether a crossing outline was filled (else refused)")
    # The outline the region was meshed from, so Re-mesh from Source can read it again.
    source: PointerProperty(
        name="Source", type=bpy.types.Object, options=set(), poll=_is_outline, update=_source_changed,
        description="The curve, Grease Pencil or mesh outline this region was meshed from; "
                    "Re-mesh from Source reads it again after it was edited")
    source_layer: StringProperty(
        name="Source Layer", options=set(),
        description="Grease Pencil: the layer whose strokes make the region (empty: every visible layer)")
    source_stroke: IntProperty(
        name="Source Stroke", default=-1, min=-1, options=set(),
        description="Grease Pencil: which stroke of that layer, counted from 0 in drawing order (-1: all of them)")
    source_frame: FloatVectorProperty(
        name="Source Frame", size=16, options=set(), default=(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1),
        description="Row by row, the matrix from the region's local space to its source's (the plane it was drawn in)")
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
    fold_free: BoolProperty(
        name="Fold-Free", default=True, update=_touch,
        description="ARAP: where the handles bend the mesh so hard that triangles would turn inside out, "
                    "repair them (slower on those frames; the others are unchanged, bit for bit)")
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


class LiveCanvasOnionSkin(bpy.types.PropertyGroup):
    """Onion skinning of LiveCanvas regions (thesis §4.3), modelled on Grease Pencil's."""

    use: BoolProperty(name="Onion Skinning", default=False, update=_redraw_views,
                      description="Show the regions as they are deformed at neighbouring frames, in the 3D View")
    mode: EnumProperty(
        name="Mode", default="KEYFRAMES", update=_redraw_views,
        items=[("KEYFRAMES", "Keyframes", "Ghosts at the handles' keyframes before and after the current frame"),
               ("FRAMES", "Frames", "Ghosts at frames before and after the current frame, every Step frames"),
               ("SELECTED", "Selected Keyframes", "Ghosts at the handles' selected keyframes")],
        description="Which frames get a ghost")
    before: IntProperty(name="Before", default=1, min=0, max=10, update=_redraw_views,
                        description="Ghosts before the current frame")
    after: IntProperty(name="After", default=1, min=0, max=10, update=_redraw_views,
                       description="Ghosts after the current frame")
    step: IntProperty(name="Step", default=1, min=1, max=100, update=_redraw_views,
                      description="Frames mode: frames between ghosts")
    color_before: FloatVectorProperty(name="Before", subtype="COLOR", size=3, min=0.0, max=1.0,
                                      default=(0.15, 0.35, 1.0), update=_redraw_views,
                                      description="Color of the ghosts before the current frame")
    color_after: FloatVectorProperty(name="After", subtype="COLOR", size=3, min=0.0, max=1.0,
                                     default=(0.1, 0.8, 0.25), update=_redraw_views,
                                     description="Color of the ghosts after the current frame")
    opacity: FloatProperty(name="Opacity", default=0.5, min=0.0, max=1.0, subtype="FACTOR", update=_redraw_views,
                           description="Opacity of the nearest ghosts")
    use_fade: BoolProperty(name="Fade", default=True, update=_redraw_views,
                           description="Ghosts further from the current frame are fainter")
    draw: EnumProperty(
        name="Draw", default="FILL", update=_redraw_views,
        items=[("FILL", "Fill and Outline", "A translucent fill with its outline"),
               ("OUTLINE", "Outline", "The outline only"),
               ("WIRE", "Wire", "The deformed triangles")],
        description="How a ghost is drawn")


class LiveCanvasPixelPoint(bpy.types.PropertyGroup):
    """A point in an image's pixels (operators take a collection of them as a list of dicts:
    points=[{"name": "", "co": (x, y)}, ...])."""
    co: FloatVectorProperty(name="Position", size=2, description="(x, y) in the image's pixels, origin bottom-left")


_MORPH_DEFORMERS = [("TPS", "Thin-Plate Spline", "A smooth warp through every point"),
                    ("FEATURE", "Feature Lines", "Beier–Neely lines between consecutive points"),
                    ("ARAP", "As Rigid As Possible", "Keeps the grid's cells' shapes")]
_MORPH_TIMINGS = [("LINEAR", "Linear", ""), ("EASE_IN", "Ease In", ""), ("EASE_OUT", "Ease Out", ""),
                  ("EASE_IN_OUT", "Ease In-Out", "")]


class LiveCanvasMorphSetup(bpy.types.PropertyGroup):
    """The corresponding points a user picks on two images in the Image Editor (Pick Points),
    and the settings Morph Images is run with."""
    image_a: PointerProperty(name="Image A", type=bpy.types.Image, description="The image the morph starts from")
    image_b: PointerProperty(name="Image B", type=bpy.types.Image, description="The image the morph ends on")
    points_a: CollectionProperty(type=LiveCanvasPixelPoint, description="Points on image A, in pick order")
    points_b: CollectionProperty(type=LiveCanvasPixelPoint, description="Their partners on image B, same order")
    deformer: EnumProperty(name="Deformer", items=_MORPH_DEFORMERS, default="TPS")
    timing: EnumProperty(name="Timing", items=_MORPH_TIMINGS, default="LINEAR")
    frame_start: IntProperty(name="Start", default=1, description="Frame where the drawing is image A")
    frame_end: IntProperty(name="End", default=24, description="Frame where it is image B")
    columns: IntProperty(name="Columns", default=32, min=2, soft_max=256, description="Grid cells across image A")
    size: FloatProperty(name="Size", default=2.0, min=1e-4, description="Length of image A's longer side, in units")


class LiveCanvasSceneSettings(bpy.types.PropertyGroup):
    onion: PointerProperty(type=LiveCanvasOnionSkin)
    morph: PointerProperty(type=LiveCanvasMorphSetup)
    paper_color: FloatVectorProperty(
        name="Paper", subtype="COLOR", size=3, min=0.0, soft_max=1.0, default=(0.94, 0.92, 0.87),
        description="Canvas color behind all strokes (ignored with a transparent film)")
    paper_texture: EnumProperty(
        name="Paper Texture", default="NONE",
        items=[("NONE", "None", "Flat paper"), ("GRAIN", "Grain", "The shipped paper grain"),
               ("IMAGE", "Image", "Any Blender image, tiled")],
        description="A texture multiplied into the paper")
    paper_image: PointerProperty(name="Paper Image", type=bpy.types.Image)
    paper_strength: FloatProperty(name="Strength", default=0.5, min=0.0, max=1.0, subtype="FACTOR")
    paper_scale: FloatProperty(name="Scale", default=1.0, min=0.05, soft_max=8.0,
                               description="Paper texture pixels per render pixel")
    samples: EnumProperty(
        name="Antialiasing", default="4",
        items=[("1", "1 sample", "No antialiasing"), ("2", "4 samples", "2 x 2 per pixel"),
               ("4", "16 samples", "4 x 4 per pixel"), ("8", "64 samples", "8 x 8 per pixel")],
        description="Coverage samples per pixel for filled faces")
    coarse_preview: BoolProperty(
        name="Coarse While Moving", default=True,
        description="While a handle is dragged, the view turned or the timeline scrubbed, the Rendered viewport "
                    "draws at a fraction of its resolution, and in full a moment after it stops")
    strict_references: BoolProperty(
        name="Strict References", default=False,
        description="A missing or unreadable reference image stops the render instead of showing a placeholder")
    saved_with: StringProperty(
        name="Saved With", default="",
        description="The LiveCanvas version that last saved this file (written on save; the preflight compares it)")


class LiveCanvasViewLayerSettings(bpy.types.PropertyGroup):
    use_pass_coverage: BoolProperty(
        name="Stroke Coverage", default=False,
        description="A pass with the strokes' alpha alone, without the paper, for compositing")


_classes = (LiveCanvasHandle, LiveCanvasFeatureLine, LiveCanvasParticlePass, LiveCanvasReference, LiveCanvasStrokeSettings,
            LiveCanvasObjectSettings, LiveCanvasOnionSkin, LiveCanvasPixelPoint, LiveCanvasMorphSetup,
            LiveCanvasSceneSettings, LiveCanvasViewLayerSettings)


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

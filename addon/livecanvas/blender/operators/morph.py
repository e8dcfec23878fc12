"""livecanvas.morph_images: the thesis's morph workflow (§5.1–5.3) in one step.

A grid over image A; a handle at each of A's points; the handles keyed at A's points on
frame_start and at B's on frame_end, eased by a timing preset; references A and B, B placed by
UVs projected from the pose at frame_end; reference_index keyed 0 → 1 over the same frames.
Image B is laid over the same rectangle as A (stretched to it), so B's points are read in it.
"""
import bpy
import numpy as np
from bpy.props import BoolProperty, CollectionProperty, EnumProperty, FloatProperty, IntProperty, StringProperty

from .. import onion_skin
from ...core.errors import LiveCanvasError
from ...core.grid_mesh import grid_mesh, grid_rows_for
from ..compat.fcurves import animated_fcurves
from .handles import new_handle
from .mesh_from_image import add_image_region
from .pixel_points import LiveCanvasPixelPoint, point_list
from .references import write_uv_map
from .timing import set_timing

MORPH_UV = "LiveCanvas Morph Target"

_TIMINGS = [("LINEAR", "Linear", ""), ("EASE_IN", "Ease In", ""), ("EASE_OUT", "Ease Out", ""),
            ("EASE_IN_OUT", "Ease In-Out", "")]
# Fewest corresponding points each deformer can follow.
_MIN_POINTS = {"TPS": 3, "FEATURE": 2, "ARAP": 2}


def _image(name, which):
    image = bpy.data.images.get(name)
    if image is None:
        raise LiveCanvasError(f"no image named '{name}' (image {which})" if name else f"choose image {which}")
    if image.size[0] == 0 or image.size[1] == 0:
        raise LiveCanvasError(f"image {which} '{image.name}' has no pixels (is its file missing?)")
    return image


def check_points(points_a, points_b, size_a, size_b, deformer):
    """LiveCanvasError naming the first problem with the corresponding points."""
    if len(points_a) != len(points_b):
        raise LiveCanvasError(f"image A has {len(points_a)} points and image B {len(points_b)}: "
                              "each point of A needs its partner in B")
    need = _MIN_POINTS[deformer]
    if len(points_a) < need:
        raise LiveCanvasError(f"{deformer} needs at least {need} pairs of points, got {len(points_a)}")
    for which, points, (w, h) in (("A", points_a, size_a), ("B", points_b, size_b)):
        for i, (x, y) in enumerate(points):
            if not (np.isfinite(x) and np.isfinite(y) and 0 <= x <= w and 0 <= y <= h):
                raise LiveCanvasError(f"point {i + 1} of image {which} at ({x:g}, {y:g}) is outside it "
                                      f"(0 … {w} by 0 … {h} pixels)")
    if deformer == "TPS":
        for which, points in (("A", points_a), ("B", points_b)):
            p = np.asarray(points, dtype=np.float64)
            spread = np.linalg.svd(p - p.mean(axis=0), compute_uv=False)
            if spread[-1] <= 1e-6 * max(spread[0], 1e-12):
                raise LiveCanvasError(f"the points of image {which} lie on one line: a thin-plate spline needs "
                                      "three or more points that are not collinear")


class LIVECANVAS_OT_morph_images(bpy.types.Operator):
    """Morph image A into image B: a grid over A, a handle at each of A's points keyed to B's points, and A's and B's colours blended over the same frames"""

    bl_idname = "livecanvas.morph_images"
    bl_label = "Morph Images"
    bl_options = {"REGISTER", "UNDO"}

    image_a: StringProperty(name="Image A", description="The image the morph starts from")
    image_b: StringProperty(name="Image B", description="The image the morph ends on")
    points_a: CollectionProperty(type=LiveCanvasPixelPoint, name="Points A",
                                 description="Features of image A, in its pixels (origin bottom-left)")
    points_b: CollectionProperty(type=LiveCanvasPixelPoint, name="Points B",
                                 description="The same features in image B, in the same order")
    frame_start: IntProperty(name="Start", default=1, description="Frame where the drawing is image A")
    frame_end: IntProperty(name="End", default=24, description="Frame where it is image B")
    deformer: EnumProperty(
        name="Deformer", default="TPS",
        items=[("TPS", "Thin-Plate Spline", "A smooth warp through every point (thesis §5.1, 5.2)"),
               ("FEATURE", "Feature Lines", "Beier–Neely along lines between consecutive points (§5.3)"),
               ("ARAP", "As Rigid As Possible", "Keeps the grid's cells' shapes")])
    timing: EnumProperty(name="Timing", items=_TIMINGS, default="EASE_IN_OUT")
    pin_border: BoolProperty(name="Pin Border", default=True,
                             description="Hold the image's corners and the middles of its sides still, so that the "
                                         "features move inside a fixed frame (off: the points alone move the grid)")
    columns: IntProperty(name="Columns", default=32, min=2, soft_max=256, description="Grid cells across image A")
    size: FloatProperty(name="Size", default=2.0, min=1e-4, description="Length of image A's longer side, in units")

    def draw(self, context):
        layout = self.layout
        layout.prop_search(self, "image_a", bpy.data, "images")
        layout.prop_search(self, "image_b", bpy.data, "images")
        for name in ("frame_start", "frame_end", "deformer", "timing", "pin_border", "columns", "size"):
            layout.prop(self, name)

    def execute(self, context):
        try:
            region, message = self._morph(context)
        except LiveCanvasError as error:
            self.report({"ERROR"}, f"Morph Images: {error}")
            return {"CANCELLED"}
        self.report({"INFO"}, message)
        return {"FINISHED"}

    def _morph(self, context):
        image_a, image_b = _image(self.image_a, "A"), _image(self.image_b, "B")
        points_a, points_b = point_list(self.points_a), point_list(self.points_b)
        check_points(points_a, points_b, tuple(image_a.size), tuple(image_b.size), self.deformer)
        if self.frame_end <= self.frame_start:
            raise LiveCanvasError(f"the end frame ({self.frame_end}) must come after the start frame "
                                  f"({self.frame_start})")
        width, height = image_a.size
        scale = self.size / max(width, height)
        extent = np.array([width * scale, height * scale])
        vertices, triangles = grid_mesh(extent[0], extent[1], self.columns, grid_rows_for(self.columns, width, height))
        # Where each point lies in the grid's space (A's rectangle, B stretched over it), and the
        # grid vertex that carries it: the nearest, and no vertex for two points.
        at_a = np.asarray(points_a) * scale
        at_b = np.asarray(points_b) / np.asarray(image_b.size, dtype=np.float64) * extent
        nearest = [int(np.argmin(np.hypot(*(np.asarray(vertices) - p).T))) for p in at_a]
        if len(set(nearest)) < len(nearest):
            first = next(i for i, v in enumerate(nearest) if nearest.index(v) != i)
            raise LiveCanvasError(f"points {nearest.index(nearest[first]) + 1} and {first + 1} of image A fall on "
                                  f"the same grid vertex: use more columns (now {self.columns})")

        targets = list(at_b)
        if self.pin_border:
            columns, rows = self.columns, grid_rows_for(self.columns, width, height)
            row = lambda r, c: r * (columns + 1) + c  # grid vertices row by row from the bottom left
            pins = [row(0, 0), row(0, columns // 2), row(0, columns), row(rows // 2, columns), row(rows, columns),
                    row(rows, columns // 2), row(rows, 0), row(rows // 2, 0)]
            for pin in pins:
                if pin not in nearest:  # a point of the user's there leads it
                    nearest.append(pin)
                    at_a = np.vstack([at_a, vertices[pin]])
                    targets.append(np.asarray(vertices[pin]))
        at_b = np.asarray(targets)

        region = add_image_region(context, image_a, extent, vertices, triangles)
        settings = region.livecanvas
        settings.deformer = self.deformer
        scene = context.scene
        for index, vertex in enumerate(nearest):
            handle = new_handle(region, [vertex], size=0.04 * self.size)
            empty = handle.object
            rest = empty.location.copy()
            empty.keyframe_insert("location", frame=self.frame_start)
            # The grid vertex keeps its offset from the feature: the feature itself goes A → B.
            empty.location = (rest.x + at_b[index, 0] - at_a[index, 0], rest.y + at_b[index, 1] - at_a[index, 1],
                              rest.z)
            empty.keyframe_insert("location", frame=self.frame_end)
            empty.location = rest
            for fcurve in animated_fcurves(empty):
                set_timing(fcurve, list(fcurve.keyframe_points), self.timing)

        reference_a = settings.references.add()
        reference_a.kind, reference_a.image, reference_a.name = "IMAGE", image_a, image_a.name
        reference_a.projection, reference_a.alignment, reference_a.uv_map = "BOUNDS", "STRETCH", "LiveCanvas"
        reference_b = settings.references.add()
        reference_b.kind, reference_b.image, reference_b.name = "IMAGE", image_b, image_b.name
        reference_b.projection, reference_b.alignment, reference_b.uv_map = "BOUNDS", "STRETCH", MORPH_UV
        # B's UVs from the pose at frame_end, in A's rectangle: at the end, B lies undistorted
        # where the grid was, its points on the handles' targets.
        end = onion_skin.ghost_positions(region, self.frame_end)
        write_uv_map(region.data, MORPH_UV, (end[:, :2] + extent / 2.0) / extent)

        settings.reference_index = 0.0
        region.keyframe_insert("livecanvas.reference_index", frame=self.frame_start)
        settings.reference_index = 1.0
        region.keyframe_insert("livecanvas.reference_index", frame=self.frame_end)
        settings.reference_index = 0.0
        for fcurve in animated_fcurves(region):
            if fcurve.data_path == "livecanvas.reference_index":
                set_timing(fcurve, list(fcurve.keyframe_points), self.timing)
        region.data.update()
        scene.frame_set(scene.frame_current)
        return region, (f"Morph '{image_a.name}' → '{image_b.name}': {len(nearest)} handles keyed at frames "
                        f"{self.frame_start} and {self.frame_end} ({self.deformer}, {self.timing.lower()})")


register, unregister = bpy.utils.register_classes_factory((LIVECANVAS_OT_morph_images,))

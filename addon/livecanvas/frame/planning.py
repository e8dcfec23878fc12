"""Planning on a reference (STIPPLE passes, MOSAIC tiles, PAINTERLY strokes): the reference, as
its UV map lays it on the rest mesh, is drawn into an image of the rest pose; an algorithm
places things on that image once, and the places are located on the rest mesh as particles,
so that every frame carries them.
"""
import numpy as np

from .. import native
from ..core import references as ref_math
from ..core.errors import LiveCanvasError
from . import references
from .snapshot import Settings


def plans_by_index(settings):
    """[(reference number, weight)] of the plans a planned style draws at the object's reference
    index: one at a whole index, else the two around it weighted by the fraction, for a Blend
    draw call (core/draw_calls.py), so that a morph between references changes the picture
    continuously instead of swapping plans halfway. (Fading the plans' strokes one over the other
    instead changes the picture most at the first step, where a layer's translucent strokes
    overlap; a plain Blend of the two finished layers changes it equally at every step.)"""
    last = max(len(settings.references) - 1, 0)
    index = min(max(float(settings.reference_index), 0.0), float(last))
    low = int(index)
    fraction = index - low
    if fraction == 0.0 or low == last:
        return [(low, 1.0)]
    return [(low, 1.0 - fraction), (low + 1, fraction)]


def _reference(obj, reference_number, what):
    """The reference a plan is made on; without any, the object's own colour (as every style
    colours with it until there are references)."""
    settings = obj.settings
    if len(settings.references) == 0:
        return Settings(kind="COLOR", color=tuple(settings.color), name="", uv_map="")
    if reference_number >= len(settings.references):
        raise LiveCanvasError(f"object '{obj.name}': {what} takes its picture from reference {reference_number}, "
                              f"but the object has {len(settings.references)}")
    return settings.references[reference_number]


def reference_key(obj, reference_number, images, what):
    """What a plan on reference `reference_number` depends on (cheap: no picture is drawn)."""
    return references.reference_signature(_reference(obj, reference_number, what), obj.rest, images)


class PlanImage:
    """The reference as it lies on the rest mesh, drawn into an image over the rest pose's
    bounding box: pixel (i, j) centre ↔ rest point lo + (i + ½, j + ½)·step. Planning in rest
    space keeps tiles square and brushes round on the drawing whatever the UV map stretches."""

    def __init__(self, obj, reference_number, resolution, images, problems, what):
        rest = self.rest = obj.rest
        reference = _reference(obj, reference_number, what)
        self.signature = references.reference_signature(reference, rest, images)
        lo, hi = rest.xy.min(axis=0), rest.xy.max(axis=0)
        side = float(max(hi - lo))
        if side <= 0:
            raise LiveCanvasError(f"object '{obj.name}': the mesh has no extent to plan {what} on")
        self.lo, self.step = lo, side / resolution
        self.width, self.height = (max(1, int(np.ceil(v / self.step))) for v in (hi - lo))
        self.px_per_rest = 1.0 / self.step
        jj, ii = np.mgrid[0:self.height, 0:self.width]
        centres = np.stack([lo[0] + (ii.ravel() + 0.5) * self.step, lo[1] + (jj.ravel() + 0.5) * self.step], axis=1)
        lc = native.module()
        # Where each pixel centre lies on the mesh, and so where it looks at the reference.
        located = lc.locate_points(rest.xy, rest.triangles, centres)
        rgba = np.zeros((len(centres), 4), np.float32)
        if len(located["triangle"]):
            if reference.kind == "COLOR":
                colours = np.tile(np.asarray(reference.color, np.float32), (len(located["triangle"]), 1))
            else:
                uv = references.uvs_at(rest, references.loop_uvs(rest, reference.uv_map), located["triangle"],
                                       located["barycentric"])
                colours = self._sample(obj, reference, uv, images, problems, what)
            rgba[located["point"]] = colours
        self.rgba = np.ascontiguousarray(rgba.reshape(self.height, self.width, 4))
        mask = np.zeros((self.height, self.width, 4), dtype=np.float32)
        lc.composite_faces(mask, (rest.xy - lo) / self.step, rest.triangles,
                           np.ones((len(rest.triangles), 4), np.float32), 4)
        self.mask = np.ascontiguousarray(mask[:, :, 3])

    @staticmethod
    def _sample(obj, reference, uv, images, problems, what):
        if reference.kind == "IMAGE":
            image = references.image_of(reference, images)
            if image is None:
                problems.missing(references.no_pixels_message(obj, reference), f"{what} is planned on a flat grey")
                return np.tile(np.float32([0.5, 0.5, 0.5, 1.0]), (len(uv), 1))
            return references.sample_image(image.pixels, uv)
        return ref_math.sample_gradient(reference.kind, uv, reference.color, reference.color_b,
                                        reference.gradient_start, reference.gradient_end)

    def locate(self, points_px, seed):
        """Particles at plan-image points (points outside the mesh are dropped); their
        'source' array says which point each came from."""
        xy = np.asarray(points_px, dtype=np.float64) * self.step + self.lo
        return native.module().locate_particles(self.rest.xy, self.rest.triangles, xy, seed)

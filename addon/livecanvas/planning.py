"""Planning on a reference (STIPPLE passes, MOSAIC tiles, PAINTERLY strokes): the reference is
drawn into an image over the mesh's UV layout, an algorithm places things on that image once,
and the places are located on the rest mesh as particles, so that every frame carries them.

The UV map must give one UV per vertex (the projected maps LiveCanvas makes do).
"""
import numpy as np

from . import references
from .core import references as ref_math
from .core.errors import LiveCanvasError
from .engine import native


class PlanImage:
    """A reference drawn over the UV layout: pixel (i, j) centre ↔ uv lo + (i + ½, j + ½)·step."""

    def __init__(self, obj, rest, reference_number, resolution, problems, what):
        settings = obj.livecanvas
        if reference_number >= len(settings.references):
            raise LiveCanvasError(f"object '{obj.name}': {what} takes its picture from reference {reference_number}, "
                                  f"but the object has {len(settings.references)}")
        reference = settings.references[reference_number]
        self.signature = references.reference_signature(reference, rest.mesh)
        if reference.kind == "COLOR":
            layout = rest.xy
        else:
            loop_uv = references.loop_uvs(rest.mesh, reference.uv_map)
            layout = np.zeros((len(rest.xy), 2))
            layout[rest.triangles.ravel()] = loop_uv[rest.triangle_loops.ravel()]
        self.layout = layout
        lo, hi = layout.min(axis=0), layout.max(axis=0)
        side = float(max(hi - lo))
        if side <= 0:
            raise LiveCanvasError(f"object '{obj.name}': the mesh has no extent to plan {what} on")
        self.lo, self.step = lo, side / resolution
        self.width, self.height = (max(1, int(np.ceil(v / self.step))) for v in (hi - lo))
        jj, ii = np.mgrid[0:self.height, 0:self.width]
        centres = np.stack([lo[0] + (ii.ravel() + 0.5) * self.step, lo[1] + (jj.ravel() + 0.5) * self.step], axis=1)
        if reference.kind == "IMAGE":
            pixels, _ = references.image_pixels(reference.image)
            if pixels is None:
                problems.missing(f"object '{obj.name}': the reference for {what} has no image to read; "
                                 "planning on a flat grey")
                rgba = np.tile(np.float32([0.5, 0.5, 0.5, 1.0]), (len(centres), 1))
            else:
                rgba = ref_math.sample_image_bilinear(pixels, centres)
        elif reference.kind == "COLOR":
            rgba = np.tile(np.asarray(reference.color, np.float32), (len(centres), 1))
        else:
            rgba = ref_math.sample_gradient(reference.kind, centres, reference.color, reference.color_b,
                                            reference.gradient_start, reference.gradient_end)
        self.rgba = np.ascontiguousarray(rgba.reshape(self.height, self.width, 4), dtype=np.float32)
        mask = np.zeros((self.height, self.width, 4), dtype=np.float32)
        native().composite_faces(mask, self.to_px(layout), rest.triangles,
                                 np.ones((len(rest.triangles), 4), np.float32), 4)
        self.mask = np.ascontiguousarray(mask[:, :, 3])
        # How many plan pixels one rest unit spans: √|det| of rest → layout, averaged by area.
        j = native().triangle_jacobians(rest.xy, layout, rest.triangles)
        det = np.abs(j[:, 0] * j[:, 3] - j[:, 1] * j[:, 2])
        a = rest.xy[rest.triangles]
        area = 0.5 * np.abs(np.cross(a[:, 1] - a[:, 0], a[:, 2] - a[:, 0]))
        self.px_per_rest = float(np.sqrt((det * area).sum() / max(area.sum(), 1e-300))) / self.step
        self.layout_jacobians = j

    def to_px(self, uv):
        return (np.asarray(uv) - self.lo) / self.step

    def locate(self, rest, points_px, seed):
        """Particles at plan-image points (points outside the mesh are dropped); their
        'source' array says which point each came from."""
        uv = np.asarray(points_px, dtype=np.float64) * self.step + self.lo
        return native().locate_particles(self.layout, rest.triangles, uv, seed)

    def rest_angles(self, triangles, plan_angles):
        """Plan-image directions carried back to rest space through each triangle's map."""
        j = self.layout_jacobians[triangles]
        d = np.stack([np.cos(plan_angles), np.sin(plan_angles)], axis=1)
        det = j[:, 0] * j[:, 3] - j[:, 1] * j[:, 2]
        safe = np.where(np.abs(det) > 1e-300, det, 1.0)
        x = (j[:, 3] * d[:, 0] - j[:, 1] * d[:, 1]) / safe
        y = (-j[:, 2] * d[:, 0] + j[:, 0] * d[:, 1]) / safe
        return np.arctan2(y, x)


"""The deformation of a region (thesis §3.2–3.4): a native Deformer precomputed from the rest
pose, the handles' vertex sets and the deformer settings, kept, and solved for the handle maps
of each frame. Shared by renders (from a snapshot) and the live handlers that write the shape
key (blender/live_deform.py), so both show the same deformation.
"""
import numpy as np

from .. import native
from ..core import work_counts
from .cache import BoundedCache


class Prepared:
    """A precomputed deformer and what it was built from."""

    def __init__(self, signature, rest, deformer, triangles):
        self.signature, self.rest, self.deformer = signature, rest, deformer
        self.triangles = triangles
        self.rest_xy = np.ascontiguousarray(rest[:, :2], dtype=np.float64)
        # Triangles the last solve turned inside out (live_inverted: the last live one, which the
        # panel and the viewport's tint show, so that a user sees why an outline hooks).
        self.inverted = self.live_inverted = 0
        # float32 (V, 3) like Blender's: the live solve writes x and y in place and z stays the
        # rest's, so a live frame allocates nothing mesh-sized.
        self.positions = rest.copy()
        self.last_affines = None  # handle maps of the last live solve

    def solve_f32(self, affines):
        """float32 (V, 3) positions for these handle maps (the live shape key); the last result
        again when they have not changed (e.g. the update our own shape-key write triggered)."""
        key = affines.tobytes()
        if self.last_affines != key:
            _, inverted = self.deformer.solve_transforms(affines, out=self.positions, count_inverted=True)
            self.last_affines = key
            self.inverted = self.live_inverted = inverted
        return self.positions

    def solve_f64(self, affines):
        """(V, 3) float64 positions (a render): solved in double precision, unlike the float32
        shape key, so that a whole-pixel move of every handle moves the picture by whole pixels."""
        out = self.rest.astype(np.float64)
        out[:, :2] = self.deformer.solve_transforms(affines)
        self.inverted = self._count_inverted(out[:, :2])
        return out

    def _count_inverted(self, xy):
        return native.module().count_inverted_triangles(
            self.rest_xy, np.ascontiguousarray(xy, dtype=np.float64), self.triangles)


# object identity → Prepared. The native factorisations are not visible from Python: a deformer
# counts as 32 times its rest pose: an estimate, so that the bound holds roughly.
_prepared = BoundedCache("deformers", max_bytes=1 << 30, max_entries=64, size=lambda p: 32 * p.rest.nbytes)


def cached(identity):
    """The Prepared kept for an object, whatever it was built from (check before use)."""
    return _prepared.get(identity)


def prepared(identity, signature, rest, settings, triangles, handle_sets):
    """The kept deformer of an object, made again when its rest pose ((V, 3) float32) or its
    signature changed. triangles (F, 3) int32 and handle_sets [(n,) int32] may be callables,
    called only when the deformer is made (reading them from Blender costs)."""
    kept = _prepared.get(identity)
    if kept is not None and kept.signature == signature and np.array_equal(kept.rest, rest):
        return kept
    work_counts.note("precompute deformer")
    tris = triangles() if callable(triangles) else triangles
    sets = handle_sets() if callable(handle_sets) else handle_sets
    deformer = native.module().Deformer(
        settings.deformer, np.ascontiguousarray(rest[:, :2], dtype=np.float64), tris, sets,
        tps_regularization=settings.tps_regularization, feature_a=settings.feature_a, feature_b=settings.feature_b,
        feature_p=settings.feature_p, feature_uniform_scale=settings.feature_uniform_scale,
        feature_lines=[(l.start, l.end) for l in settings.feature_lines],
        fold_free=getattr(settings, "fold_free", False))  # snapshots saved before it existed lack it
    return _prepared.put(identity, Prepared(signature, rest, deformer, tris))


def deformed_positions(obj):
    """(V, 3) float64 deformed positions of a frame.snapshot.ObjectSnapshot with a deformation."""
    return deformed_and_inverted(obj)[0]


def deformed_and_inverted(obj):
    """deformed_positions, and how many triangles that solve turned inside out."""
    d = obj.deformation
    kept = prepared(d.identity, d.signature, obj.rest.positions, obj.settings, obj.triangles, d.handle_sets)
    return kept.solve_f64(d.affines), kept.inverted

"""What a style sees of one object in one frame: the rest mesh, where it is now (pixels), each
triangle's map rest → pixels, and the object's particles with their colours."""
import numpy as np

from ... import native
from ...core import references as ref_math
from ...core import strokes
from .. import particles, references

BOIL_SEED_STEP = 7919  # a prime: successive boil epochs get unrelated seeds


class ObjectFrame:
    """obj: a frame.snapshot.ObjectSnapshot with its rest mesh; pixels (V, 2) where its vertices
    are in this frame; in_front (V,) which of them are in front of the camera."""

    def __init__(self, obj, pixels, in_front, frame, images, problems):
        self.object = obj
        self.settings = obj.settings      # this frame's animated values
        self.stroke = self.settings.stroke
        self.frame, self.images, self.problems = frame, images, problems
        self.pixels, self.in_front = pixels, in_front
        self.lc = native.module()
        self.rest = obj.rest
        self.visible = np.all(in_front[self.rest.triangles], axis=1)
        self.all_visible = bool(self.visible.all())
        self.jacobians = self.lc.triangle_jacobians(self.rest.xy, pixels, self.rest.triangles)
        self.scales = strokes.triangle_scales(self.jacobians)
        self.visible_triangles = None  # set by the caller: the evaluated triangles in front

    # --- seeds -----------------------------------------------------------------------------
    def seed_offset(self):
        """0 unless the style boils: then the seed changes every `boil` frames."""
        boil = self.stroke.boil
        return 0 if boil <= 0 else (self.frame // boil) * BOIL_SEED_STEP

    # --- particles -------------------------------------------------------------------------
    def particle_sets(self):
        """[(key, particles)] of the enabled passes (boil applied)."""
        return particles.object_particles(self.object, self.images, self.problems, self.seed_offset())

    def visible_in_order(self, p):
        """Indices of a pass's particles on triangles in front of the camera, in draw order (the
        pass's own read-only draw_order when every triangle is)."""
        order = p["draw_order"]
        if self.all_visible:  # the whole mesh in front of the camera, as a 2D drawing mostly is
            return order
        return order[self.visible[p["triangle"][order]]]

    def positions(self, p, keep):
        """(K, 2) pixel positions of the pass's particles at indices keep, in that order."""
        return self.lc.map_particles(self.pixels, self.rest.triangles, p, indices=keep)

    def positions_at(self, triangle, barycentric):
        """(K, 2) pixel positions of points at barycentric (K, 3) in their rest triangles
        triangle (K,), read in order: the numbers of positions for the same points."""
        return self.lc.map_particles(self.pixels, self.rest.triangles, {"triangle": triangle, "barycentric": barycentric})

    def carried_stamps(self, triangle, barycentric, rest):
        """(K, 2) pixel centres and (K, 4) axes of stamps riding the mesh: particles on triangle
        (K,) at barycentric (K, 3), their rest-space rectangles rest (K, 4) (rows of
        strokes.rest_rectangles) carried by the triangles' maps, u = J·(c, s)·length along the
        stroke and v = J·(−s, c)·width across it; the centres are the numbers of positions."""
        return self.lc.carried_stamps(self.pixels, self.rest.triangles, self.jacobians, triangle, barycentric, rest)

    def color_source(self, key, p):
        """What stroke_colors takes its colours from: the references' (P, 4) array (cached, so
        the same object while they stay), the object's colour or the pencil's. Asking for it also
        reports the references' problems."""
        s, settings = self.stroke, self.settings
        if not s.use_reference_color:
            return tuple(s.pencil_color)
        return self.colors(key, p) if len(settings.references) else tuple(settings.color)

    def colors(self, key, p):
        """(P, 4) straight linear RGBA of all the pass's particles from the references."""
        return references.particle_colors(self.object, key, p, self.images, self.problems)

    def stroke_colors(self, key, p, keep):
        """Straight colours for strokes: the references' or the pencil's, with the particle's
        own colour jitter, opacity applied."""
        s = self.stroke
        if s.use_reference_color:  # the object's colour when it has no references
            rgba = self.colors(key, p)[keep].copy()
        else:
            rgba = np.tile(np.asarray(s.pencil_color, np.float32), (len(keep), 1))
        if s.color_jitter > 0.0:
            factor = strokes.jittered(np.ones(len(keep)), p["random"][keep, strokes.COLOR], 0.5 * s.color_jitter)
            rgba[:, :3] *= factor[:, None].astype(np.float32)
        rgba[:, 3] *= s.opacity
        return rgba

    def darkness(self, key, p, keep):
        return ref_math.darkness(self.colors(key, p)[keep])

    # --- orientation -----------------------------------------------------------------------
    def base_angles(self, key, p, keep):
        """Rest-space stroke directions: the fixed angle, or along the reference's edges."""
        if not self.stroke.follow_reference:
            return np.full(len(keep), float(self.stroke.angle))
        return references.edge_angles(self.object, key, p, self.images, self.problems)[keep]


class FlatFrame:
    """What FACES and MESH need: no particles, any mesh (modifiers allowed)."""

    def __init__(self, obj, pixels, visible_triangles):
        self.object, self.settings = obj, obj.settings
        self.pixels, self.visible_triangles = pixels, visible_triangles


def same_source(a, b):
    """The same array object, or equal plain values: how kept results compare the sources they
    were made from (an array is remade, not changed in place, when its source changes)."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray) or isinstance(a, dict) or isinstance(b, dict):
        return a is b
    return a == b

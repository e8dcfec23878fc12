"""Particle passes of a region object (thesis §3.1 item 9, §2.2): generated once from the rest
mesh, the pass settings and its seed, cached, and regenerated only when one of those changes —
never because the frame changed. A frame maps them onto the deformed mesh.

Nothing here writes ID data; it runs during renders.
"""
import hashlib

import numpy as np

from . import deform, planning, references
from .core import references as ref_math
from .core.errors import LiveCanvasError
from .engine import native

_cache = {}  # particles key → particles dict (see native particles())
MAX_CACHED = 64


def clear_cache():
    _cache.clear()


class RestMesh:
    """What particles are born on: the original mesh's rest pose and its triangles."""

    def __init__(self, obj, rest=None):
        """rest: the mesh's deform.rest_positions_f32, when the caller has read them already."""
        mesh = obj.data
        self.mesh = mesh
        rest = deform.rest_positions_f32(mesh) if rest is None else rest
        self.xy = np.ascontiguousarray(rest[:, :2], dtype=np.float64)
        mesh.calc_loop_triangles()
        count = len(mesh.loop_triangles)
        tri = np.empty(count * 3, dtype=np.int32)
        loops = np.empty(count * 3, dtype=np.int32)
        mesh.loop_triangles.foreach_get("vertices", tri)
        mesh.loop_triangles.foreach_get("loops", loops)
        self.triangles, self.triangle_loops = tri.reshape(-1, 3), loops.reshape(-1, 3)
        digest = hashlib.blake2b(digest_size=16)
        digest.update(self.xy.tobytes())
        digest.update(self.triangles.tobytes())
        self.digest = digest.digest()


def _pass_key(rest, settings, index, seed_offset=0):
    p = settings.particle_passes[index]
    key = (rest.digest, p.distribution, p.count, p.seed + seed_offset)
    if p.distribution in ("TONE", "STIPPLE"):
        # The tone reference's content: repainting it or moving its UVs re-spreads the particles.
        tone = (references.reference_signature(settings.references[p.tone_reference], rest.mesh)
                if p.tone_reference < len(settings.references) else None)
        key += (p.tone_reference, tone)
    if p.distribution == "TONE":
        key += (round(p.coverage, 6),)
    if p.distribution == "STIPPLE":
        key += (p.stipple_iterations, p.stipple_resolution)
    return key


def _remember(key, particles):
    if len(_cache) >= MAX_CACHED:
        _cache.pop(next(iter(_cache)))
    _cache[key] = particles
    return particles


def _stipple_particles(obj, rest, p, seed, problems):
    """Weighted Voronoi stipples of the tone reference's darkness, placed on its picture over
    the rest pose and located on the mesh."""
    plan = planning.PlanImage(obj, rest, p.tone_reference, p.stipple_resolution, problems, "a STIPPLE pass")
    density = np.ascontiguousarray(ref_math.darkness(plan.rgba) * plan.mask, dtype=np.float32)
    if not np.any(density > 0):
        raise LiveCanvasError(f"object '{obj.name}': the stipple reference is white everywhere on the mesh")
    stipples = native().weighted_voronoi_stipples(density, p.count, iterations=p.stipple_iterations, seed=seed)
    return plan.locate(rest, stipples["points"], seed)


def pass_particles(obj, rest, index, problems, seed_offset=0):
    """(key, particles) of one pass, generated on first use and cached. seed_offset: added to
    the pass's seed (line boil re-seeds every N frames)."""
    settings = obj.livecanvas
    p = settings.particle_passes[index]
    seed = p.seed + seed_offset
    key = _pass_key(rest, settings, index, seed_offset)
    cached = _cache.get(key)
    if cached is not None:
        return key, cached
    lc = native()
    try:
        if p.distribution in ("UNIFORM", "BLUE_NOISE"):
            particles = lc.particles(p.distribution, rest.xy, rest.triangles, p.count, seed)
        elif p.distribution == "TONE":
            candidates = lc.particles("UNIFORM", rest.xy, rest.triangles, p.count, seed)
            tone = references.tone_at(obj, p.tone_reference, rest.mesh, rest.triangle_loops, key + ("candidates",),
                                      candidates, problems)
            particles = lc.select_by_tone(candidates, tone, p.coverage)
        elif p.distribution == "STIPPLE":
            particles = _stipple_particles(obj, rest, p, seed, problems)
        else:
            raise LiveCanvasError(f"unknown particle distribution '{p.distribution}'")
    except ValueError as error:
        raise LiveCanvasError(f"object '{obj.name}', particle pass {index + 1}: {error}") from None
    # Draw order: each particle keeps its place in the stack for the whole shot (Litwinowicz
    # 1997), set by its own random `order` attribute, not by where it happens to be.
    particles["draw_order"] = np.argsort(particles["random"][:, 3], kind="stable").astype(np.int64)
    return key, _remember(key, particles)


def object_particles(obj, rest, problems, seed_offset=0):
    """[(key, particles)] for the object's enabled passes, in pass order."""
    return [pass_particles(obj, rest, i, problems, seed_offset)
            for i, p in enumerate(obj.livecanvas.particle_passes) if p.enabled and p.count > 0]

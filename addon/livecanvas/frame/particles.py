"""Particle passes of a region object (thesis §3.1 item 9, §2.2): generated once from the rest
mesh, the pass settings and its seed, kept, and made again only when one of those changes —
never because the frame changed. A frame maps them onto the deformed mesh.
"""
import numpy as np

from .. import native
from ..core import memory_budget
from ..core import references as ref_math
from ..core import work_counts
from ..core.errors import LiveCanvasError
from . import planning, references
from .cache import BoundedCache

_particles = BoundedCache("particles", max_bytes=1 << 30)  # pass key → particles dict (see native particles())


def _pass_key(obj, index, images, seed_offset=0):
    settings, rest = obj.settings, obj.rest
    p = settings.particle_passes[index]
    key = (rest.digest, p.distribution, p.count, p.seed + seed_offset)
    if p.distribution in ("TONE", "STIPPLE"):
        # The tone reference's content: repainting it or moving its UVs re-spreads the particles.
        tone = (references.reference_signature(settings.references[p.tone_reference], rest, images)
                if p.tone_reference < len(settings.references) else None)
        key += (p.tone_reference, tone)
    if p.distribution == "TONE":
        key += (round(p.coverage, 6),)
    if p.distribution == "STIPPLE":
        key += (p.stipple_iterations, p.stipple_resolution)
    return key


def _stipple_particles(obj, p, seed, images, problems):
    """Weighted Voronoi stipples of the tone reference's darkness, placed on its picture over
    the rest pose and located on the mesh."""
    plan = planning.PlanImage(obj, p.tone_reference, p.stipple_resolution, images, problems, "a STIPPLE pass")
    density = np.ascontiguousarray(ref_math.darkness(plan.rgba) * plan.mask, dtype=np.float32)
    if not np.any(density > 0):
        raise LiveCanvasError(f"object '{obj.name}': the stipple reference is white everywhere on the mesh")
    stipples = native.module().weighted_voronoi_stipples(density, p.count, iterations=p.stipple_iterations, seed=seed)
    return plan.locate(stipples["points"], seed)


def pass_particles(obj, index, images, problems, seed_offset=0):
    """(key, particles) of one pass, generated on first use and kept. seed_offset: added to
    the pass's seed (line boil re-seeds every N frames)."""
    rest = obj.rest
    p = obj.settings.particle_passes[index]
    seed = p.seed + seed_offset
    key = _pass_key(obj, index, images, seed_offset)
    cached = _particles.get(key)
    if cached is not None:
        return key, cached
    memory_budget.check(p.count * memory_budget.BYTES_PER_PARTICLE,
                        f"object '{obj.name}': particle pass {index + 1}'s {p.count:,} particles",
                        "use fewer particles, or split the region into parts")
    work_counts.note("generate particles")
    lc = native.module()
    try:
        if p.distribution in ("UNIFORM", "BLUE_NOISE"):
            particles = lc.particles(p.distribution, rest.xy, rest.triangles, p.count, seed)
        elif p.distribution == "TONE":
            candidates = lc.particles("UNIFORM", rest.xy, rest.triangles, p.count, seed)
            tone = references.tone_at(obj, p.tone_reference, key + ("candidates",), candidates, images, problems)
            particles = lc.select_by_tone(candidates, tone, p.coverage)
        elif p.distribution == "STIPPLE":
            particles = _stipple_particles(obj, p, seed, images, problems)
        else:
            raise LiveCanvasError(f"unknown particle distribution '{p.distribution}'")
    except ValueError as error:
        raise LiveCanvasError(f"object '{obj.name}', particle pass {index + 1}: {error}") from None
    # Draw order: each particle keeps its place in the stack for the whole shot (Litwinowicz
    # 1997), set by its own random `order` attribute, not by where it happens to be.
    particles["draw_order"] = np.argsort(particles["random"][:, 3], kind="stable").astype(np.int64)
    particles["draw_order"].flags.writeable = False  # handed to styles as it is (visible_in_order)
    return key, _particles.put(key, particles)


def object_particles(obj, images, problems, seed_offset=0):
    """[(key, particles)] for the object's enabled passes, in pass order."""
    return [pass_particles(obj, i, images, problems, seed_offset)
            for i, p in enumerate(obj.settings.particle_passes) if p.enabled and p.count > 0]

"""Particle passes of a region object (thesis §3.1 item 9, §2.2): generated once from the rest
mesh, the pass settings and its seed, cached, and regenerated only when one of those changes —
never because the frame changed. A frame maps them onto the deformed mesh.

Nothing here writes ID data; it runs during renders.
"""
import hashlib

import numpy as np

from . import deform, references
from .core import references as ref_math
from .core.errors import LiveCanvasError
from .engine import native

_cache = {}  # particles key → particles dict (see native particles())
MAX_CACHED = 64


def clear_cache():
    _cache.clear()


class RestMesh:
    """What particles are born on: the original mesh's rest pose and its triangles."""

    def __init__(self, obj):
        mesh = obj.data
        self.mesh = mesh
        self.xy = np.ascontiguousarray(deform.rest_positions(mesh)[:, :2])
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


def _pass_key(rest, settings, index):
    p = settings.particle_passes[index]
    key = (rest.digest, p.distribution, p.count, p.seed)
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


def _vertex_uvs(rest, loop_uv):
    """Per-vertex UVs from per-loop ones (a projected map has one UV per vertex)."""
    uv = np.zeros((len(rest.xy), 2))
    uv[rest.triangles.ravel()] = loop_uv[rest.triangle_loops.ravel()]
    return uv


def _stipple_particles(obj, rest, p, problems):
    """Weighted Voronoi stipples of the tone reference's darkness, placed in its UV space and
    located on the mesh."""
    lc = native()
    settings = obj.livecanvas
    if p.tone_reference >= len(settings.references):
        raise LiveCanvasError(f"object '{obj.name}': a STIPPLE pass takes its tone from reference {p.tone_reference}, "
                              f"but the object has {len(settings.references)}")
    reference = settings.references[p.tone_reference]
    loop_uv = references.loop_uvs(rest.mesh, reference.uv_map) if reference.kind != "COLOR" else None
    layout = _vertex_uvs(rest, loop_uv) if loop_uv is not None else rest.xy
    lo, hi = layout.min(axis=0), layout.max(axis=0)
    side = float(max(hi - lo))
    if side <= 0:
        raise LiveCanvasError(f"object '{obj.name}': the mesh has no extent to stipple")
    scale = side / p.stipple_resolution
    width, height = (max(1, int(np.ceil(v / scale))) for v in (hi - lo))
    # Darkness at every density pixel's centre, masked by the mesh's coverage of the pixel.
    jj, ii = np.mgrid[0:height, 0:width]
    centres = np.stack([lo[0] + (ii.ravel() + 0.5) * scale, lo[1] + (jj.ravel() + 0.5) * scale], axis=1)
    if reference.kind == "IMAGE":
        pixels, _ = references.image_pixels(reference.image)
        if pixels is None:
            problems.missing(f"object '{obj.name}': the stipple reference has no image to read; stippling a flat tone")
            colors = np.tile(np.array([0.5, 0.5, 0.5, 1.0], np.float32), (len(centres), 1))
        else:
            colors = ref_math.sample_image_bilinear(pixels, centres)
    elif reference.kind == "COLOR":
        colors = np.tile(np.asarray(reference.color, np.float32), (len(centres), 1))
    else:
        colors = ref_math.sample_gradient(reference.kind, centres, reference.color, reference.color_b,
                                          reference.gradient_start, reference.gradient_end)
    mask = np.zeros((height, width, 4), dtype=np.float32)
    lc.composite_faces(mask, (layout - lo) / scale, rest.triangles,
                       np.ones((len(rest.triangles), 4), np.float32), 4)
    density = (ref_math.darkness(colors).reshape(height, width) * mask[:, :, 3]).astype(np.float32)
    if not np.any(density > 0):
        raise LiveCanvasError(f"object '{obj.name}': the stipple reference is white everywhere on the mesh")
    stipples = lc.weighted_voronoi_stipples(density, p.count, iterations=p.stipple_iterations, seed=p.seed)
    points = stipples["points"] * scale + lo
    return lc.locate_particles(layout, rest.triangles, points, p.seed)


def pass_particles(obj, rest, index, problems):
    """(key, particles) of one pass, generated on first use and cached."""
    settings = obj.livecanvas
    p = settings.particle_passes[index]
    key = _pass_key(rest, settings, index)
    cached = _cache.get(key)
    if cached is not None:
        return key, cached
    lc = native()
    try:
        if p.distribution in ("UNIFORM", "BLUE_NOISE"):
            particles = lc.particles(p.distribution, rest.xy, rest.triangles, p.count, p.seed)
        elif p.distribution == "TONE":
            candidates = lc.particles("UNIFORM", rest.xy, rest.triangles, p.count, p.seed)
            tone = references.tone_at(obj, p.tone_reference, rest.mesh, rest.triangle_loops, key + ("candidates",),
                                      candidates, problems)
            particles = lc.select_by_tone(candidates, tone, p.coverage)
        elif p.distribution == "STIPPLE":
            particles = _stipple_particles(obj, rest, p, problems)
        else:
            raise LiveCanvasError(f"unknown particle distribution '{p.distribution}'")
    except ValueError as error:
        raise LiveCanvasError(f"object '{obj.name}', particle pass {index + 1}: {error}") from None
    # Draw order: each particle keeps its place in the stack for the whole shot (Litwinowicz
    # 1997), set by its own random `order` attribute, not by where it happens to be.
    particles["draw_order"] = np.argsort(particles["random"][:, 3], kind="stable").astype(np.int64)
    return key, _remember(key, particles)


def object_particles(obj, rest, problems):
    """[(key, particles)] for the object's enabled passes, in pass order."""
    return [pass_particles(obj, rest, i, problems)
            for i, p in enumerate(obj.livecanvas.particle_passes) if p.enabled and p.count > 0]

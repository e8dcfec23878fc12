"""Background references at the particles (thesis §3.1 items 6–8): each reference's colour
sampled once per particle set and kept, then only blended per frame by the animated reference
index; and the reference's edge directions, which strokes can follow.

`obj` is a frame.snapshot.ObjectSnapshot, `images` the snapshot's images.
"""
import hashlib

import numpy as np

from .. import native
from ..core import references as ref_math
from ..core import work_counts
from ..core.errors import LiveCanvasError
from .cache import BoundedCache

_samples = BoundedCache("reference samples", max_bytes=512 << 20)  # (particles key, signature, uv digest) → (P, 4)
_angles = BoundedCache("edge angles", max_bytes=256 << 20)         # (particles key, signature, fallback) → (P,)


def _digest(*arrays):
    h = hashlib.blake2b(digest_size=16)
    for a in arrays:
        h.update(np.ascontiguousarray(a).tobytes())
    return h.digest()


class ReferenceProblem:
    """Collects the warnings of one frame (missing images) to report once; with strict
    references on, the first one stops the frame."""

    def __init__(self, strict):
        self.strict, self.messages = strict, []

    def missing(self, problem, fallback):
        """problem: what is missing, as a sentence; fallback: what the frame does instead."""
        if self.strict:
            raise LiveCanvasError(f"{problem}; Strict References stops the render on a missing image")
        message = f"{problem}; {fallback}"
        if message not in self.messages:
            self.messages.append(message)


def no_pixels_message(obj, reference):
    """The sentence for a reference whose image cannot be read."""
    label = reference.name or reference.uv_map
    if reference.image is None:
        return f"object '{obj.name}': reference '{label}' has no image chosen"
    return f"object '{obj.name}': reference '{label}': image '{reference.image}' has no pixels (is its file missing?)"


def loop_uvs(rest, name):
    """(L, 2) float64 values of a UV map of the rest mesh, or LiveCanvasError naming what is missing."""
    uv = rest.uv_maps.get(name) if name else None
    if uv is None:
        raise LiveCanvasError(f"its reference uses the UV map '{name}', which mesh '{rest.mesh_name}' does not have; "
                              "project the reference again")
    return uv


def uvs_at(rest, loop_uv, triangle, barycentric):
    """(P, 2) UVs at points (P,) triangle, (P, 3) barycentric on the rest mesh: core/references.py's
    barycentric_uv natively (a plan looks up every pixel of its picture). The UV map is the mesh
    laid out with a vertex per loop, so the points are mapped onto that layout as particles onto
    a deformed mesh: the same values, products rounded and added in numpy's order (a zero's sign
    aside, which no sample sees)."""
    return native.module().map_particles(loop_uv, rest.triangle_loops,
                                         {"triangle": triangle, "barycentric": barycentric})


def sample_image(pixels, uv):
    """Bilinear samples (N, 4) of a reference image at UVs: core/references.py's
    sample_image_bilinear bit for bit, natively on all cores (a plan samples every pixel of its
    picture, millions at a high Plan Resolution)."""
    uv = np.ascontiguousarray(uv, dtype=np.float64).reshape(-1, 2)
    if np.isnan(uv).any():
        raise LiveCanvasError("its reference's UV map has coordinates that are not numbers; project the reference again")
    return native.module().bilinear_samples(pixels, uv)


def image_of(reference, images):
    """The reference's ImageData, or None where it has no pixels to read."""
    return images.get(reference.image) if reference.image is not None else None


def reference_signature(reference, rest, images):
    """What a reference's samples depend on: changes when its image, colours or UVs change."""
    if reference.kind == "COLOR":
        return ("COLOR", tuple(reference.color))
    uv_digest = _digest(loop_uvs(rest, reference.uv_map))
    if reference.kind == "IMAGE":
        image = image_of(reference, images)
        return ("IMAGE", reference.image, image.content if image is not None else None, uv_digest)
    return (reference.kind, tuple(reference.color), tuple(reference.color_b), tuple(reference.gradient_start),
            tuple(reference.gradient_end), uv_digest)


def reference_samples(obj, reference, particles_key, particles, images, problems):
    """(P, 4) float32 linear straight RGBA of one reference at every particle, kept."""
    rest = obj.rest
    if reference.kind == "COLOR":
        return np.tile(np.asarray(reference.color, dtype=np.float32), (len(particles["triangle"]), 1))
    uv_loops = loop_uvs(rest, reference.uv_map)
    uv_digest = _digest(uv_loops, rest.triangle_loops)
    if reference.kind == "IMAGE":
        image = image_of(reference, images)
        if image is None:
            problems.missing(no_pixels_message(obj, reference), "its strokes are drawn in magenta until it is found")
            return np.tile(np.asarray(ref_math.PLACEHOLDER_COLOR, dtype=np.float32), (len(particles["triangle"]), 1))
        pixels = image.pixels
        signature = ("IMAGE", reference.image, image.content)
    else:
        pixels = None
        signature = (reference.kind, tuple(reference.color), tuple(reference.color_b), tuple(reference.gradient_start),
                     tuple(reference.gradient_end))
    key = (particles_key, signature, uv_digest)
    cached = _samples.get(key)
    if cached is not None:
        return cached
    work_counts.note("sample reference")
    uv = uvs_at(rest, uv_loops, particles["triangle"], particles["barycentric"])
    if pixels is not None:
        samples = sample_image(pixels, uv)
    else:
        samples = ref_math.sample_gradient(reference.kind, uv, reference.color, reference.color_b,
                                           reference.gradient_start, reference.gradient_end)
    return _samples.put(key, samples)


def particle_colors(obj, particles_key, particles, images, problems):
    """(P, 4) straight linear RGBA for the particles: the references blended by the (animated)
    reference index, or the object's colour when it has no references."""
    settings = obj.settings
    if len(settings.references) == 0:
        return np.tile(np.asarray(settings.color, dtype=np.float32), (len(particles["triangle"]), 1))
    # Only the one or two references the index selects are sampled.
    last = len(settings.references) - 1
    index = min(max(float(settings.reference_index), 0.0), float(last))
    low = int(np.floor(index))
    wanted = [low] if index == low or low == last else [low, low + 1]
    samples = {i: reference_samples(obj, settings.references[i], particles_key, particles, images, problems)
               for i in wanted}
    if len(wanted) == 1:
        return samples[low]
    return ref_math.blend_by_index([samples[low], samples[low + 1]], index - low)


def tone_at(obj, reference_number, particles_key, particles, images, problems):
    """(P,) darkness of one reference at the particles (TONE passes)."""
    references = obj.settings.references
    if reference_number >= len(references):
        raise LiveCanvasError(f"object '{obj.name}': a particle pass takes its tone from reference {reference_number}, "
                              f"but the object has {len(references)}")
    colors = reference_samples(obj, references[reference_number], particles_key, particles, images, problems)
    return ref_math.darkness(colors)


def edge_angles(obj, particles_key, particles, images, problems):
    """(P,) rest-space angles along the edges of the current reference at each particle: across
    its luminance gradient (strokes follow contours, as painters' do). Where the reference is
    flat, the style's fixed angle. Kept with the samples."""
    settings, rest = obj.settings, obj.rest
    fallback = float(settings.stroke.angle)
    count = len(particles["triangle"])
    if len(settings.references) == 0:
        return np.full(count, fallback)
    index = int(min(max(round(float(settings.reference_index)), 0), len(settings.references) - 1))
    reference = settings.references[index]
    if reference.kind == "COLOR":
        return np.full(count, fallback)
    signature = reference_signature(reference, rest, images)
    key = (particles_key, signature, fallback)
    cached = _angles.get(key)
    if cached is not None:
        return cached
    work_counts.note("edge angles")
    loop_uv = loop_uvs(rest, reference.uv_map)
    uv = uvs_at(rest, loop_uv, particles["triangle"], particles["barycentric"])
    if reference.kind == "IMAGE":
        image = image_of(reference, images)
        if image is None:
            problems.missing(no_pixels_message(obj, reference), "the strokes take the fixed angle")
            return np.full(count, fallback)
        pixels = image.pixels
        step = 1.0 / max(pixels.shape[:2])
        sample = lambda at: ref_math.luminance(sample_image(pixels, at))  # noqa: E731
    else:
        step = 1.0 / 512.0
        sample = lambda at: ref_math.luminance(ref_math.sample_gradient(  # noqa: E731
            reference.kind, at, reference.color, reference.color_b, reference.gradient_start, reference.gradient_end))
    du, dv = np.array([step, 0.0]), np.array([0.0, step])
    g_uv = np.stack([sample(uv + du) - sample(uv - du), sample(uv + dv) - sample(uv - dv)], axis=1) / (2 * step)
    # Gradients carry by the transpose of the rest → UV map of each particle's triangle.
    vertex_uv = np.zeros((len(rest.xy), 2))
    vertex_uv[rest.triangles.ravel()] = loop_uv[rest.triangle_loops.ravel()]
    a = native.module().triangle_jacobians(rest.xy, vertex_uv, rest.triangles)[particles["triangle"]]
    g = np.stack([a[:, 0] * g_uv[:, 0] + a[:, 2] * g_uv[:, 1], a[:, 1] * g_uv[:, 0] + a[:, 3] * g_uv[:, 1]], axis=1)
    magnitude = np.hypot(g[:, 0], g[:, 1])
    angles = np.where(magnitude > 1e-6, np.arctan2(g[:, 1], g[:, 0]) + np.pi / 2, fallback)
    return _angles.put(key, angles)

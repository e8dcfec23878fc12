"""bpy side of background references: Blender images and UV maps into arrays, and per-particle
colours (sampled once per particle and reference, cached, then only blended per frame).

Nothing here writes ID data; it runs during renders.
"""
import hashlib

import bpy
import numpy as np

from .core import references as ref_math
from .core.errors import LiveCanvasError
from .engine import native

_image_cache = {}    # image pointer → (signature, (H, W, 4) float32 linear straight RGBA, content key)
_sample_cache = {}   # (particles key, reference signature, uv digest) → (P, 4) float32


MAX_SAMPLE_SETS = 256


def clear_caches():
    _image_cache.clear()
    _sample_cache.clear()
    _angle_cache.clear()


@bpy.app.handlers.persistent
def _on_load(*_args):
    # A new file may reuse an old image's address with other pixels (say, edited on disk).
    clear_caches()


def register():
    if _on_load not in bpy.app.handlers.load_post:
        bpy.app.handlers.load_post.append(_on_load)


def unregister():
    if _on_load in bpy.app.handlers.load_post:
        bpy.app.handlers.load_post.remove(_on_load)
    clear_caches()


def _digest(*arrays):
    h = hashlib.blake2b(digest_size=16)
    for a in arrays:
        h.update(np.ascontiguousarray(a).tobytes())
    return h.digest()


def image_pixels(image):
    """((H, W, 4) float32 linear straight-alpha pixels, content key) of a Blender image, or
    (None, None) when it has none (a missing file, a broken one, no image at all).

    Cached until the image changes. A painted (dirty) image has no change counter Python can
    see, so it is re-read every time and keyed by a digest of its pixels."""
    if image is None:
        return None, None
    width, height = image.size
    if width * height == 0 or not image.has_data:
        try:  # touching the pixels makes Blender load the file, if it can
            len(image.pixels)
        except RuntimeError:
            return None, None
        width, height = image.size
        if width * height == 0 or not image.has_data:
            return None, None
    signature = (image.name, image.filepath_raw, image.source, width, height, image.is_float,
                 image.colorspace_settings.name, image.alpha_mode,
                 image.packed_file.size if image.packed_file else 0)
    cached = _image_cache.get(image.as_pointer())
    if cached is not None and cached[0] == signature and not image.is_dirty:
        return cached[1], cached[2]
    flat = np.empty(width * height * 4, dtype=np.float32)
    image.pixels.foreach_get(flat)
    pixels = flat.reshape(height, width, 4)
    if not image.is_float and image.colorspace_settings.name == "sRGB":
        # Byte images come encoded; blending and tone want linear light.
        pixels[:, :, :3] = ref_math.srgb_to_linear(pixels[:, :, :3])
    key = signature if not image.is_dirty else (signature, _digest(pixels))
    _image_cache[image.as_pointer()] = (signature, pixels, key)
    return pixels, key


def loop_uvs(mesh, name):
    """(L, 2) float64 values of a UV map, or LiveCanvasError naming what is missing."""
    layer = mesh.uv_layers.get(name) if name else None
    if layer is None:
        raise LiveCanvasError(f"its reference uses the UV map '{name}', which mesh '{mesh.name}' does not have; "
                              "project the reference again")
    uv = np.empty(len(mesh.loops) * 2, dtype=np.float32)
    layer.data.foreach_get("uv", uv)
    return uv.reshape(-1, 2).astype(np.float64)


def reference_signature(reference, mesh):
    """What a reference's samples depend on: changes when its image, colours or UVs change."""
    if reference.kind == "COLOR":
        return ("COLOR", tuple(reference.color))
    uv_digest = _digest(loop_uvs(mesh, reference.uv_map))
    if reference.kind == "IMAGE":
        _, content = image_pixels(reference.image)
        return ("IMAGE", reference.image.as_pointer() if reference.image else 0, content, uv_digest)
    return (reference.kind, tuple(reference.color), tuple(reference.color_b), tuple(reference.gradient_start),
            tuple(reference.gradient_end), uv_digest)


class ReferenceProblem:
    """Collects the warnings of one frame (missing images) to report once."""

    def __init__(self, strict):
        self.strict, self.messages = strict, []

    def missing(self, message):
        if self.strict:
            raise LiveCanvasError(message + " (strict references are on)")
        if message not in self.messages:
            self.messages.append(message)


def reference_samples(obj, reference, mesh, triangle_loops, particles_key, particles, problems):
    """(P, 4) float32 linear straight RGBA of one reference at every particle, cached."""
    if reference.kind == "COLOR":
        return np.tile(np.asarray(reference.color, dtype=np.float32), (len(particles["triangle"]), 1))
    uv_loops = loop_uvs(mesh, reference.uv_map)
    uv_digest = _digest(uv_loops, triangle_loops)
    if reference.kind == "IMAGE":
        pixels, content = image_pixels(reference.image)
        if pixels is None:
            what = f"image '{reference.image.name}'" if reference.image else "no image"
            problems.missing(f"object '{obj.name}': reference '{reference.name or reference.uv_map}' has {what} "
                             "to read; drawing it in the placeholder colour")
            return np.tile(np.asarray(ref_math.PLACEHOLDER_COLOR, dtype=np.float32), (len(particles["triangle"]), 1))
        signature = ("IMAGE", reference.image.as_pointer(), content)
    else:
        pixels = None
        signature = (reference.kind, tuple(reference.color), tuple(reference.color_b), tuple(reference.gradient_start),
                     tuple(reference.gradient_end))
    key = (particles_key, signature, uv_digest)
    cached = _sample_cache.get(key)
    if cached is not None:
        return cached
    uv = ref_math.barycentric_uv(uv_loops, triangle_loops, particles["triangle"], particles["barycentric"])
    if pixels is not None:
        samples = ref_math.sample_image_bilinear(pixels, uv)
    else:
        samples = ref_math.sample_gradient(reference.kind, uv, reference.color, reference.color_b,
                                           reference.gradient_start, reference.gradient_end)
    if len(_sample_cache) >= MAX_SAMPLE_SETS:
        _sample_cache.pop(next(iter(_sample_cache)))
    _sample_cache[key] = samples
    return samples


def particle_colors(obj, evaluated_index, mesh, triangle_loops, particles_key, particles, problems):
    """(P, 4) straight linear RGBA for the particles: the references blended by the (animated)
    reference index, or the object's colour when it has no references."""
    settings = obj.livecanvas
    if len(settings.references) == 0:
        return np.tile(np.asarray(settings.color, dtype=np.float32), (len(particles["triangle"]), 1))
    # Only the one or two references the index selects are sampled.
    last = len(settings.references) - 1
    index = min(max(float(evaluated_index), 0.0), float(last))
    low = int(np.floor(index))
    wanted = [low] if index == low or low == last else [low, low + 1]
    samples = {i: reference_samples(obj, settings.references[i], mesh, triangle_loops, particles_key, particles, problems)
               for i in wanted}
    if len(wanted) == 1:
        return samples[low]
    return ref_math.blend_by_index([samples[low], samples[low + 1]], index - low)


def tone_at(obj, reference_number, mesh, triangle_loops, particles_key, particles, problems):
    """(P,) darkness of one reference at the particles (TONE passes)."""
    references = obj.livecanvas.references
    if reference_number >= len(references):
        raise LiveCanvasError(f"object '{obj.name}': a particle pass takes its tone from reference {reference_number}, "
                              f"but the object has {len(references)}")
    colors = reference_samples(obj, references[reference_number], mesh, triangle_loops, particles_key, particles, problems)
    return ref_math.darkness(colors)


_angle_cache = {}


def edge_angles(obj, rest, particles_key, particles, problems):
    """(P,) rest-space angles along the edges of the current reference at each particle: across
    its luminance gradient (strokes follow contours, as painters' do). Where the reference is
    flat, the style's fixed angle. Cached with the samples."""
    settings = obj.livecanvas
    fallback = float(settings.stroke.angle)
    count = len(particles["triangle"])
    if len(settings.references) == 0:
        return np.full(count, fallback)
    index = int(min(max(round(float(settings.reference_index)), 0), len(settings.references) - 1))
    reference = settings.references[index]
    if reference.kind == "COLOR":
        return np.full(count, fallback)
    signature = reference_signature(reference, rest.mesh)
    key = (particles_key, signature, fallback)
    cached = _angle_cache.get(key)
    if cached is not None:
        return cached
    loop_uv = loop_uvs(rest.mesh, reference.uv_map)
    uv = ref_math.barycentric_uv(loop_uv, rest.triangle_loops, particles["triangle"], particles["barycentric"])
    if reference.kind == "IMAGE":
        pixels, _ = image_pixels(reference.image)
        if pixels is None:
            problems.missing(f"object '{obj.name}': its reference has no image to follow; using the fixed angle")
            return np.full(count, fallback)
        step = 1.0 / max(pixels.shape[:2])
        sample = lambda at: ref_math.luminance(ref_math.sample_image_bilinear(pixels, at))  # noqa: E731
    else:
        step = 1.0 / 512.0
        sample = lambda at: ref_math.luminance(ref_math.sample_gradient(  # noqa: E731
            reference.kind, at, reference.color, reference.color_b, reference.gradient_start, reference.gradient_end))
    du, dv = np.array([step, 0.0]), np.array([0.0, step])
    g_uv = np.stack([sample(uv + du) - sample(uv - du), sample(uv + dv) - sample(uv - dv)], axis=1) / (2 * step)
    # Gradients carry by the transpose of the rest → UV map of each particle's triangle.
    vertex_uv = np.zeros((len(rest.xy), 2))
    vertex_uv[rest.triangles.ravel()] = loop_uv[rest.triangle_loops.ravel()]
    a = native().triangle_jacobians(rest.xy, vertex_uv, rest.triangles)[particles["triangle"]]
    g = np.stack([a[:, 0] * g_uv[:, 0] + a[:, 2] * g_uv[:, 1], a[:, 1] * g_uv[:, 0] + a[:, 3] * g_uv[:, 1]], axis=1)
    magnitude = np.hypot(g[:, 0], g[:, 1])
    angles = np.where(magnitude > 1e-6, np.arctan2(g[:, 1], g[:, 0]) + np.pi / 2, fallback)
    if len(_angle_cache) >= MAX_SAMPLE_SETS:
        _angle_cache.pop(next(iter(_angle_cache)))
    _angle_cache[key] = angles
    return angles

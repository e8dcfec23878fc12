"""Background references (thesis §3.1 items 10–11): where strokes take their colour from.

Pure numpy, no bpy: the add-on reads images and UV maps into arrays and this module samples
them. Colours are linear RGBA throughout; a reference is sampled once per particle and then
only blended, so colours stay put on the drawing as it moves.
"""
import numpy as np

from .errors import LiveCanvasError

# What a missing or unreadable image shows: loud on purpose, so it is noticed in a preview.
PLACEHOLDER_COLOR = (1.0, 0.0, 1.0, 1.0)


def _srgb_decoded(v):
    return v / 12.92 if v <= 0.04045 else ((v + 0.055) / 1.055) ** 2.4


# Each 8-bit code's linear value, worked out one scalar at a time: numpy's vectorised power
# rounds some values one unit in the last place apart depending on where its temporaries lie in
# memory, and a reference must decode to the same bits in every frame and on every machine.
SRGB_BYTE_TO_LINEAR = np.array([_srgb_decoded(code / 255.0) for code in range(256)], dtype=np.float32)


def srgb_to_linear(values):
    """The sRGB transfer function inverted (IEC 61966-2-1), for 8-bit images Blender hands
    over still encoded; values that are bytes (k / 255, however Blender rounded the division)
    decode through the table above."""
    v = np.asarray(values, dtype=np.float32)
    codes = np.rint(v * np.float32(255.0))
    if (np.all(np.abs(codes * np.float32(1.0 / 255.0) - v) <= 1e-6)
            and codes.min(initial=0) >= 0 and codes.max(initial=0) <= 255):
        return SRGB_BYTE_TO_LINEAR[codes.astype(np.uint8)]
    return np.vectorize(_srgb_decoded, otypes=[np.float64])(v.astype(np.float64)).astype(np.float32)


def sample_image_bilinear(pixels, uv):
    """Bilinear samples of an image at UVs.

    pixels  (H, W, 4) float32 linear RGBA, row 0 at the bottom (Blender's order)
    uv      (N, 2) texture coordinates: (0, 0) the bottom-left corner of the image, (1, 1) the
            top-right; outside [0, 1] the edge pixels extend (clamp), as a reference does not tile
    Returns (N, 4) float32.
    """
    pixels = np.asarray(pixels, dtype=np.float32)
    if pixels.ndim != 3 or pixels.shape[2] != 4 or pixels.shape[0] < 1 or pixels.shape[1] < 1:
        raise LiveCanvasError("a reference image needs pixels of shape (H, W, 4)")
    height, width = pixels.shape[:2]
    uv = np.asarray(uv, dtype=np.float64).reshape(-1, 2)
    # Pixel centres sit at (i + 0.5) / W.
    x = np.clip(uv[:, 0] * width - 0.5, 0.0, width - 1.0)
    y = np.clip(uv[:, 1] * height - 0.5, 0.0, height - 1.0)
    x0 = np.minimum(np.floor(x).astype(np.int64), width - 1)
    y0 = np.minimum(np.floor(y).astype(np.int64), height - 1)
    x1, y1 = np.minimum(x0 + 1, width - 1), np.minimum(y0 + 1, height - 1)
    fx, fy = (x - x0)[:, None], (y - y0)[:, None]
    top = pixels[y0, x0] * (1 - fx) + pixels[y0, x1] * fx
    bottom = pixels[y1, x0] * (1 - fx) + pixels[y1, x1] * fx
    return (top * (1 - fy) + bottom * fy).astype(np.float32)


def sample_gradient(kind, uv, color_a, color_b, start, end):
    """A linear or radial gradient from color_a to color_b.

    kind    'LINEAR': colour a at `start`, b at `end`, constant beyond;
            'RADIAL': a at `start` (the centre), b at distance |end − start| and beyond
    uv      (N, 2) coordinates the gradient is laid out in (the reference's UV map)
    """
    uv = np.asarray(uv, dtype=np.float64).reshape(-1, 2)
    start, end = np.asarray(start, dtype=np.float64), np.asarray(end, dtype=np.float64)
    axis = end - start
    length2 = float(axis @ axis)
    if length2 <= 0.0:
        raise LiveCanvasError("a gradient needs its start and end at different places")
    if kind == "LINEAR":
        t = (uv - start) @ axis / length2
    elif kind == "RADIAL":
        t = np.linalg.norm(uv - start, axis=1) / np.sqrt(length2)
    else:
        raise LiveCanvasError(f"unknown gradient kind '{kind}'")
    t = np.clip(t, 0.0, 1.0)[:, None]
    a, b = np.asarray(color_a, dtype=np.float64), np.asarray(color_b, dtype=np.float64)
    return ((1 - t) * a + t * b).astype(np.float32)


def blend_by_index(samples, index):
    """The colours a reference selector picks: `samples` is a list of (N, 4) arrays, one per
    reference; `index` an animatable float. Whole values pick one reference; a fractional one
    blends its two neighbours linearly (linear light, as the samples are); out-of-range values
    clamp to the first or last."""
    if not samples:
        raise LiveCanvasError("no references to blend")
    last = len(samples) - 1
    index = min(max(float(index), 0.0), float(last))
    low = int(np.floor(index))
    t = index - low
    if t == 0.0 or low == last:
        return samples[low]
    return ((1.0 - t) * samples[low] + t * samples[low + 1]).astype(np.float32)


def luminance(rgba):
    """Rec. 709 relative luminance of linear RGB (what 'tone' means for stippling and tone-
    weighted particles); alpha-weighted so that an empty part of an image reads as paper."""
    rgba = np.asarray(rgba, dtype=np.float32)
    y = rgba[..., 0] * 0.2126 + rgba[..., 1] * 0.7152 + rgba[..., 2] * 0.0722
    return y * rgba[..., 3] + (1.0 - rgba[..., 3])


def darkness(rgba):
    """0 for white (or empty), 1 for black."""
    return np.clip(1.0 - luminance(rgba), 0.0, 1.0).astype(np.float32)


def fit_uv(points, bounds_min, bounds_max, alignment, image_aspect=1.0):
    """Texture coordinates placing a box [bounds_min, bounds_max] (2D) on an image.

    alignment  'STRETCH': the box fills the image (aspect ignored);
               'FIT': the box fits inside the image, centred, aspect kept;
               'FILL': the box covers the image, centred, aspect kept (parts fall outside)
    image_aspect  image width / height
    """
    points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    lo, hi = np.asarray(bounds_min, dtype=np.float64), np.asarray(bounds_max, dtype=np.float64)
    size = hi - lo
    if np.any(size <= 0):
        raise LiveCanvasError("cannot project a reference onto something with no width or height")
    uv = (points - lo) / size
    if alignment == "STRETCH":
        return uv
    box_aspect = size[0] / size[1]
    ratio = box_aspect / image_aspect  # > 1: the box is relatively wider than the image
    if alignment == "FIT":
        scale = np.array([1.0, 1.0 / ratio]) if ratio > 1 else np.array([ratio, 1.0])
    elif alignment == "FILL":
        scale = np.array([ratio, 1.0]) if ratio > 1 else np.array([1.0, 1.0 / ratio])
    else:
        raise LiveCanvasError(f"unknown alignment '{alignment}'")
    return (uv - 0.5) * scale + 0.5


def barycentric_uv(loop_uv, triangle_loops, triangle, barycentric):
    """UVs of particles from per-loop UVs.

    loop_uv         (L, 2) the UV map's values, one per mesh loop
    triangle_loops  (F, 3) loop indices of each loop triangle
    triangle, barycentric  the particles' (P,) triangles and (P, 3) coordinates
    """
    corners = np.asarray(loop_uv, dtype=np.float64)[np.asarray(triangle_loops)[triangle]]  # (P, 3, 2)
    return np.einsum("pk,pkd->pd", np.asarray(barycentric, dtype=np.float64), corners)

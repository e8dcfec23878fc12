"""Stamp and paper textures: the ones LiveCanvas ships (textures/*.png, made by
scripts/make_textures.py, loaded with OpenImageIO by the native library) and the snapshot's
Blender images.

A texture is known by a name: "brush_round", …, or "image:<Image name>". Pixels are
premultiplied linear RGBA, row 0 at the bottom; native texture sets (with their mipmaps) are
built once per combination of textures and kept.
"""
import os

import numpy as np

from .. import native
from ..core import work_counts
from ..core.errors import LiveCanvasError
from .cache import BoundedCache

SHIPPED = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "textures")
BRUSHES = {"ROUND": "brush_round", "FLAT": "brush_flat", "SPLATTER": "brush_splatter"}

_pixels = BoundedCache("texture pixels", max_bytes=512 << 20)  # name → (content key, pixels)
# (name, content key)… → native TextureSet; its mipmaps hold about 4/3 of its textures' bytes.
_sets = BoundedCache("texture sets", max_bytes=1 << 30, max_entries=32,
                     size=lambda entry: int(4 / 3 * sum(p.nbytes for p in entry[1])))


def _load(name, images):
    if name.startswith("image:"):
        image = images.get(name[len("image:"):])
        if image is None:
            raise LiveCanvasError(f"the image '{name[6:]}' has no pixels (is its file missing?)")
        cached = _pixels.get(name)
        if cached is not None and cached[0] == image.content:
            return cached
        work_counts.note("load texture")
        premultiplied = image.pixels.copy()
        premultiplied[:, :, :3] *= premultiplied[:, :, 3:4]
        return _pixels.put(name, (image.content, premultiplied))
    cached = _pixels.get(name)
    if cached is None:
        work_counts.note("load texture")
        path = os.path.join(SHIPPED, name + ".png")
        try:
            cached = _pixels.put(name, (name, native.module().load_texture(path)))
        except ValueError as error:
            raise LiveCanvasError(str(error)) from None
    return cached


def content_key(name, images):
    """What a texture's pixels are made from (changes when an image's pixels do)."""
    return _load(name, images)[0]


def pixels(name, images):
    """(H, W, 4) float32 premultiplied linear pixels of a texture."""
    return _load(name, images)[1]


def texture_set(names, images):
    """The native TextureSet (mipmapped) of these textures, in this order."""
    loaded = [_load(n, images) for n in names]
    key = tuple((n, content) for n, (content, _) in zip(names, loaded))
    cached = _sets.get(key)
    if cached is None:
        work_counts.note("mipmap textures")
        arrays = [np.ascontiguousarray(p) for _, p in loaded]
        cached = _sets.put(key, (native.module().TextureSet(arrays), arrays))
    return cached[0]


def brush_name(stroke, images, problems, owner):
    """The texture name of a style's brush settings. A brush image without pixels (its file
    missing) stamps the Round brush instead and says so, as a missing reference does."""
    if stroke.brush == "IMAGE":
        if stroke.brush_image is None:
            raise LiveCanvasError("the brush is set to Image but no brush image is chosen")
        if images.get(stroke.brush_image) is None:
            problems.missing(f"object '{owner}': the brush image '{stroke.brush_image}' has no pixels "
                             "(is its file missing?)", "stamping the Round brush")
            return BRUSHES["ROUND"]
        return "image:" + stroke.brush_image
    return BRUSHES[stroke.brush]

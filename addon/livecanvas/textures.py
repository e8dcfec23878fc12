"""Stamp and paper textures: the ones LiveCanvas ships (textures/*.png, made by
scripts/make_textures.py, loaded with OpenImageIO by the native library) and any Blender image.

A texture is known by a name: "brush_round", …, or "image:<Image name>". Pixels are
premultiplied linear RGBA, row 0 at the bottom; native texture sets (with their mipmaps) are
built once per combination of names and cached.
"""
import os

import numpy as np

from . import references
from .core.errors import LiveCanvasError
from .engine import native

SHIPPED = os.path.join(os.path.dirname(os.path.abspath(__file__)), "textures")
BRUSHES = {"ROUND": "brush_round", "FLAT": "brush_flat", "SPLATTER": "brush_splatter"}

_pixels = {}  # name → (content key, (H, W, 4) float32 premultiplied)
_sets = {}    # tuple of (name, content key) → native TextureSet


def clear_caches():
    _pixels.clear()
    _sets.clear()


def _load(name):
    if name.startswith("image:"):
        import bpy

        image = bpy.data.images.get(name[len("image:"):])
        pixels, content = references.image_pixels(image)
        if pixels is None:
            raise LiveCanvasError(f"the brush image '{name[6:]}' has no pixels to stamp")
        cached = _pixels.get(name)
        if cached is not None and cached[0] == content:
            return cached
        premultiplied = pixels.copy()
        premultiplied[:, :, :3] *= premultiplied[:, :, 3:4]
        _pixels[name] = (content, premultiplied)
        return _pixels[name]
    cached = _pixels.get(name)
    if cached is None:
        path = os.path.join(SHIPPED, name + ".png")
        try:
            cached = (name, native().load_texture(path))
        except ValueError as error:
            raise LiveCanvasError(str(error)) from None
        _pixels[name] = cached
    return cached


def content_key(name):
    """What a texture's pixels are made from (changes when an image's pixels do)."""
    return _load(name)[0]


def pixels(name):
    """(H, W, 4) float32 premultiplied linear pixels of a texture."""
    return _load(name)[1]


def texture_set(names):
    """The native TextureSet (mipmapped) of these textures, in this order."""
    loaded = [_load(n) for n in names]
    key = tuple((n, content) for n, (content, _) in zip(names, loaded))
    cached = _sets.get(key)
    if cached is None:
        if len(_sets) >= 32:
            _sets.pop(next(iter(_sets)))
        cached = _sets[key] = native().TextureSet([np.ascontiguousarray(p) for _, p in loaded])
    return cached


def brush_name(stroke_settings):
    if stroke_settings.brush == "IMAGE":
        if stroke_settings.brush_image is None:
            raise LiveCanvasError("the brush is set to Image but no brush image is chosen")
        return "image:" + stroke_settings.brush_image.name
    return BRUSHES[stroke_settings.brush]

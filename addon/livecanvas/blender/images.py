"""Blender images → frame.snapshot.ImageData: linear straight-alpha float pixels, row 0 at the
bottom, kept until the image changes."""
import hashlib

import numpy as np

from ..core import memory_budget
from ..core import references as ref_math
from ..core import work_counts
from ..frame.cache import BoundedCache
from ..frame.snapshot import ImageData

# image pointer → (signature, ImageData, raw). raw: the pixels as Blender gave them, kept for a
# painted byte image only, so that its next read is compared before it is decoded. A file load
# may give an old address to another image with other pixels: the invalidation path clears this
# on load (blender/invalidation.py).
_images = BoundedCache("images", max_bytes=2 << 30,
                       size=lambda entry: entry[1].pixels.nbytes + (entry[2].nbytes if entry[2] is not None else 0))


def image_data(image):
    """The ImageData of a Blender image, or None when it has no pixels (a missing file, a
    broken one). A painted (dirty) image has no change counter Python can see, so it is read
    again every time and compared with the last read; when it changed, its content is a digest
    of its pixels."""
    width, height = image.size
    if width * height == 0 or not image.has_data:
        try:  # touching the pixels makes Blender load the file, if it can
            len(image.pixels)
        except RuntimeError:
            return None
        width, height = image.size
        if width * height == 0 or not image.has_data:
            return None
    signature = (image.name, image.filepath_raw, image.source, width, height, image.is_float,
                 image.colorspace_settings.name, image.alpha_mode,
                 image.packed_file.size if image.packed_file else 0)
    cached = _images.get(image.as_pointer())
    if cached is not None and cached[0] == signature and not image.is_dirty:
        return cached[1]
    memory_budget.check_image(width, height, image.name)
    work_counts.note("read image")
    flat = np.empty(width * height * 4, dtype=np.float32)
    image.pixels.foreach_get(flat)
    # Byte images come encoded; blending and tone want linear light.
    encoded = not image.is_float and image.colorspace_settings.name == "sRGB"
    if cached is not None and cached[0] == signature:
        last = cached[2] if encoded else cached[1].pixels.reshape(-1)
        if last is not None and np.array_equal(last, flat):
            # A painted image whose pixels did not change since the last read (every frame of
            # a scrub or a drag): the same data, so nothing to decode, no digest to make, and
            # every cache keyed by its content still holds.
            return cached[1]
    raw = flat.copy() if encoded and image.is_dirty else None
    pixels = flat.reshape(height, width, 4)
    if encoded:
        work_counts.note("decode image")
        pixels[:, :, :3] = ref_math.srgb_to_linear(pixels[:, :, :3])
    content = repr(signature)
    if image.is_dirty:
        work_counts.note("hash image")
        content += " " + hashlib.blake2b(pixels.tobytes(), digest_size=16).hexdigest()
    pixels.flags.writeable = False  # shared by every snapshot until the image changes
    data = ImageData(image.name, pixels, content, image.colorspace_settings.name)
    _images.put(image.as_pointer(), (signature, data, raw))
    return data


def read_images(found):
    """{name: ImageData or None} for the images a snapshot's settings name (name → bpy Image)."""
    return {name: image_data(image) for name, image in found.items()}

"""The paper under the strokes: the paper colour times the paper texture's grain, tiled over
the frame in screen space."""
import numpy as np

from ..core import work_counts
from ..core.errors import LiveCanvasError
from . import textures
from .buffers import mapped_array
from .cache import BoundedCache

# A render's frames all share one paper; the viewport has its own size: two at a time.
_papers = BoundedCache("paper", max_bytes=1 << 30, max_entries=2)


def paper_texture(paper, images):
    """The texture name of the paper settings (see textures.py), or None for plain paper: also
    for a paper image without pixels, which missing_paper_image reports."""
    if paper.paper_texture == "NONE" or paper.paper_strength <= 0.0:
        return None
    if paper.paper_texture == "GRAIN":
        return "paper_grain"
    if paper.paper_image is None:
        raise LiveCanvasError("the paper texture is set to Image but no paper image is chosen")
    return "image:" + paper.paper_image if images.get(paper.paper_image) is not None else None


def missing_paper_image(paper, images, problems):
    """Says (or with Strict References, stops the frame) when the paper image has no pixels."""
    if (paper is not None and paper.paper_texture == "IMAGE" and paper.paper_strength > 0.0
            and paper.paper_image is not None and images.get(paper.paper_image) is None):
        problems.missing(f"the paper image '{paper.paper_image}' has no pixels (is its file missing?)",
                         "the paper is plain")


def paper_image(paper, width, height, images):
    """(H, W, 4) float32 opaque paper for the scene's paper settings (frame.snapshot.Settings).
    Made once for a given look and size and shared by every frame with it, so read-only."""
    texture = paper_texture(paper, images)
    color = tuple(float(c) for c in paper.paper_color[:3])
    key = (color, width, height, texture, textures.content_key(texture, images) if texture else None,
           float(paper.paper_scale), float(paper.paper_strength))
    cached = _papers.get(key)
    if cached is not None:
        return cached
    work_counts.note("build paper")
    image = mapped_array((height, width, 4))  # see buffers.py: kept frames live in maps of their own
    image[:, :, :3] = np.asarray(color, np.float32)
    image[:, :, 3] = 1.0
    if texture is not None:
        image[:, :, :3] *= _grain(textures.pixels(texture, images), paper, width, height)[:, :, None]
    image.flags.writeable = False
    return _papers.put(key, image)


def _grain(tex, paper, width, height):
    """(H, W) grain factor of a paper texture around 1, tiled over the frame in screen space."""
    grey = tex[:, :, 0] * 0.2126 + tex[:, :, 1] * 0.7152 + tex[:, :, 2] * 0.0722
    grey = grey / max(float(grey.mean()), 1e-6)  # around 1, so the paper keeps its colour on average
    scale = max(paper.paper_scale, 1e-3)
    ys = (np.floor(np.arange(height) * scale).astype(np.int64)) % grey.shape[0]
    xs = (np.floor(np.arange(width) * scale).astype(np.int64)) % grey.shape[1]
    grain = grey[ys][:, xs]
    strength = float(paper.paper_strength)
    return np.clip(1.0 - strength + strength * grain, 0.0, 2.0).astype(np.float32)


def release():
    _papers.clear()

"""What a style asks the native rasterisers to draw, in order. Pure data: a style builds a list
of these for an object and a frame; compose.py runs them. All positions are in pixels (x right,
y up, row 0 at the bottom) and all colours premultiplied linear RGBA.
"""
from dataclasses import dataclass

import numpy as np


@dataclass
class Faces:
    pixels: np.ndarray     # (V, 2)
    triangles: np.ndarray  # (F, 3) int32
    colors: np.ndarray     # (F, 4) float32


@dataclass
class Dots:
    centers: np.ndarray  # (N, 2)
    radii: np.ndarray    # (N,)
    colors: np.ndarray   # (N, 4) float32


@dataclass
class Lines:
    a: np.ndarray       # (N, 2)
    b: np.ndarray       # (N, 2)
    widths: np.ndarray  # (N,)
    colors: np.ndarray  # (N, 4) float32


@dataclass
class Stamps:
    centers: np.ndarray        # (N, 2)
    axes: np.ndarray           # (N, 4): u = (ux, uy), v = (vx, vy); the stamp covers centre + s u + t v, s, t in [-½, ½]
    colors: np.ndarray         # (N, 4) float32 tint
    texture_index: np.ndarray  # (N,) int32 into textures
    textures: tuple            # texture names (see textures.py), one per index


@dataclass
class Strokes:
    points: np.ndarray  # (P, 2)
    widths: np.ndarray  # (P,) full width at each point
    first: np.ndarray   # (S + 1,) int32 offsets: stroke k is points[first[k]:first[k + 1]]
    colors: np.ndarray  # (S, 4) float32


@dataclass
class Blend:
    """Several lists of draw calls, each drawn into a layer of its own, the layers mixed by their
    weights (weights summing to 1) and the mix composited over the frame once: an exact
    cross-fade between two pictures of one object, e.g. its plans for two references."""
    layers: list  # [(list of draw calls, weight)]


def count(call):
    """How many primitives a draw call holds (for statistics and the scaling benchmark)."""
    if isinstance(call, Blend):
        return sum(count(c) for calls, _ in call.layers for c in calls)
    if isinstance(call, Faces):
        return len(call.triangles)
    if isinstance(call, Strokes):
        return len(call.first) - 1
    if isinstance(call, Lines):
        return len(call.widths)
    if isinstance(call, Dots):
        return len(call.radii)
    return len(call.centers)

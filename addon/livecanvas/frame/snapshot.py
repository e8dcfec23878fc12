"""What one frame is made from, as plain data: numpy arrays, small dataclasses and `Settings`
(a PropertyGroup's values by the same attribute names). blender/snapshot.py reads a scene into
a FrameSnapshot once; everything in frame/ works from it alone, so a saved snapshot renders
the same bytes without Blender (frame/snapshot_file.py).
"""
import hashlib
from dataclasses import dataclass, field
from typing import Optional

import numpy as np


class Settings:
    """A PropertyGroup's values read once: numbers, strings, tuples for vectors, nested Settings
    for pointer groups, lists of Settings for collections, and ID data by name (or None)."""

    def __init__(self, **values):
        self.__dict__.update(values)

    def __repr__(self):
        return f"Settings({', '.join(sorted(self.__dict__))})"

    def __eq__(self, other):
        return isinstance(other, Settings) and self.to_dict() == other.to_dict()

    def to_dict(self):
        def plain(value):
            if isinstance(value, Settings):
                return value.to_dict()
            if isinstance(value, (list, tuple)):
                return [plain(v) for v in value]
            return value

        return {name: plain(value) for name, value in self.__dict__.items()}

    @classmethod
    def from_dict(cls, values):
        def settings(value):
            if isinstance(value, dict):
                return cls.from_dict(value)
            if isinstance(value, list):
                # Vectors come back as tuples (as read from Blender), collections as lists.
                items = [settings(v) for v in value]
                return items if any(isinstance(v, Settings) for v in items) or not items else tuple(items)
            return value

        return cls(**{name: settings(value) for name, value in values.items()})


@dataclass
class ImageData:
    """A Blender image's pixels: (H, W, 4) float32 linear, straight alpha, row 0 at the bottom
    (sRGB byte images already decoded). `content` changes whenever the pixels can have."""
    name: str
    pixels: np.ndarray
    content: str
    colorspace: str


@dataclass
class RestMesh:
    """The original mesh in its rest pose (the Basis shape key where there is one): what
    particles are born on and plans are located on."""
    mesh_name: str
    positions: np.ndarray        # (V, 3) float32, Blender's own type
    triangles: np.ndarray        # (F, 3) int32 vertex indices
    triangle_loops: np.ndarray   # (F, 3) int32 loop indices (for UVs)
    uv_maps: dict = field(default_factory=dict)  # UV map name → (L, 2) float64 per-loop UVs
    xy: np.ndarray = field(init=False, repr=False)
    digest: bytes = field(init=False, repr=False)

    def __post_init__(self):
        self.xy = np.ascontiguousarray(self.positions[:, :2], dtype=np.float64)
        digest = hashlib.blake2b(digest_size=16)
        digest.update(self.xy.tobytes())
        digest.update(self.triangles.tobytes())
        self.digest = digest.digest()


@dataclass
class Deformation:
    """Handles at this frame: the deformer is solved from these and the rest pose."""
    identity: int           # which object (a cache slot; the content is checked on every use)
    signature: tuple        # what the precomputed deformer depends on besides the rest pose
    handle_sets: list       # [(n,) int32 vertex indices] per handle
    affines: np.ndarray     # (H, 2, 3) float64 handle maps rest → now, in the object's local XY


@dataclass
class ObjectSnapshot:
    name: str               # the object's name, for messages
    item_name: str          # its name in the draw order (instances: "name[random id]")
    pass_index: int
    settings: Settings      # obj.livecanvas, this frame's (animated) values
    model: np.ndarray       # (4, 4) float64 instance matrix
    points: np.ndarray      # (V, 3) float64 evaluated vertex positions
    triangles: np.ndarray   # (F, 3) int32 evaluated triangles
    rest: Optional[RestMesh] = None
    deformation: Optional[Deformation] = None
    frame: Optional[int] = None  # the frame its drawing shows (on holds), else the snapshot's


@dataclass
class FrameSnapshot:
    frame: int
    width: int
    height: int
    view: np.ndarray        # (4, 4) float64 world → view
    projection: np.ndarray  # (4, 4) float64 view → clip
    samples: int            # coverage samples per pixel side of FACES
    threads: int
    strict_references: bool
    paper: Optional[Settings]  # the scene's paper settings, None for a transparent film
    objects: list = field(default_factory=list)
    images: dict = field(default_factory=dict)  # image name → ImageData, or None (no pixels)
    left_out: list = field(default_factory=list)  # why objects were not read (the viewport's skip_failed)

#!/usr/bin/env python3
"""Makes the textures LiveCanvas ships (addon/livecanvas/textures/*.png): brushes, sand and
paper, generated here from seeded noise so that they are the project's own and can be
regenerated at will. 8-bit sRGB PNGs with straight alpha; every brush fades to transparent at
its border so stamps have soft edges.

Usage: make_textures.py [OUT_DIR]
"""
import os
import struct
import sys
import zlib

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def write_rgba_png(path, rgba):
    """rgba: (H, W, 4) floats in [0, 1], already sRGB-encoded colour, row 0 at the TOP."""
    data = (np.clip(rgba, 0, 1) * 255 + 0.5).astype(np.uint8)
    h, w = data.shape[:2]
    raw = b"".join(b"\x00" + data[y].tobytes() for y in range(h))

    def chunk(tag, body):
        return struct.pack(">I", len(body)) + tag + body + struct.pack(">I", zlib.crc32(tag + body) & 0xFFFFFFFF)

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def smooth_noise(rng, size, scale):
    """Value noise: random values on a coarse grid, bilinearly upsampled (tileable)."""
    cells = max(2, size // scale)
    grid = rng.random((cells, cells))
    t = np.arange(size) * cells / size
    i0 = np.floor(t).astype(int) % cells
    i1 = (i0 + 1) % cells
    f = t - np.floor(t)
    f = f * f * (3 - 2 * f)
    rows = grid[i0] * (1 - f)[:, None] + grid[i1] * f[:, None]
    return rows[:, i0] * (1 - f)[None, :] + rows[:, i1] * f[None, :]


def coords(size):
    y, x = (np.mgrid[0:size, 0:size] + 0.5) / size * 2 - 1
    return x, y


def brush_round(rng, size=64):
    x, y = coords(size)
    r = np.hypot(x, y)
    alpha = np.clip((1 - r) / 0.35, 0, 1) ** 1.5 * (0.85 + 0.15 * smooth_noise(rng, size, 8))
    return np.dstack([np.ones((size, size, 3)), alpha])


def brush_flat(rng, size=64):
    """Bristle streaks along x; soft ends."""
    x, y = coords(size)
    bristles = smooth_noise(rng, size, 2)[:, :1].repeat(size, axis=1) ** 0.6  # constant along x
    ends = np.clip((1 - np.abs(x)) / 0.3, 0, 1) * np.clip((1 - np.abs(y)) / 0.2, 0, 1)
    alpha = ends * (0.35 + 0.65 * bristles) * (0.8 + 0.2 * smooth_noise(rng, size, 6))
    return np.dstack([np.ones((size, size, 3)), alpha])


def brush_splatter(rng, size=64):
    x, y = coords(size)
    r = np.hypot(x, y)
    broken = smooth_noise(rng, size, 4) > 0.45
    alpha = np.clip((0.95 - r) / 0.25, 0, 1) * broken * (0.7 + 0.3 * smooth_noise(rng, size, 3))
    return np.dstack([np.ones((size, size, 3)), alpha])


def sand(rng, dark, size=64):
    """Grains: small round specks of sand colours on a transparent ground."""
    x, y = coords(size)
    rgba = np.zeros((size, size, 4))
    palette = (np.array([[0.35, 0.27, 0.18], [0.28, 0.22, 0.16], [0.42, 0.33, 0.22]]) if dark
               else np.array([[0.93, 0.86, 0.70], [0.88, 0.80, 0.62], [0.97, 0.92, 0.80]]))
    for _ in range(60):
        cx, cy = rng.uniform(-0.8, 0.8, 2)
        if np.hypot(cx, cy) > 0.8:
            continue
        radius = rng.uniform(0.04, 0.09)
        cover = np.clip((radius - np.hypot(x - cx, y - cy)) / 0.03, 0, 1)
        colour = palette[rng.integers(len(palette))]
        rgba[:, :, :3] = rgba[:, :, :3] * (1 - cover[..., None]) + colour * cover[..., None]
        rgba[:, :, 3] = np.maximum(rgba[:, :, 3], cover)
    return rgba


def paper_grain(rng, size=256):
    """A tileable grey grain: fibres plus fine noise, around mid grey (multiplied in)."""
    g = 0.6 * smooth_noise(rng, size, 32) + 0.3 * smooth_noise(rng, size, 6) + 0.1 * rng.random((size, size))
    g = 0.75 + 0.25 * (g - g.min()) / (g.max() - g.min())
    return np.dstack([g, g, g, np.ones((size, size))])


def tile_square(size=32):
    """An opaque square with a one-texel transparent border (MOSAIC tiles)."""
    rgba = np.zeros((size, size, 4))
    rgba[1:-1, 1:-1] = 1.0
    return rgba


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "addon", "livecanvas", "textures")
    os.makedirs(out, exist_ok=True)
    rng = np.random.default_rng(20111215)  # fixed: the shipped files never change by accident
    textures = {
        "brush_round": brush_round(rng), "brush_flat": brush_flat(rng), "brush_splatter": brush_splatter(rng),
        "sand_dark": sand(rng, True), "sand_light": sand(rng, False), "paper_grain": paper_grain(rng),
        "tile_square": tile_square(),
    }
    for name, rgba in textures.items():
        write_rgba_png(os.path.join(out, name + ".png"), rgba)
    print(f"wrote {len(textures)} textures to {out}")


if __name__ == "__main__":
    main()

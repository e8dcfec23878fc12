#!/usr/bin/env python3
"""Writes the seed corpora of native/fuzz/corpus/: a few well-formed inputs per harness,
encoded as native/fuzz/fuzz_input.h reads them, so that each fuzzer starts from inputs that
reach deep into the code (a square that meshes, two that overlap, a bow-tie lasso, a valid
small picture of every format) instead of having to discover their shape.

    scripts/make_fuzz_seeds.py [--out native/fuzz/corpus]
"""
import argparse
import io
import os

from PIL import Image


class Seed:
    """Bytes in the order fuzz::Input reads them."""

    def __init__(self):
        self.data = bytearray()

    def byte(self, b):
        self.data.append(b & 0xFF)
        return self

    def flag(self, on):
        return self.byte(1 if on else 0)

    def range(self, lo, hi, value):
        assert lo <= value <= hi
        v = value - lo
        return self.byte(v >> 8).byte(v)

    def number(self, x, scale=16.0):
        """A grid value (kind byte below 200): x rounded to the nearest of 256 steps."""
        step = max(0, min(255, round(x * 128.0 / scale + 128.0)))
        return self.byte(0).range(0, 255, step)

    def points(self, pts, scale=16.0):
        for x, y in pts:
            self.number(x, scale).number(y, scale)
        return self


SQUARE = [(-4, -4), (4, -4), (4, 4), (-4, 4)]
OTHER = [(0, -2), (8, -2), (8, 6), (0, 6)]
BOWTIE = [(-4, -4), (4, 4), (4, -4), (-4, 4)]


def loops(seed, *loop_list):
    seed.range(0, 3, len(loop_list))
    for loop in loop_list:
        seed.range(0, 40, len(loop)).points(loop)
    return seed


def regions():
    yield "validate_square_with_hole", loops(Seed().range(0, 4, 0), SQUARE, [(-1, -1), (-1, 1), (1, 1), (1, -1)])
    mesh = loops(Seed().range(0, 4, 1), SQUARE)
    mesh.range(-2, 400, 60).number(1.0, 4.0).range(-1, 4, 2).byte(3).flag(False).flag(False).flag(False)
    yield "mesh_square", mesh
    union = loops(Seed().range(0, 4, 2), SQUARE)
    yield "union_two_squares", loops(union, OTHER).range(0, 2, 0)
    yield "lasso_bowtie", loops(Seed().range(0, 4, 3), BOWTIE).flag(False).flag(False)


def draw_calls():
    centres = [(4, 4), (10, 12), (15, 2)]
    for kind, name in enumerate(("dots", "lines", "stamps", "strokes", "faces", "composite")):
        s = Seed().range(0, 48, 16).range(0, 48, 16).range(-1, 3, 1).range(0, 24, 3).flag(True)
        s.range(0, 5, kind)
        if kind in (0, 1):
            s.points(centres, 64.0)
            if kind == 1:
                s.points([(12, 2), (3, 14), (8, 8)], 64.0)
            for _ in centres:
                s.number(3.0, 40.0 if kind == 0 else 20.0)
        elif kind == 2:
            s.range(0, 9, 4)
            for _ in range(4 * 4 * 4):
                s.byte(200)
            s.flag(False).points(centres, 64.0)
            for _ in centres:
                for v in (6, 0, 0, 6):
                    s.flag(True).number(v, 40.0)
            for _ in centres:
                s.range(-1, 1, 0)
        elif kind == 3:
            s.points(centres, 64.0)
            for _ in centres:
                s.number(2.0, 20.0)
            s.range(0, 4, 1).range(-1, 4, 3)
        elif kind == 4:
            s.points(centres, 64.0).range(0, 16, 1)
            for v in (0, 1, 2):
                s.range(-1, 3, v)
            s.range(0, 9, 2)
        for _ in range(12):  # colours (and the composite's pixels)
            s.byte(100).byte(180)
        yield name, s


def images():
    for what, name in enumerate(("alpha", "scissors", "mosaic", "painterly", "stipples")):
        s = Seed().range(0, 4, what).range(0, 40, 12).range(0, 40, 12)
        for j in range(12):
            for i in range(12):
                s.byte(0).byte(255 if (i - 6) ** 2 + (j - 6) ** 2 < 16 else 20)  # grey: a disc
        for _ in range(12 * 12):
            s.flag(True)  # opaque
        s.flag(False)  # no mask
        if what == 0:
            s.number(0.5, 1.0).number(0.5, 2.0)
        elif what == 1:
            s.flag(False).flag(False).number(-14, 24.0).number(-14, 24.0).range(0, 3, 1).number(-10, 24.0).number(-8, 24.0)
        elif what == 2:
            s.number(3.0, 8.0).range(-1, 5, 2).number(0.1, 1.0).byte(1)
        elif what == 3:
            s.range(0, 4, 2).number(4.0, 8.0).number(2.0, 8.0).number(0.1, 1.0).number(1.0, 2.0).number(1.0, 2.0)
            s.range(-1, 6, 2).range(-1, 12, 6).number(1.0, 1.0)
        else:
            s.range(-1, 6, 3).byte(1).flag(False).range(-1, 200, 40)
        yield name, s


def meshes():
    vertices = [(0, 0), (4, 0), (4, 4), (0, 4), (2, 2)]
    tris = [(0, 1, 4), (1, 2, 4), (2, 3, 4), (3, 0, 4)]
    for kind, name in enumerate(("arap", "tps", "feature")):
        s = Seed().range(0, 20, len(vertices)).points(vertices, 8.0).range(0, 24, len(tris))
        for t in tris:
            for v in t:
                s.range(-1, len(vertices), v)
        s.flag(True).range(0, 4, 2)
        for handle in ((0, 3), (1, 2)):
            s.range(0, 4, len(handle))
            for v in handle:
                s.range(-1, len(vertices), v)
        s.range(0, 2, kind).flag(False).flag(kind == 0).range(-1, 20, 10).flag(False)
        s.flag(False).flag(False).flag(False).flag(False).range(0, 3, 0).flag(False)
        for v in (1, 0, 0, 0, 1, 0, 1, 0, 0.5, 0, 1, 0):  # the two handles' maps
            s.number(v, 2.0)
        yield name, s
    s = Seed().range(0, 20, len(vertices)).points(vertices, 8.0).range(0, 24, len(tris))
    for t in tris:
        for v in t:
            s.range(-1, len(vertices), v)
    yield "particles", s.flag(False).range(-1, 300, 100).byte(5).flag(True)


def textures():
    picture = Image.new("RGBA", (6, 5))
    for j in range(5):
        for i in range(6):
            picture.putpixel((i, j), (40 * i, 50 * j, 128, 255 if i else 0))
    # The harness's format byte: png jpg exr tif bmp tga webp hdr gif.
    for index, (fmt, mode) in enumerate((("PNG", "RGBA"), ("JPEG", "RGB"), (None, None), ("TIFF", "RGBA"),
                                         ("BMP", "RGB"), ("TGA", "RGBA"), ("WEBP", "RGBA"), (None, None),
                                         ("GIF", "P"))):
        if fmt is None:
            continue  # no writer here for EXR or HDR: the fuzzer starts those from bytes
        buffer = io.BytesIO()
        picture.convert(mode).save(buffer, fmt)
        seed = Seed().byte(index)
        seed.data += buffer.getvalue()
        yield fmt.lower(), seed


HARNESSES = {"fuzz_regions": regions, "fuzz_draw_calls": draw_calls, "fuzz_images": images,
             "fuzz_meshes": meshes, "fuzz_textures": textures}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "native", "fuzz", "corpus"))
    args = parser.parse_args()
    for harness, make in HARNESSES.items():
        folder = os.path.join(args.out, harness)
        os.makedirs(folder, exist_ok=True)
        for name, seed in make():
            with open(os.path.join(folder, f"seed_{name}"), "wb") as f:
                f.write(bytes(seed.data))
        print(f"{harness}: {len(os.listdir(folder))} seeds")


if __name__ == "__main__":
    main()

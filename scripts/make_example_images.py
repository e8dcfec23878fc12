#!/usr/bin/env python3
"""The pictures of docs/examples.md, from the frames `make examples` rendered: for each example a
strip of frames side by side, and the Cheshire cat's six styles on one sheet (thesis fig. 4.4).

    scripts/make_example_images.py [--examples out/examples] [--out docs/images/examples]
"""
import argparse
import os
import sys

from PIL import Image

TILE = (400, 225)
# Which frames each strip shows (the morphs: image A, a third, two thirds, image B).
STRIPS = {
    "morph_tps_particles": (1, 19, 29, 48),
    "morph_feature_particles": (1, 19, 29, 48),
    "walking_dog_mesh": (1, 7, 13, 19),
    "morph_tps_sketchy": (1, 19, 29, 48),
    "morph_tps_mosaic": (1, 19, 29, 48),
    "morph_tps_halftone": (1, 19, 29, 48),
    "morph_feature_brush": (1, 19, 29, 48),
    "walking_dog": (1, 7, 13, 19),
    "walking_dog_sand": (1, 7, 13, 19),
    "cheshire_cat_sketchy": (1, 26, 34, 48),
    "bouncing_ball": (5, 9, 12, 17),
}
CHESHIRE_STYLES = ("mesh", "sketchy", "brush", "mosaic", "sand", "painterly")
CHESHIRE_FRAME = 16


def tile(examples, name, frame):
    path = os.path.join(examples, name, f"frame_{frame:04d}.png")
    if not os.path.exists(path):
        sys.exit(f"{path} is missing: run `make examples` first")
    return Image.open(path).convert("RGB").resize(TILE, Image.LANCZOS)


def sheet(tiles, columns):
    rows = (len(tiles) + columns - 1) // columns
    out = Image.new("RGB", (TILE[0] * columns, TILE[1] * rows), (255, 255, 255))
    for i, t in enumerate(tiles):
        out.paste(t, (TILE[0] * (i % columns), TILE[1] * (i // columns)))
    return out


def save(image, path):
    # 256 colours keep a strip near 200 KB in git, with no visible banding on these drawings.
    image.quantize(256, method=Image.MEDIANCUT, dither=Image.FLOYDSTEINBERG).save(path, optimize=True)
    print(f"wrote {path} ({os.path.getsize(path) // 1024} KB)")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--examples", default="out/examples")
    parser.add_argument("--out", default="docs/images/examples")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    for name, frames in STRIPS.items():
        save(sheet([tile(args.examples, name, f) for f in frames], len(frames)), os.path.join(args.out, name + ".png"))
    styles = [tile(args.examples, f"cheshire_cat_{s}", CHESHIRE_FRAME) for s in CHESHIRE_STYLES]
    save(sheet(styles, 3), os.path.join(args.out, "cheshire_cat_styles.png"))


if __name__ == "__main__":
    main()

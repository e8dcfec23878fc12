"""The style gallery of docs/styles.md: every style renders the test character
(blender_tests/character.py) bent by its tail handle, into docs/images/style_<name>.png, and
its coherence ratio (boil 1 against riding the mesh, see blender_tests/test_styles.py) is
written into the table between the coherence markers of docs/styles.md.

Run by `make docs-images`:
  blender -b --factory-startup --python scripts/make_style_gallery.py -- OUT_DIR DOCS_STYLES_MD
"""
import os
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "blender_tests"))
os.environ.setdefault("LIVECANVAS_TEST_TMP", tempfile.mkdtemp(prefix="livecanvas-gallery-"))

import bpy  # noqa: E402

import character  # noqa: E402
import harness  # noqa: E402
import test_styles  # noqa: E402  (its SETUP and coherence measurement; importing runs no tests)

STYLES = ("FACES", "DOTS", "SKETCHY", "BRUSH", "MOSAIC", "HALFTONE", "SAND", "PAINTERLY", "STIPPLE", "CONTOUR", "MESH")


def picture(style, out):
    harness.fresh_scene()
    if style in test_styles.SETUP or style in ("DOTS",):
        obj, tail = test_styles.styled(style)
    else:
        obj, tail = character.build(style)
    scene = bpy.context.scene
    scene.render.film_transparent = False
    scene.livecanvas.paper_texture = "GRAIN"
    scene.livecanvas.paper_strength = 0.35
    character.bend(tail, 0.35)
    bpy.context.view_layer.update()
    scene.render.image_settings.file_format = "PNG"
    scene.render.filepath = os.path.join(out, f"style_{style.lower()}.png")
    bpy.ops.render.render(write_still=True)


def main(out, styles_md):
    os.makedirs(out, exist_ok=True)
    for style in STYLES:
        picture(style, out)
    rows = ["| style | unexplained change, riding the mesh | with boil = 1 | ratio |", "|---|---|---|---|"]
    for style in STYLES:
        if style in ("FACES", "MESH"):
            continue
        harness.fresh_scene()
        ratio, errors = test_styles.coherence_ratio(style, with_errors=True)
        rows.append(f"| `{style}` | {errors[0]:.4f} | {errors[1]:.4f} | **{ratio:.1f}** |")
    with open(styles_md) as f:
        text = f.read()
    begin, end = "<!-- coherence:begin -->", "<!-- coherence:end -->"
    head, rest = text.split(begin)
    _, tail = rest.split(end)
    with open(styles_md, "w") as f:
        f.write(head + begin + "\n" + "\n".join(rows) + "\n" + end + tail)
    print("\n".join(rows))


main(sys.argv[sys.argv.index("--") + 1], sys.argv[sys.argv.index("--") + 2])

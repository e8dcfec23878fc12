"""The stroke styles (docs/styles.md): each turns an ObjectFrame into draw calls.

Every style obeys DESIGN.md §3: its strokes are defined in rest space — on particles born once
on the mesh, or on curves planned once on a reference and located on the mesh — and each
frame carries them by the deformed triangles' affine maps.
"""
from . import basic, brush, contour, halftone, mosaic, painterly, sand, sketchy, stipple

STYLES = {
    "FACES": basic.faces,
    "DOTS": basic.dots,
    "MESH": basic.mesh,
    "SKETCHY": sketchy.draw,
    "BRUSH": brush.draw,
    "MOSAIC": mosaic.draw,
    "HALFTONE": halftone.draw,
    "SAND": sand.draw,
    "PAINTERLY": painterly.draw,
    "STIPPLE": stipple.draw,
    "CONTOUR": contour.draw,
}

# Styles that need particles or planned strokes (the rest mesh must match the evaluated one).
NEEDS_REST = {name for name in STYLES if name not in ("FACES", "MESH")}


def draw_calls(style, frame):
    return STYLES[style](frame)

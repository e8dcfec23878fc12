"""Region loops from Blender objects: curves, Grease Pencil strokes and mesh boundaries.

Loops come back as (P, 2) float64 arrays in the plane the outline was drawn in, with the
matrix from that plane to the object's local space (core/planar.py planar_loops).
"""
import numpy as np

from ...core.boundary_loops import boundary_edges, chain_loops
from ...core.curves import flatten_bezier
from ...core.errors import LiveCanvasError
from ...core.lasso import close_lasso
from ...core.planar import planar_loops
from ... import native
from ..compat.gpencil import GPENCIL_TYPES, stroke_points

SOURCE_TYPES = {"CURVE", "MESH"} | GPENCIL_TYPES


def _spline_points(spline, resolution):
    if spline.type == "BEZIER":
        n = len(spline.bezier_points)
        arrays = {}
        for attr in ("co", "handle_left", "handle_right"):
            a = np.empty(n * 3, dtype=np.float64)
            spline.bezier_points.foreach_get(attr, a)
            arrays[attr] = a.reshape(-1, 3)
        return flatten_bezier(arrays["co"], arrays["handle_left"], arrays["handle_right"],
                              spline.resolution_u or resolution, cyclic=True)
    co = np.empty(len(spline.points) * 4, dtype=np.float64)  # POLY and NURBS: (x, y, z, w)
    spline.points.foreach_get("co", co)
    return co.reshape(-1, 4)[:, :3]


def curve_loops(obj):
    loops = []
    for index, spline in enumerate(obj.data.splines):
        points = _spline_points(spline, obj.data.resolution_u)
        loops.append(points)
    return loops


def mesh_loops(obj, mesh=None):
    mesh = mesh or obj.data
    co = np.empty(len(mesh.vertices) * 3, dtype=np.float64)
    mesh.vertices.foreach_get("co", co)
    co = co.reshape(-1, 3)
    edges = np.empty(len(mesh.edges) * 2, dtype=np.int64)
    mesh.edges.foreach_get("vertices", edges)
    starts = np.empty(len(mesh.polygons), dtype=np.int64)
    totals = np.empty(len(mesh.polygons), dtype=np.int64)
    mesh.polygons.foreach_get("loop_start", starts)
    mesh.polygons.foreach_get("loop_total", totals)
    loop_vertices = np.empty(len(mesh.loops), dtype=np.int64)
    mesh.loops.foreach_get("vertex_index", loop_vertices)
    try:
        chains = chain_loops(boundary_edges(edges.reshape(-1, 2), starts, totals, loop_vertices))
    except LiveCanvasError as error:
        raise LiveCanvasError(f"mesh '{obj.name}': {error}") from None
    return [co[chain] for chain in chains]


def gpencil_loops(obj, layer="", stroke=-1):
    """The strokes of the current frame (of `layer` only, when named; only its stroke number
    `stroke` when that is not -1) with 3 or more points."""
    strokes = stroke_points(obj, layer)
    where = f"layer '{layer}' of Grease Pencil '{obj.name}'" if layer else f"Grease Pencil '{obj.name}'"
    if stroke >= 0:
        if stroke >= len(strokes):
            raise LiveCanvasError(f"{where} has {len(strokes)} strokes on its current frame; stroke {stroke + 1} "
                                  "is gone")
        strokes = strokes[stroke:stroke + 1]
    strokes = [s for s in strokes if len(s) >= 3]
    if not strokes:
        raise LiveCanvasError(f"{where} has no strokes with 3 or more points on its current frame")
    return strokes


_KINDS = {"CURVE": "curve", "MESH": "mesh"}


def source_loops(obj, layer="", stroke=-1):
    """The (N, 3) loops of a source object in its local space; or LiveCanvasError saying why it
    is not a region. `layer` and `stroke` pick Grease Pencil strokes (see gpencil_loops)."""
    if obj is None:
        raise LiveCanvasError("no active object: select a curve, Grease Pencil or mesh")
    if obj.type == "CURVE":
        loops = curve_loops(obj)
    elif obj.type == "MESH":
        loops = mesh_loops(obj)
    elif obj.type in GPENCIL_TYPES:
        loops = gpencil_loops(obj, layer, stroke)
    else:
        raise LiveCanvasError(
            f"'{obj.name}' is a {obj.type.lower()}; a region comes from a curve, Grease Pencil or mesh")
    if not loops:
        raise LiveCanvasError(f"'{obj.name}' has no closed outline to mesh")
    return loops


def source_name(obj):
    return f"{_KINDS.get(obj.type, 'Grease Pencil')} '{obj.name}'"


def region_loops(obj, layer="", stroke=-1):
    """(loops, frame) of a source object: its loops in their plane and the 4x4 matrix from that
    plane to the object's local space; or LiveCanvasError saying why it is not a region."""
    return planar_loops(source_loops(obj, layer, stroke), source_name(obj))


def filled_loops(loops, what, hand_drawn=False):
    """What a lasso means: each loop fills the area it winds around (nonzero, so a loop that
    crosses itself or goes round twice still covers what it encloses), and where loops overlap
    each other they alternate (even-odd, so a loop inside another is a hole). hand_drawn (Grease
    Pencil strokes): a stroke that runs past its start closes where it crosses it
    (core/lasso.py), and jitter under 1/2000 of the drawing is smoothed away; curves and meshes
    keep every point. The result is a valid region; LiveCanvasError when it encloses no area."""
    lib = native.module()
    tolerance = 0.0
    if hand_drawn:
        loops = [close_lasso(loop) for loop in loops]
        points = np.concatenate([np.asarray(loop, dtype=np.float64).reshape(-1, 2) for loop in loops])
        finite = points[np.isfinite(points).all(axis=1)]
        # Jitter below a two-thousandth of the drawing is not meant: simplifying it away keeps
        # the near-misses of an overshooting stroke from making slivers in the mesh.
        tolerance = 5e-4 * float(np.ptp(finite, axis=0).max()) if len(finite) > 1 else 0.0
    filled = [piece for loop in loops for piece in lib.filled_region([loop], "NONZERO", tolerance)]
    if len(loops) > 1:
        filled = lib.filled_region(filled, "EVEN_ODD", tolerance)
    if not filled:
        raise LiveCanvasError(f"{what} encloses no area")
    return filled

"""MOSAIC (Hausner 2001): square tiles placed once on the reference's picture — aligned with
its edges, spaced by relaxation, kept off the edges — located on the rest mesh, and drawn over
grout (the object's faces in the grout colour). Each tile rides its triangle."""
import numpy as np

from .. import planning
from ..cache import BoundedCache
from ...core import strokes
from ...core import work_counts
from ...core.draw_calls import Blend, Faces, Stamps
from ...core.render_plan import face_colors

_plans = BoundedCache("mosaic plans", max_bytes=256 << 20, max_entries=16)  # plan key → located tiles


def _plan(f, reference):
    s = f.stroke
    signature = planning.reference_key(f.object, reference, f.images, "MOSAIC")
    seed = s.stroke_seed + f.seed_offset()
    key = ("MOSAIC", f.rest.digest, signature, s.tile_size, s.mosaic_iterations, round(s.edge_threshold, 6),
           s.plan_resolution, seed)
    cached = _plans.get(key)
    if cached is not None:
        return key, cached
    work_counts.note("plan MOSAIC")
    plan = planning.PlanImage(f.object, reference, s.plan_resolution, f.images, f.problems, "MOSAIC")
    tile_px = min(max(s.tile_size * plan.px_per_rest, 1.0), float(min(plan.width, plan.height)))
    tiles = f.lc.mosaic_tiles(plan.rgba, plan.mask, tile_size=tile_px,
                              iterations=s.mosaic_iterations, edge_threshold=s.edge_threshold, seed=seed)
    located = plan.locate(tiles["centers"], seed)
    located["rest_angle"] = np.asarray(tiles["angles"])[located["source"]]  # the plan is in rest space
    located["draw_order"] = np.arange(len(located["triangle"]))  # tiles do not overlap: any order
    located["draw_order"].flags.writeable = False  # handed to the frame as it is (visible_in_order)
    return key, _plans.put(key, located)


def draw(f):
    s = f.stroke
    grout = tuple(s.grout_color[:3]) + (s.grout_color[3] * s.opacity,)  # the grout fades with the tiles
    calls = [Faces(f.pixels, f.visible_triangles, face_colors(grout, len(f.visible_triangles)))]
    plans = planning.plans_by_index(f.settings)
    layers = [(_tiles(f, reference), weight) for reference, weight in plans]
    return calls + (layers[0][0] if len(layers) == 1 else [Blend(layers)])


def _tiles(f, reference):
    """The draw calls of one plan's tiles."""
    s = f.stroke
    key, tiles = _plan(f, reference)
    keep = f.visible_in_order(tiles)
    if len(keep) == 0:
        return []
    side = np.full(len(keep), s.tile_size * (1.0 - s.grout))
    rest = strokes.columns(*strokes.rest_rectangles(tiles["rest_angle"][keep], side, side))
    centers, axes = f.carried_stamps(tiles["triangle"][keep], tiles["barycentric"][keep], rest)
    return [Stamps(centers, axes, strokes.premultiplied(f.stroke_colors(key, tiles, keep)),
                   np.zeros(len(keep), np.int32), ("tile_square",))]

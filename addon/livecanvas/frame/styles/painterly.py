"""PAINTERLY (Hertzmann 1998, thesis Algorithm 1): curved strokes of several brush sizes,
planned once on the reference's picture (blurred references, error threshold, strokes along
the normal of the gradient), every control point located on the rest mesh — so the painting
moves with the character instead of being repainted each frame."""
import numpy as np

from .. import planning
from ..cache import BoundedCache
from .context import same_source
from ...core import strokes
from ...core import work_counts
from ...core.draw_calls import Blend, Strokes

_plans = BoundedCache("painterly plans", max_bytes=256 << 20, max_entries=16)
# (object name, plan key) → the premultiplied colour of every stroke of a plan: what a drag or
# a scrub leaves as it is while the colour settings and their source stay.
_colors = BoundedCache("painterly stroke colours", max_bytes=64 << 20, max_entries=16,
                       size=lambda entry: entry[1].nbytes + entry[3].nbytes)


def _plan(f, reference):
    s = f.stroke
    signature = planning.reference_key(f.object, reference, f.images, "PAINTERLY")
    seed = s.stroke_seed + f.seed_offset()
    radii = [r for r in s.brush_radii if r > 0]
    key = ("PAINTERLY", f.rest.digest, signature, tuple(radii), round(s.error_threshold, 6),
           round(s.blur_factor, 6), round(s.grid_factor, 6), s.min_length, s.max_length,
           round(s.curvature_filter, 6), s.plan_resolution, seed)
    cached = _plans.get(key)
    if cached is not None:
        return key, cached
    work_counts.note("plan PAINTERLY")
    plan = planning.PlanImage(f.object, reference, s.plan_resolution, f.images, f.problems, "PAINTERLY")
    planned = f.lc.painterly_strokes(
        plan.rgba, plan.mask, brush_radii=[r * plan.px_per_rest for r in sorted(radii, reverse=True)],
        threshold=s.error_threshold, blur_factor=s.blur_factor, grid_factor=s.grid_factor,
        min_length=s.min_length, max_length=min(s.max_length, 256), curvature_filter=s.curvature_filter, seed=seed)
    located = plan.locate(planned["points"], seed)
    # Keep whole strokes only: a stroke whose control point fell off the mesh is dropped.
    first = np.asarray(planned["first"], np.int64)
    lengths = np.diff(first)
    point_particle = np.full(len(planned["points"]), -1, np.int64)
    point_particle[located["source"]] = np.arange(len(located["source"]))
    if len(lengths):
        complete = np.logical_and.reduceat(point_particle >= 0, first[:-1]) & (lengths > 0)
    else:
        complete = np.zeros(0, bool)
    point_index = point_particle[np.repeat(complete, lengths)]
    result = {
        "particles": located,
        "point_index": point_index,
        "point_triangle": np.asarray(located["triangle"])[point_index],  # each point's rest triangle
        "point_barycentric": np.asarray(located["barycentric"])[point_index],  # and where in it
        "first": np.concatenate([[0], np.cumsum(lengths[complete])]).astype(np.int64),
        "radius": np.asarray(planned["radius"])[complete] / plan.px_per_rest,  # rest units
    }
    return key, _plans.put(key, result)


def draw(f):
    plans = planning.plans_by_index(f.settings)
    if len(plans) == 1:
        return _draw_plan(f, plans[0][0])
    return [Blend([(_draw_plan(f, reference), weight) for reference, weight in plans])]


def _draw_plan(f, reference):
    key, plan = _plan(f, reference)
    p, first, idx, triangle = plan["particles"], plan["first"], plan["point_index"], plan["point_triangle"]
    count = len(first) - 1
    if count == 0:
        return []
    starts = idx[first[:-1]]
    stroke_visible = np.logical_and.reduceat(f.visible[triangle], first[:-1]) if len(idx) else np.zeros(0, bool)
    lengths = np.diff(first)
    if stroke_visible.all():  # the usual case: every point as planned, no selection to make
        chosen, point_kept = slice(None), slice(None)
    else:
        chosen = np.flatnonzero(stroke_visible)
        if len(chosen) == 0:
            return []
        point_kept = np.repeat(stroke_visible, lengths)
        lengths = lengths[chosen]
    sub_first = np.concatenate([[0], np.cumsum(lengths)]).astype(np.int32)
    # Only the kept control points are mapped, straight into stroke order: all of them read in
    # order from the plan's own copy when every stroke is kept.
    if isinstance(point_kept, slice):
        points = f.positions_at(triangle, plan["point_barycentric"])
    else:
        points = f.positions(p, idx[point_kept])
    widths = 2.0 * np.repeat(plan["radius"][chosen], lengths) * f.scales[triangle[point_kept]]
    points, widths, sub_first = f.lc.smooth_strokes(np.ascontiguousarray(points, np.float64), widths, sub_first, 2)
    return [Strokes(points, widths, sub_first, _stroke_colors(f, key, plan, starts, chosen))]


def _stroke_colors(f, key, plan, starts, chosen):
    """Premultiplied colours of the chosen strokes, each the colour under its start: kept for
    the whole plan while every stroke is drawn and the colour settings and their source (the
    references' cached arrays, compared by identity) stay, made afresh otherwise."""
    p = plan["particles"]
    if not isinstance(chosen, slice):
        return strokes.premultiplied(f.stroke_colors(key, p, starts[chosen]))
    s = f.stroke
    values = (s.use_reference_color, tuple(s.pencil_color), s.color_jitter, s.opacity)
    source = f.color_source(key, p)
    cache_key = (f.object.name, key)
    cached = _colors.get(cache_key)
    # The plan by its own `first` array (made with it): the entry keeps no evicted plan alive.
    if cached is not None and cached[0] == values and cached[1] is plan["first"] and same_source(cached[2], source):
        return cached[3]
    colors = strokes.premultiplied(f.stroke_colors(key, p, starts))
    colors.flags.writeable = False  # shared by every frame until remade
    _colors.put(cache_key, (values, plan["first"], source, colors))
    return colors

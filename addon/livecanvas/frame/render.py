"""One frame from a snapshot: every object deformed, projected and turned into its style's draw
calls, drawn in order, then laid over the paper. F12, `blender -b`, the rendered viewport and
pytest all render through here.
"""
from contextlib import nullcontext
from dataclasses import dataclass

import numpy as np

from .. import native
from ..core.camera import project_to_pixels
from ..core.errors import LiveCanvasError
from ..core.render_plan import DrawItem, draw_order, visible_triangles
from . import cancel, deformation, styles
from .compose import draw_layers
from .paper import missing_paper_image, paper_image
from .references import ReferenceProblem
from .styles.context import FlatFrame, ObjectFrame
from .styles.overlay import overlay_calls


@dataclass
class Frame:
    layers: object      # compose.Layers: strokes (H, W, 4) premultiplied, index (H, W) or None
    warnings: list      # sentences to report once (missing images, …)
    objects: int        # how many objects were drawn


def draw_items(snapshot, problems, skip_failed=False):
    """A DrawItem with its draw calls for every object of the snapshot, in draw order. With
    skip_failed (the viewport preview), an object that cannot be drawn is left out and its
    message joins the frame's warnings instead of stopping the frame."""
    items = []
    for obj in snapshot.objects:
        try:
            items.append(_draw_item(snapshot, obj, problems))
        except LiveCanvasError as error:
            if not skip_failed:
                raise
            problems.messages.append(str(error))
    return draw_order(items)


def _draw_item(snapshot, obj, problems):
    style = obj.settings.style
    needs_rest = style in styles.NEEDS_REST
    points = obj.points
    if (obj.deformation is not None or needs_rest) and len(points) != len(obj.rest.positions):
        what = "deformation" if obj.deformation is not None else style.title() + " style"
        raise LiveCanvasError(f"object '{obj.name}': a modifier changes its vertex count; the LiveCanvas "
                              f"{what} needs the mesh as it is")
    if obj.deformation is not None:
        # From this frame's handle maps, so a frame never depends on what the live handlers wrote.
        try:
            points, inverted = deformation.deformed_and_inverted(obj)
        except (LiveCanvasError, ValueError) as error:
            raise LiveCanvasError(f"object '{obj.name}': {error}") from None
        if inverted:
            fix = "" if getattr(obj.settings, "fold_free", False) else "; ARAP's Fold-Free setting repairs that"
            problems.messages.append(f"object '{obj.name}': {inverted} triangles turned inside out at frame "
                                     f"{snapshot.frame}{fix}")
    width, height = snapshot.width, snapshot.height
    pixels, _, in_front = project_to_pixels(points, obj.model, snapshot.view, snapshot.projection, width, height)
    _, origin_depth, _ = project_to_pixels(np.zeros((1, 3)), obj.model, snapshot.view, snapshot.projection,
                                           width, height)
    item = DrawItem(name=obj.item_name, order_offset=obj.settings.order_offset, depth=float(origin_depth[0]),
                    pixels=pixels, triangles=visible_triangles(obj.triangles, in_front), style=style,
                    pass_index=obj.pass_index, hides_behind=getattr(obj.settings, "hide_behind", False))
    try:
        if needs_rest:
            frame = snapshot.frame if obj.frame is None else obj.frame
            context = ObjectFrame(obj, pixels, in_front, frame, snapshot.images, problems)
        else:
            context = FlatFrame(obj, pixels, item.triangles)
        context.visible_triangles = item.triangles
        item.calls = styles.draw_calls(style, context)
        if getattr(obj.settings, "show_mesh_overlay", False):  # snapshots saved before it existed lack it
            handle_sets = obj.deformation.handle_sets if obj.deformation is not None else []
            item.calls += overlay_calls(pixels, item.triangles, handle_sets, height)
    except ValueError as error:
        raise LiveCanvasError(f"object '{obj.name}': {error}") from None
    return item


def render_layers(snapshot, want_index=False, should_stop=None, progress=None, buffers=None, skip_failed=False):
    """The Frame of a snapshot, or None when should_stop() says so (asked between objects, and
    every few milliseconds during native work, which then stops: frame/cancel.py). progress(number,
    total, name) is called before each object is drawn; buffers: a buffers.FrameBuffers to draw
    into; skip_failed: see draw_items."""
    if should_stop is None:
        return _render_layers(snapshot, want_index, None, progress, buffers, skip_failed)
    with cancel.stopping_when(should_stop):
        try:
            return _render_layers(snapshot, want_index, should_stop, progress, buffers, skip_failed)
        except cancel.cancelled_error():
            return None


def _render_layers(snapshot, want_index, should_stop, progress, buffers, skip_failed):
    problems = ReferenceProblem(snapshot.strict_references)
    missing_paper_image(snapshot.paper, snapshot.images, problems)
    lc = native.module()
    # The planning and sampling calls ask for all cores: within the render's own thread count
    # (a farm that pins `blender -b -t N` gets N), as the drawing, which is given it.
    with lc.ThreadLimit(snapshot.threads) if snapshot.threads > 0 else nullcontext():
        items = draw_items(snapshot, problems, skip_failed)
        layers = draw_layers(lc, items, snapshot.width, snapshot.height, snapshot.samples,
                             snapshot.threads, snapshot.images, want_index=want_index, should_stop=should_stop,
                             progress=progress, buffers=buffers)
    if layers is None:
        return None
    return Frame(layers, list(snapshot.left_out) + problems.messages, len(items))


def paper_of(snapshot):
    """(H, W, 4) float32 opaque paper of the snapshot, or None for a transparent film."""
    if snapshot.paper is None:
        return None
    return paper_image(snapshot.paper, snapshot.width, snapshot.height, snapshot.images)


def combined(snapshot, frame, out=None):
    """(H, W, 4) float32 linear premultiplied RGBA: the frame's strokes over the paper."""
    return frame.layers.combined(paper_of(snapshot), snapshot.threads, out=out)


def render_pixels(snapshot):
    """(H, W, 4) float32 of a snapshot, as the Combined pass of a render has it."""
    return combined(snapshot, render_layers(snapshot))

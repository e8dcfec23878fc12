"""The 3D View tints the triangles a region's last live solve turned inside out, in red, so
that an animator sees where a pose folds the mesh (the Handles panel gives their count;
Fold-Free repairs them). Drawn over the mesh in every 3D View with overlays on; nothing is
drawn while no triangle is inverted."""
import bpy
import numpy as np

from ..frame import deformation
from .compat import gpu_drawing

TINT = (0.95, 0.12, 0.08)


def inverted_triangles(prepared):
    """(K, 3) triangles of the last live solve whose signed area changed sign (or vanished)."""
    rest, now, tris = prepared.rest_xy, prepared.positions[:, :2], prepared.triangles

    def signed(p):
        a, b, c = p[tris[:, 0]], p[tris[:, 1]], p[tris[:, 2]]
        return (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])

    at_rest = signed(rest)
    return tris[(signed(now) * at_rest <= 0.0) & (at_rest != 0.0)]


def draw_overlay():
    context = bpy.context
    space = context.space_data
    if space is None or not getattr(space, "overlay", None) or not space.overlay.show_overlays:
        return
    drawn = False
    for obj in context.visible_objects:
        if obj.type != "MESH" or not obj.livecanvas.is_region or obj.mode == "EDIT":
            continue
        prepared = deformation.cached(obj.as_pointer())
        if prepared is None or not prepared.live_inverted or prepared.last_affines is None:
            continue
        tris = inverted_triangles(prepared)
        if len(tris) == 0:
            continue
        m = np.array(obj.matrix_world, dtype=np.float32)
        world = np.ascontiguousarray(prepared.positions @ m[:3, :3].T + m[:3, 3], dtype=np.float32)
        # C order matters: Blender's index buffers refuse anything else (fancy indexing by
        # columns can hand back Fortran order).
        edges = np.ascontiguousarray(np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]]), dtype=np.int32)
        if not drawn:
            gpu_drawing.begin()
            drawn = True
        gpu_drawing.draw(gpu_drawing.batches(world, np.ascontiguousarray(tris, dtype=np.int32), edges, True), TINT, 0.9)
    if drawn:
        gpu_drawing.end()


_handle = []


def register():
    if bpy.app.background:
        return
    _handle.append(bpy.types.SpaceView3D.draw_handler_add(draw_overlay, (), "WINDOW", "POST_VIEW"))


def unregister():
    while _handle:
        bpy.types.SpaceView3D.draw_handler_remove(_handle.pop(), "WINDOW")

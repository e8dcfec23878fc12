"""The 3D View overlay's drawing with the gpu module: Blender 3.x names its flat-colour shader
"3D_UNIFORM_COLOR", 4.0+ "UNIFORM_COLOR"."""
import gpu
import numpy as np
from gpu_extras.batch import batch_for_shader

_shader = []


def _uniform_colour():
    if not _shader:
        try:
            _shader.append(gpu.shader.from_builtin("UNIFORM_COLOR"))
        except (ValueError, TypeError):
            _shader.append(gpu.shader.from_builtin("3D_UNIFORM_COLOR"))
    return _shader[0]


def batches(positions, triangles, edges, fill):
    """(fill batch or None, line batch) of a ghost: positions (V, 3) world, triangles (F, 3),
    edges (E, 2) vertex indices."""
    shader = _uniform_colour()
    fill_batch = batch_for_shader(shader, "TRIS", {"pos": positions}, indices=triangles) if fill else None
    return fill_batch, batch_for_shader(shader, "LINES", {"pos": positions}, indices=edges)


def begin():
    gpu.state.blend_set("ALPHA")
    gpu.state.depth_test_set("NONE")


def end():
    gpu.state.blend_set("NONE")


def draw(entry, colour, opacity):
    """Draws a ghost's batches: the fill at a third of the opacity, the lines at it."""
    fill_batch, line_batch = entry
    shader = _uniform_colour()
    shader.bind()
    if fill_batch is not None:
        shader.uniform_float("color", (*colour, opacity / 3.0))
        fill_batch.draw(shader)
    shader.uniform_float("color", (*colour, opacity))
    line_batch.draw(shader)


# The Image Editor's tools draw in region pixels (POST_PIXEL): Blender 3.x has a separate 2D
# shader taking (x, y); 4.0+ has one shader taking (x, y, z) for both.
_shader_2d = []


def _uniform_colour_2d():
    if not _shader_2d:
        try:
            _shader_2d.append((gpu.shader.from_builtin("2D_UNIFORM_COLOR"), 2))
        except (ValueError, TypeError):
            _shader_2d.append((gpu.shader.from_builtin("UNIFORM_COLOR"), 3))
    return _shader_2d[0]


def _positions(points, dims):
    points = np.asarray(points, dtype=np.float32).reshape(-1, 2)
    return points if dims == 2 else np.column_stack([points, np.zeros(len(points), np.float32)])


def polyline_2d(points, colour, width):
    """An open polyline through (N, 2) region pixels, `width` pixels wide where the GPU backend
    allows wide lines."""
    if len(points) < 2:
        return
    shader, dims = _uniform_colour_2d()
    gpu.state.line_width_set(width)
    batch = batch_for_shader(shader, "LINE_STRIP", {"pos": _positions(points, dims)})
    shader.bind()
    shader.uniform_float("color", colour)
    batch.draw(shader)
    gpu.state.line_width_set(1.0)


def points_2d(points, colour, size):
    """A filled square `size` pixels across at each of (N, 2) region pixels."""
    points = np.asarray(points, dtype=np.float32).reshape(-1, 2)
    if len(points) == 0:
        return
    h = size / 2.0
    corners = np.array([(-h, -h), (h, -h), (h, h), (-h, h)], dtype=np.float32)
    quads = (points[:, None, :] + corners[None, :, :]).reshape(-1, 2)
    base = np.arange(len(points), dtype=np.int32)[:, None] * 4
    triangles = (base + np.array([0, 1, 2, 0, 2, 3], dtype=np.int32)).reshape(-1, 3)
    shader, dims = _uniform_colour_2d()
    batch = batch_for_shader(shader, "TRIS", {"pos": _positions(quads, dims)}, indices=triangles)
    shader.bind()
    shader.uniform_float("color", colour)
    batch.draw(shader)

"""The 3D View overlay's drawing with the gpu module: Blender 3.x names its flat-colour shader
"3D_UNIFORM_COLOR", 4.0+ "UNIFORM_COLOR"."""
import gpu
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

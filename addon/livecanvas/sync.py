"""bpy → numpy: reads what a frame needs from the evaluated depsgraph, in bulk (foreach_get).

Nothing here writes ID data: this runs during renders.
"""
import numpy as np

from . import deform, particles, references
from .core import strokes
from .core.camera import project_to_pixels
from .core.errors import LiveCanvasError
from .core.planar import matrix_array
from .core.references import darkness
from .core.render_plan import DrawItem, visible_triangles
from .engine import native


def mesh_arrays(mesh):
    """(V, 3) float64 vertex positions and (F, 3) int32 triangles of a mesh."""
    vertices = np.empty(len(mesh.vertices) * 3, dtype=np.float64)
    mesh.vertices.foreach_get("co", vertices)
    mesh.calc_loop_triangles()
    triangles = np.empty(len(mesh.loop_triangles) * 3, dtype=np.int32)
    mesh.loop_triangles.foreach_get("vertices", triangles)
    return vertices.reshape(-1, 3), triangles.reshape(-1, 3)


def camera_matrices(depsgraph, camera, width, height):
    """(view, projection) of the scene camera for a render of width x height pixels."""
    render = depsgraph.scene.render
    projection = camera.calc_matrix_camera(
        depsgraph, x=width, y=height, scale_x=render.pixel_aspect_x, scale_y=render.pixel_aspect_y)
    return matrix_array(camera.matrix_world.inverted()), matrix_array(projection)


def draw_items(depsgraph, view, projection, width, height, problems):
    """A DrawItem for every LiveCanvas region object the depsgraph renders. `problems`
    (references.ReferenceProblem) collects the frame's warnings."""
    items = []
    for instance in depsgraph.object_instances:
        obj = instance.object
        # The evaluated copy's settings: those carry this frame's animated values.
        if obj.type != "MESH" or not obj.livecanvas.is_region:
            continue
        settings = obj.livecanvas
        mesh = obj.to_mesh()
        try:
            points, triangles = mesh_arrays(mesh)
        finally:
            obj.to_mesh_clear()
        original = obj.original
        needs_rest = deform.has_deformation(original) or settings.style == "DOTS"
        if needs_rest and len(points) != len(original.data.vertices):
            raise LiveCanvasError(f"object '{obj.name}': a modifier changes its vertex count; "
                                  f"LiveCanvas {'deformation' if deform.has_deformation(original) else 'particles'} "
                                  "need the mesh as it is")
        if deform.has_deformation(original):
            # The render computes the deformation from its own depsgraph's handle transforms,
            # so a frame never depends on what the live handlers last wrote.
            try:
                points = deform.deformed_positions(original, depsgraph, triangles)
            except (LiveCanvasError, ValueError) as error:
                raise LiveCanvasError(f"object '{obj.name}': {error}") from None
        model = matrix_array(instance.matrix_world)
        pixels, _, in_front = project_to_pixels(points, model, view, projection, width, height)
        _, origin_depth, _ = project_to_pixels(np.zeros((1, 3)), model, view, projection, width, height)
        name = obj.name if not instance.is_instance else f"{obj.name}[{instance.random_id}]"
        item = DrawItem(
            name=name, order_offset=settings.order_offset, depth=float(origin_depth[0]),
            pixels=pixels, triangles=visible_triangles(triangles, in_front),
            color=tuple(settings.color), style=settings.style, pass_index=obj.pass_index)
        if settings.style == "DOTS":
            item.dots = _dots(obj, settings, pixels, in_front, problems)
        elif settings.style == "MESH":
            item.lines = _lines(settings, pixels, item.triangles)
        items.append(item)
    return items


def _dots(obj, settings, pixels, in_front, problems):
    """DOTS of an evaluated object: its particles on the deformed, projected mesh."""
    original = obj.original
    rest = particles.RestMesh(original)
    lc = native()
    visible = np.all(in_front[rest.triangles], axis=1)
    scales = strokes.triangle_scales(lc.triangle_jacobians(rest.xy, pixels, rest.triangles))
    parts = []
    for key, p in particles.object_particles(original, rest, problems):
        order = p["draw_order"]
        keep = order[visible[p["triangle"][order]]]
        if len(keep) == 0:
            continue
        colors = references.particle_colors(original, settings.reference_index, rest.mesh, rest.triangle_loops, key, p,
                                            problems)
        subset = {"triangle": p["triangle"][keep], "barycentric": p["barycentric"][keep], "random": p["random"][keep]}
        positions = lc.map_particles(pixels, rest.triangles, subset)
        tone = darkness(colors[keep]) if settings.dot_size_by_tone else None
        parts.append(strokes.dot_primitives(
            positions, scales[subset["triangle"]], colors[keep], subset["random"], settings.dot_size,
            settings.dot_size_jitter, settings.dot_size_by_tone, settings.color_jitter, tone))
    if not parts:
        return (np.zeros((0, 2)), np.zeros(0), np.zeros((0, 4), np.float32))
    return tuple(np.concatenate([part[i] for part in parts]) for i in range(3))


def _lines(settings, pixels, visible_tris):
    edges = strokes.mesh_edges(visible_tris)
    color = strokes.premultiplied(np.asarray([settings.color], np.float32))
    return (np.ascontiguousarray(pixels[edges[:, 0]]), np.ascontiguousarray(pixels[edges[:, 1]]),
            np.full(len(edges), float(settings.line_width)), np.repeat(color, len(edges), axis=0))

"""bpy → numpy: reads what a frame needs from the evaluated depsgraph, in bulk (foreach_get).

Nothing here writes ID data: this runs during renders.
"""
import numpy as np

from . import deform, styles
from .core.camera import project_to_pixels
from .core.errors import LiveCanvasError
from .core.planar import matrix_array
from .core.render_plan import DrawItem, visible_triangles
from .styles.context import ObjectFrame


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
    frame = depsgraph.scene.frame_current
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
        deformed = deform.has_deformation(original)
        if (deformed or settings.style in styles.NEEDS_REST) and len(points) != len(original.data.vertices):
            raise LiveCanvasError(f"object '{obj.name}': a modifier changes its vertex count; the LiveCanvas "
                                  f"{'deformation' if deformed else settings.style.title() + ' style'} "
                                  "needs the mesh as it is")
        # The rest pose, read once for the deformation and the particles.
        rest = deform.rest_positions_f32(original.data) if deformed or settings.style in styles.NEEDS_REST else None
        if deformed:
            # The render computes the deformation from its own depsgraph's handle transforms,
            # so a frame never depends on what the live handlers last wrote.
            try:
                points = deform.deformed_positions(original, depsgraph, triangles, rest=rest)
            except (LiveCanvasError, ValueError) as error:
                raise LiveCanvasError(f"object '{obj.name}': {error}") from None
        model = matrix_array(instance.matrix_world)
        pixels, _, in_front = project_to_pixels(points, model, view, projection, width, height)
        _, origin_depth, _ = project_to_pixels(np.zeros((1, 3)), model, view, projection, width, height)
        name = obj.name if not instance.is_instance else f"{obj.name}[{instance.random_id}]"
        item = DrawItem(
            name=name, order_offset=settings.order_offset, depth=float(origin_depth[0]),
            pixels=pixels, triangles=visible_triangles(triangles, in_front),
            style=settings.style, pass_index=obj.pass_index)
        try:
            if settings.style in styles.NEEDS_REST:
                context = ObjectFrame(obj, pixels, in_front, frame, problems, rest)
            else:
                context = FlatFrame(obj, pixels, item.triangles)
            context.visible_triangles = item.triangles
            item.calls = styles.draw_calls(settings.style, context)
        except ValueError as error:
            raise LiveCanvasError(f"object '{obj.name}': {error}") from None
        items.append(item)
    return items


class FlatFrame:
    """What FACES and MESH need: no particles, any mesh (modifiers allowed)."""

    def __init__(self, obj, pixels, visible_triangles):
        self.obj, self.settings = obj, obj.livecanvas
        self.pixels, self.visible_triangles = pixels, visible_triangles

"""livecanvas.mesh_from_image: a grid over an image, or a mesh of its alpha silhouette."""
import bpy
import numpy as np
from bpy.props import EnumProperty, FloatProperty, IntProperty, StringProperty

from ...core.errors import LiveCanvasError
from ...core.grid_mesh import grid_mesh, grid_rows_for
from ... import native
from .mesh_settings_props import MeshSettingsProperties, mesh_region, mesh_report, remember_mesh_settings
from .region_object import add_region_object, build_mesh


def image_alpha(image):
    """(H, W) float32 alpha, row 0 at the bottom (Blender's pixel order)."""
    return np.ascontiguousarray(image_rgba(image)[:, :, 3])


def add_image_region(context, image, extent, vertices, triangles):
    """A new region over an image: vertices (V, 2) in image units, (0, 0) at its bottom-left
    corner and `extent` (width, height) at its top-right, centred on the 3D cursor, with a UV
    map "LiveCanvas" that lays the image over it (so the image lines up as a reference)."""
    extent = np.asarray(extent, dtype=np.float64)
    uv = np.asarray(vertices) / extent
    centred = np.asarray(vertices) - extent / 2.0
    mesh = build_mesh(f"{image.name}_LiveCanvas", centred, triangles, uv=uv)
    return add_region_object(context, f"{image.name}_LiveCanvas", mesh, context.scene.cursor.matrix.copy())


def image_rgba(image):
    """(H, W, 4) float32 pixels, row 0 at the bottom (Blender's pixel order)."""
    width, height = image.size
    rgba = np.empty(width * height * 4, dtype=np.float32)
    image.pixels.foreach_get(rgba)
    return rgba.reshape(height, width, 4)


def open_image(filepath):
    """The image at filepath (the one already loaded from it, if any), or why it cannot be opened."""
    path = bpy.path.abspath(filepath)
    try:
        return bpy.data.images.load(path, check_existing=True)
    except RuntimeError as error:
        return f"cannot open '{path}': {str(error).strip().rsplit(': ', 1)[-1]}"


class LIVECANVAS_OT_mesh_from_image(MeshSettingsProperties, bpy.types.Operator):
    """Create a LiveCanvas region from an image: a regular grid covering it, or a mesh of its
    opaque silhouette (alpha outline traced, simplified, then meshed)"""

    bl_idname = "livecanvas.mesh_from_image"
    bl_label = "Mesh from Image"
    bl_options = {"REGISTER", "UNDO"}

    image: StringProperty(name="Image", description="Name of the image datablock")
    filepath: StringProperty(name="Open", subtype="FILE_PATH", options={"SKIP_SAVE"},
                             description="An image file to open and mesh (instead of an image already loaded)")
    mode: EnumProperty(
        name="Mode", default="GRID",
        items=[("GRID", "Grid", "A regular grid of square cells covering the whole image"),
               ("SILHOUETTE", "Silhouette", "A mesh of the pixels whose alpha reaches the threshold")])
    size: FloatProperty(name="Size", default=2.0, min=1e-4, description="Length of the image's longer side, in local units")
    columns: IntProperty(name="Columns", default=32, min=1, soft_max=1000, description="Grid cells across the image")
    threshold: FloatProperty(name="Alpha Threshold", default=0.5, min=0.001, max=1.0,
                             description="Pixels with at least this alpha are inside the silhouette")
    tolerance: FloatProperty(name="Simplify", default=1.0, min=0.0, soft_max=10.0,
                             description="Largest distance, in pixels, the simplified outline may stray from the traced one")

    def draw(self, context):
        layout = self.layout
        layout.prop_search(self, "image", bpy.data, "images")
        layout.prop(self, "filepath")
        layout.prop(self, "mode")
        layout.prop(self, "size")
        if self.mode == "GRID":
            layout.prop(self, "columns")
        else:
            layout.prop(self, "threshold")
            layout.prop(self, "tolerance")
            self.draw_mesh_settings(layout)

    def invoke(self, context, event):
        return context.window_manager.invoke_props_dialog(self)

    def execute(self, context):
        opened = None  # an image this call loaded, removed again if the call is refused
        if self.filepath:
            known = {image.as_pointer() for image in bpy.data.images}
            image = open_image(self.filepath)
            if isinstance(image, str):
                self.report({"ERROR"}, image)
                return {"CANCELLED"}
            opened = image if image.as_pointer() not in known else None
            self.image = image.name  # filepath stays: a redo undoes the load first, then loads again
        status = self._mesh(context)
        if status == {"CANCELLED"} and opened is not None:
            bpy.data.images.remove(opened)
        return status

    def _mesh(self, context):
        image = bpy.data.images.get(self.image)
        if image is None:
            self.report({"ERROR"}, f"no image named '{self.image}'" if self.image else "choose an image")
            return {"CANCELLED"}
        wm = context.window_manager
        wm.progress_begin(0, 3)
        try:
            width_px, height_px = image.size
            if width_px == 0 or height_px == 0:
                raise LiveCanvasError("it has no pixels (is its file missing?)")
            scale = self.size / max(width_px, height_px)
            sx, sy = width_px * scale, height_px * scale
            if self.mode == "GRID":
                vertices, triangles = grid_mesh(sx, sy, self.columns, grid_rows_for(self.columns, width_px, height_px))
                summary = f"{len(vertices)} vertices, {len(triangles)} triangles"
            else:
                arguments = self.mesh_arguments()
                loops_px = native.module().trace_alpha_contours(image_alpha(image), self.threshold, self.tolerance)
                wm.progress_update(1)
                if not loops_px:
                    raise LiveCanvasError(f"no pixels with alpha >= {self.threshold:g}")
                loops = [loop * scale for loop in loops_px]
                result = mesh_region(loops, arguments)
                vertices, triangles = result["vertices"], result["triangles"]
                summary = mesh_report(result)
            wm.progress_update(2)
        except (LiveCanvasError, ValueError) as error:
            self.report({"ERROR"}, f"image '{self.image}': {error}")
            return {"CANCELLED"}
        finally:
            wm.progress_end()
        remember_mesh_settings(add_image_region(context, image, (sx, sy), vertices, triangles), self)
        self.report({"INFO"}, f"Meshed image '{image.name}' ({self.mode.lower()}): {summary}")
        return {"FINISHED"}


register, unregister = bpy.utils.register_classes_factory((LIVECANVAS_OT_mesh_from_image,))

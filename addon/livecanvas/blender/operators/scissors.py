"""livecanvas.scissors_region: the magic wand (thesis §4.2; Mortensen & Barrett's intelligent
scissors). In the Image Editor it is an interactive tool: click to place seeds, the live path
snaps to the image's edges as the mouse moves, a click fixes the segment; Enter or a click on
the first seed closes the outline, Backspace removes the last seed, Esc or a right click cancels.
From Python it takes the seeds in the image's pixel coordinates. Either way the closed outline
becomes a region through the usual meshing, placed as Mesh from Image places its grid."""
import bpy
import numpy as np
from bpy.props import CollectionProperty, EnumProperty, FloatProperty, StringProperty

from ... import native
from ...core.errors import LiveCanvasError
from ..compat import gpu_drawing
from .mesh_from_image import add_image_region, image_rgba
from .mesh_settings_props import MeshSettingsProperties, mesh_region, mesh_report, remember_mesh_settings
from .pixel_points import LiveCanvasPixelPoint, point_list
from .region_sources import filled_loops

# How close (in screen pixels) a click must be to the first seed to close the outline.
CLOSE_DISTANCE_PX = 10.0


FOLLOW_ITEMS = [("EDGES", "Edges", "Follow edges between light and dark (Mortensen & Barrett): photographs, "
                                   "painted or filled shapes"),
                ("LINES", "Dark Lines", "Follow the middle of dark lines: pencil or ink line art, scanned sketches")]


def scissors_image(image, follow="EDGES"):
    """The native features of an image for the scissors, or LiveCanvasError saying why the image
    cannot be traced."""
    if image.type in {"RENDER_RESULT", "COMPOSITING"}:
        raise LiveCanvasError(f"'{image.name}' cannot be traced: save it as an image, or open one")
    width, height = image.size
    if width == 0 or height == 0:
        raise LiveCanvasError(f"image '{image.name}' has no pixels (is its file missing?)")
    rgba = image_rgba(image)
    # As it shows on paper: line art exported on a transparent background is black lines in
    # black (or any) RGB, and only alpha says where the lines are.
    alpha = rgba[:, :, 3:4]
    on_white = np.ascontiguousarray(rgba[:, :, :3] * alpha + (1.0 - alpha))
    if float(np.ptp(on_white)) < 1e-6:
        raise LiveCanvasError(f"image '{image.name}' has no edges to follow: it is one flat colour")
    lib = native.module()
    weights = lib.SCISSORS_LINE_WEIGHTS if follow == "LINES" else (0.43, 0.43, 0.14)
    return lib.ScissorsImage(on_white, weights=weights)


def check_seeds(seeds, width, height):
    """LiveCanvasError naming the first bad seed: outside the image, or in the same pixel as the
    seed before it (the last one's is the first: the outline is closed). A seed may come back to
    a pixel visited before, as the interactive tool allows."""
    if len(seeds) < 2:
        raise LiveCanvasError(f"intelligent scissors need at least 2 seeds, got {len(seeds)}")
    for i, (x, y) in enumerate(seeds):
        if not (np.isfinite(x) and np.isfinite(y) and 0 <= x < width and 0 <= y < height):
            raise LiveCanvasError(f"seed {i + 1} at ({x:g}, {y:g}) is outside the image "
                                  f"(0 <= x < {width}, 0 <= y < {height} pixels)")
    pixels = [(int(x), int(y)) for x, y in seeds]
    for i, pixel in enumerate(pixels):
        before = (i - 1) % len(pixels)
        if pixel == pixels[before]:
            raise LiveCanvasError(f"seeds {before + 1} and {i + 1} follow each other in the same pixel {pixel}")


def region_from_loop(op, context, image, loop_px):
    """Meshes a closed pixel outline over the image as a new region; returns (object, result)."""
    width, height = image.size
    scale = op.size / max(width, height)
    loops = filled_loops([np.asarray(loop_px, dtype=np.float64) * scale], f"the outline traced on '{image.name}'")
    # (not hand_drawn: the traced path is pixel-exact and closes on its first seed)
    arguments = op.mesh_arguments()
    result = mesh_region(loops, arguments)
    region = add_image_region(context, image, (width * scale, height * scale), result["vertices"], result["triangles"])
    remember_mesh_settings(region, op)
    return region, result


class _Tool:
    """The interactive state of one scissors session in the Image Editor."""

    def __init__(self, image, follow):
        self.image = image
        self.features = scissors_image(image, follow)
        self.seeds = []     # (x, y) pixels
        self.segments = []  # fixed paths, seed i → seed i + 1, each (P, 2)
        self.live = None    # the path from the last seed to the mouse
        self.search = None

    def add_seed(self, point):
        if self.seeds:
            self.segments.append(self.search.path_to(point))
        self.seeds.append(point)
        self.search = native.module().ScissorsSearch(self.features, point)
        self.live = None

    def remove_seed(self):
        self.seeds.pop()
        if self.segments:
            self.segments.pop()
        self.search = native.module().ScissorsSearch(self.features, self.seeds[-1]) if self.seeds else None
        self.live = None

    def follow(self, point):
        self.live = self.search.path_to(point) if self.search is not None else None

    def closed_loop(self):
        parts = self.segments + [self.search.path_to(self.seeds[0])]
        return np.concatenate([part[:-1] for part in parts])


def _in_image(point, image):
    return 0 <= point[0] < image.size[0] and 0 <= point[1] < image.size[1]


class LIVECANVAS_OT_scissors_region(MeshSettingsProperties, bpy.types.Operator):
    """Trace a region along the image's edges (intelligent scissors): click seeds around the shape, Enter or a click on the first seed closes it, Backspace removes the last seed, Esc cancels"""

    bl_idname = "livecanvas.scissors_region"
    bl_label = "Intelligent Scissors"
    bl_options = {"REGISTER", "UNDO"}

    image: StringProperty(name="Image", description="Name of the image datablock to trace")
    seeds: CollectionProperty(type=LiveCanvasPixelPoint, name="Seeds",
                              description="Points on the outline, in order, in the image's pixels (origin bottom-left)")
    follow: EnumProperty(name="Follow", items=FOLLOW_ITEMS, default="EDGES",
                         description="What the path snaps to")
    size: FloatProperty(name="Size", default=2.0, min=1e-4,
                        description="Length of the image's longer side, in local units (as Mesh from Image)")

    @classmethod
    def poll(cls, context):
        return True

    def draw(self, context):
        layout = self.layout
        layout.prop(self, "follow")
        layout.prop(self, "size")
        self.draw_mesh_settings(layout)

    def execute(self, context):
        image = bpy.data.images.get(self.image)
        try:
            if image is None:
                raise LiveCanvasError(f"no image named '{self.image}'" if self.image else "choose an image to trace")
            seeds = point_list(self.seeds)
            check_seeds(seeds, *image.size)
            features = scissors_image(image, self.follow)
            loop = native.module().scissors_loop(features, np.array(seeds, dtype=np.float64))
            region, result = region_from_loop(self, context, image, loop)
        except (LiveCanvasError, ValueError) as error:
            self.report({"ERROR"}, f"Intelligent Scissors: {error}")
            return {"CANCELLED"}
        self.report({"INFO"}, f"Traced '{image.name}' from {len(seeds)} seeds: {mesh_report(result)}")
        return {"FINISHED"}

    # --- the interactive tool ---------------------------------------------------------------

    def invoke(self, context, event):
        space = context.space_data
        if context.area is None or context.area.type != "IMAGE_EDITOR" or space.image is None:
            if self.image and len(self.seeds) >= 2:
                return self.execute(context)
            self.report({"ERROR"}, "Intelligent Scissors: open an image in the Image Editor and start the tool there")
            return {"CANCELLED"}
        try:
            self._tool = _Tool(space.image, self.follow)
        except (LiveCanvasError, ValueError) as error:
            self.report({"ERROR"}, f"Intelligent Scissors: {error}")
            return {"CANCELLED"}
        self.image = space.image.name
        self._handle = bpy.types.SpaceImageEditor.draw_handler_add(_draw, (self, context), "WINDOW", "POST_PIXEL")
        context.window_manager.modal_handler_add(self)
        self._hint(context)
        return {"RUNNING_MODAL"}

    def _hint(self, context, problem=""):
        n = len(self._tool.seeds)
        text = ("Click on the outline to place the first seed" if n == 0 else
                f"{n} seed{'s' if n > 1 else ''}: click to fix the segment · Enter or click the first seed to "
                "close · Backspace removes the last seed · Esc cancels")
        context.area.header_text_set(f"{problem}  {text}" if problem else text)

    def _pixel(self, context, event):
        u, v = context.region.view2d.region_to_view(event.mouse_region_x, event.mouse_region_y)
        return (u * self._tool.image.size[0], v * self._tool.image.size[1])

    def _screen(self, context, point):
        width, height = self._tool.image.size
        return context.region.view2d.view_to_region(point[0] / width, point[1] / height, clip=False)

    def _end(self, context):
        bpy.types.SpaceImageEditor.draw_handler_remove(self._handle, "WINDOW")
        context.area.header_text_set(None)
        context.area.tag_redraw()

    def cancel(self, context):
        self._end(context)  # Blender ended the tool (its window closed, a file loaded)

    def modal(self, context, event):
        try:
            return self._modal(context, event)
        except Exception as error:  # never leave the draw handler and header text behind
            self._end(context)
            self.report({"ERROR"}, f"Intelligent Scissors: {error}")
            return {"CANCELLED"}

    def _modal(self, context, event):
        tool = self._tool
        context.area.tag_redraw()
        if event.type in {"MIDDLEMOUSE", "WHEELUPMOUSE", "WHEELDOWNMOUSE", "TRACKPADPAN", "TRACKPADZOOM"}:
            return {"PASS_THROUGH"}  # pan and zoom while tracing
        if event.type == "MOUSEMOVE":
            point = self._pixel(context, event)
            if tool.seeds and _in_image(point, tool.image):
                tool.follow(point)
            return {"RUNNING_MODAL"}
        if event.value != "PRESS":
            return {"RUNNING_MODAL"}
        if event.type in {"ESC", "RIGHTMOUSE"}:
            self._end(context)
            return {"CANCELLED"}
        if event.type == "BACK_SPACE" and tool.seeds:
            tool.remove_seed()
            self._hint(context)
        elif event.type == "LEFTMOUSE":
            point = self._pixel(context, event)
            if len(tool.seeds) >= 3 and np.hypot(*np.subtract(self._screen(context, tool.seeds[0]),
                                                              (event.mouse_region_x, event.mouse_region_y))) \
                    <= CLOSE_DISTANCE_PX:
                return self._close(context)
            if not _in_image(point, tool.image):
                self._hint(context, "That click is outside the image.")
                return {"RUNNING_MODAL"}
            if tool.seeds and (int(point[0]), int(point[1])) == tuple(int(c) for c in tool.seeds[-1]):
                return {"RUNNING_MODAL"}  # a double click on the seed just placed
            tool.add_seed(point)
            self._hint(context)
        elif event.type in {"RET", "NUMPAD_ENTER"}:
            if len(tool.seeds) < 3:
                self._hint(context, "Place at least 3 seeds around the shape before closing.")
                return {"RUNNING_MODAL"}
            return self._close(context)
        return {"RUNNING_MODAL"}

    def _close(self, context):
        tool = self._tool
        self._end(context)
        self.seeds.clear()
        for x, y in tool.seeds:
            # The pixel's centre: exact in the float32 property, so a redo finds the same pixels.
            self.seeds.add().co = (int(x) + 0.5, int(y) + 0.5)
        try:
            region, result = region_from_loop(self, context, tool.image, tool.closed_loop())
        except (LiveCanvasError, ValueError) as error:
            self.report({"ERROR"}, f"Intelligent Scissors: {error}")
            return {"CANCELLED"}
        self.report({"INFO"}, f"Traced '{tool.image.name}' from {len(tool.seeds)} seeds: {mesh_report(result)}")
        return {"FINISHED"}


def _draw(op, context):
    tool = getattr(op, "_tool", None)
    if tool is None:
        return
    to_screen = lambda path: np.array([op._screen(context, p) for p in path], dtype=np.float32)
    gpu_drawing.begin()
    for segment in tool.segments:
        gpu_drawing.polyline_2d(to_screen(segment), (1.0, 0.85, 0.1, 1.0), 2.0)
    if tool.live is not None and len(tool.live) > 1:
        gpu_drawing.polyline_2d(to_screen(tool.live), (0.2, 0.9, 1.0, 1.0), 2.0)
    if tool.seeds:
        gpu_drawing.points_2d(to_screen(tool.seeds), (1.0, 0.3, 0.2, 1.0), 8.0)
    gpu_drawing.end()


class LIVECANVAS_PT_scissors(bpy.types.Panel):
    bl_label = "LiveCanvas"
    bl_space_type = "IMAGE_EDITOR"
    bl_region_type = "UI"
    bl_category = "LiveCanvas"

    def draw(self, context):
        layout = self.layout
        layout.operator("livecanvas.scissors_region", text="Scissors: Edges", icon="SCULPTMODE_HLT").follow = "EDGES"
        layout.operator("livecanvas.scissors_region", text="Scissors: Dark Lines", icon="LINE_DATA").follow = "LINES"
        column = layout.column(align=True)
        column.scale_y = 0.8
        for line in ("Click seeds around a shape:", "the path follows its edges.",
                     "Enter closes, Backspace undoes", "a seed, Esc cancels."):
            column.label(text=line)


register, unregister = bpy.utils.register_classes_factory((LIVECANVAS_OT_scissors_region,
                                                           LIVECANVAS_PT_scissors))

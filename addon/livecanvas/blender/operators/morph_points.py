"""Picking a morph's corresponding points by clicking on the two images (the interactive path to
livecanvas.morph_images).

Show image A in one Image Editor and image B in another (split the area), set both in the
sidebar's LiveCanvas › Morph panel, press Pick Points, and click a feature on A, then the same
feature on B, and so on: the k-th point of A pairs with the k-th of B. Every Image Editor showing
A or B draws the points numbered; Backspace removes the last point of the image under the mouse,
Enter, Esc or a right click ends picking. Morph Images then runs livecanvas.morph_images with the
points and the panel's settings. The points live on the scene (scene.livecanvas.morph), so
they are saved with the file and can be picked over several sessions.
"""
import blf
import bpy
from bpy.props import EnumProperty

from ...core.errors import LiveCanvasError
from ..compat import gpu_drawing
from .morph import check_points
from .pixel_points import point_list

MARKER_A = (1.0, 0.55, 0.1, 1.0)   # orange on image A
MARKER_B = (0.2, 0.75, 1.0, 1.0)   # sky blue on image B


def _setup(context):
    return context.scene.livecanvas.morph


def _editor_under(context, x, y):
    """(area, window region, image) of the Image Editor under window pixel (x, y), or None."""
    for area in context.window.screen.areas:
        if area.type != "IMAGE_EDITOR":
            continue
        for region in area.regions:
            if region.type == "WINDOW" and region.x <= x < region.x + region.width and region.y <= y < region.y + region.height:
                return area, region, area.spaces[0].image
    return None


def _points_of(setup, image):
    """The collection of points that belong to image, or None when it is neither A nor B."""
    if image is None:
        return None
    if setup.image_a is not None and image == setup.image_a:
        return setup.points_a
    if setup.image_b is not None and image == setup.image_b:
        return setup.points_b
    return None


def _status(context, text):
    workspace = getattr(context, "workspace", None)
    if workspace is not None:
        workspace.status_text_set(text)


class LIVECANVAS_OT_morph_points_pick(bpy.types.Operator):
    """Click corresponding points on images A and B in the Image Editors: a feature on A, then
    the same feature on B"""

    bl_idname = "livecanvas.morph_points_pick"
    bl_label = "Pick Points"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        setup = _setup(context)
        return setup.image_a is not None and setup.image_b is not None

    def invoke(self, context, event):
        setup = _setup(context)
        if setup.image_a == setup.image_b:
            self.report({"ERROR"}, "Pick Points: images A and B are the same image; choose two")
            return {"CANCELLED"}
        if not any(a.type == "IMAGE_EDITOR" and a.spaces[0].image in (setup.image_a, setup.image_b)
                   for a in context.window.screen.areas):
            self.report({"ERROR"}, f"Pick Points: show '{setup.image_a.name}' or '{setup.image_b.name}' in an "
                                   "Image Editor first (split the area to see both)")
            return {"CANCELLED"}
        context.window_manager.modal_handler_add(self)
        self._hint(context)
        return {"RUNNING_MODAL"}

    def _hint(self, context, problem=""):
        setup = _setup(context)
        a, b = len(setup.points_a), len(setup.points_b)
        nxt = "on image A" if a <= b else f"point {a} on image B"
        text = (f"Morph points: A {a}, B {b} · click {nxt} · Backspace removes the last point of the image under "
                "the mouse · Enter, Esc or right click: done")
        _status(context, f"{problem}  {text}" if problem else text)
        _redraw_editors(context)

    def modal(self, context, event):
        if event.type in {"ESC", "RET", "NUMPAD_ENTER", "RIGHTMOUSE"} and event.value == "PRESS":
            _status(context, None)
            _redraw_editors(context)
            setup = _setup(context)
            if len(setup.points_a) != len(setup.points_b):
                self.report({"WARNING"}, f"Image A has {len(setup.points_a)} points and image B "
                                         f"{len(setup.points_b)}: give each point its partner before morphing")
            return {"FINISHED"}
        under = _editor_under(context, event.mouse_x, event.mouse_y)
        if under is None or event.value != "PRESS" or event.type not in {"LEFTMOUSE", "BACK_SPACE"}:
            return {"PASS_THROUGH"}  # pan, zoom, the panels: all still work while picking
        area, region, image = under
        setup = _setup(context)
        points = _points_of(setup, image)
        if points is None:
            self._hint(context, "That editor shows neither image A nor image B.")
            return {"RUNNING_MODAL"}
        if event.type == "BACK_SPACE":
            if len(points):
                points.remove(len(points) - 1)
            self._hint(context)
            return {"RUNNING_MODAL"}
        u, v = region.view2d.region_to_view(event.mouse_x - region.x, event.mouse_y - region.y)
        width, height = image.size
        if not (0.0 <= u <= 1.0 and 0.0 <= v <= 1.0):
            self._hint(context, "That click is outside the image.")
            return {"RUNNING_MODAL"}
        points.add().co = (u * width, v * height)
        self._hint(context)
        return {"RUNNING_MODAL"}


class LIVECANVAS_OT_morph_points_clear(bpy.types.Operator):
    """Forget the picked points"""

    bl_idname = "livecanvas.morph_points_clear"
    bl_label = "Clear Points"
    bl_options = {"REGISTER", "UNDO"}

    which: EnumProperty(name="Which", default="ALL",
                        items=[("ALL", "All", "Every point of both images"),
                               ("LAST", "Last Pair", "The last point of each image")])

    def execute(self, context):
        setup = _setup(context)
        for points in (setup.points_a, setup.points_b):
            if self.which == "ALL":
                points.clear()
            elif len(points):
                points.remove(len(points) - 1)
        _redraw_editors(context)
        return {"FINISHED"}


class LIVECANVAS_OT_morph_points_run(bpy.types.Operator):
    """Morph image A into image B through the picked points (Morph Images with the panel's settings)"""

    bl_idname = "livecanvas.morph_points_run"
    bl_label = "Morph Images"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        setup = _setup(context)
        return setup.image_a is not None and setup.image_b is not None and context.mode == "OBJECT"

    def execute(self, context):
        setup = _setup(context)
        points_a, points_b = point_list(setup.points_a), point_list(setup.points_b)
        try:
            check_points(points_a, points_b, tuple(setup.image_a.size), tuple(setup.image_b.size), setup.deformer)
        except LiveCanvasError as error:  # said in words, nothing made
            self.report({"ERROR"}, f"Morph Images: {error}")
            return {"CANCELLED"}
        as_dicts = lambda points: [{"name": "", "co": p} for p in points]
        return bpy.ops.livecanvas.morph_images(
            image_a=setup.image_a.name, image_b=setup.image_b.name, points_a=as_dicts(points_a),
            points_b=as_dicts(points_b), frame_start=setup.frame_start, frame_end=setup.frame_end,
            deformer=setup.deformer, timing=setup.timing, columns=setup.columns, size=setup.size)


def _redraw_editors(context):
    for area in context.window.screen.areas if context.window else ():
        if area.type == "IMAGE_EDITOR":
            area.tag_redraw()


def _set_text_size(size):
    try:
        blf.size(0, size)
    except TypeError:  # Blender 3.x also wants a dpi
        blf.size(0, size, 72)


def _draw_points():
    """Numbered markers of the scene's morph points on an Image Editor showing A or B."""
    context = bpy.context
    space, region = context.space_data, context.region
    if space is None or region is None or context.scene is None:
        return
    setup = context.scene.livecanvas.morph
    points = _points_of(setup, space.image)
    if points is None or len(points) == 0:
        return
    colour = MARKER_A if space.image == setup.image_a else MARKER_B
    width, height = space.image.size
    if width == 0 or height == 0:
        return
    screen = [region.view2d.view_to_region(p.co[0] / width, p.co[1] / height, clip=False) for p in points]
    gpu_drawing.begin()
    gpu_drawing.points_2d(screen, (0.0, 0.0, 0.0, 0.8), 12.0)
    gpu_drawing.points_2d(screen, colour, 8.0)
    gpu_drawing.end()
    _set_text_size(16)
    for number, (x, y) in enumerate(screen, start=1):
        blf.color(0, 0.0, 0.0, 0.0, 1.0)
        blf.position(0, x + 9, y + 5, 0)
        blf.draw(0, str(number))
        blf.color(0, *colour)
        blf.position(0, x + 8, y + 6, 0)
        blf.draw(0, str(number))


class LIVECANVAS_PT_morph_points(bpy.types.Panel):
    bl_label = "Morph"
    bl_space_type = "IMAGE_EDITOR"
    bl_region_type = "UI"
    bl_category = "LiveCanvas"

    def draw(self, context):
        setup = _setup(context)
        layout = self.layout
        column = layout.column(align=True)
        for which in ("a", "b"):
            row = column.row(align=True)
            row.label(text=f"Image {which.upper()}")
            row.prop(setup, f"image_{which}", text="")
        a, b = len(setup.points_a), len(setup.points_b)
        row = layout.row(align=True)
        row.operator("livecanvas.morph_points_pick", icon="RESTRICT_SELECT_OFF")
        row.operator("livecanvas.morph_points_clear", text="", icon="BACK").which = "LAST"
        row.operator("livecanvas.morph_points_clear", text="", icon="TRASH").which = "ALL"
        label = f"Points: A {a}, B {b}" + ("" if a == b else " (each needs its partner)")
        layout.label(text=label, icon="NONE" if a == b else "ERROR")
        if a or b:
            column = layout.column(align=True)
            column.scale_y = 0.75
            for k in range(max(a, b)):
                pa = f"({setup.points_a[k].co[0]:.0f}, {setup.points_a[k].co[1]:.0f})" if k < a else "—"
                pb = f"({setup.points_b[k].co[0]:.0f}, {setup.points_b[k].co[1]:.0f})" if k < b else "—"
                column.label(text=f"{k + 1}:  A {pa}   B {pb}")
        column = layout.column(align=True)
        row = column.row(align=True)
        row.prop(setup, "deformer", text="")
        row.prop(setup, "timing", text="")
        row = column.row(align=True)
        row.prop(setup, "frame_start")
        row.prop(setup, "frame_end")
        column.prop(setup, "columns")
        column.prop(setup, "size")
        layout.operator("livecanvas.morph_points_run", icon="MOD_SIMPLEDEFORM")


_classes = (LIVECANVAS_OT_morph_points_pick, LIVECANVAS_OT_morph_points_clear, LIVECANVAS_OT_morph_points_run,
            LIVECANVAS_PT_morph_points)
_handle = []


def register():
    for cls in _classes:
        bpy.utils.register_class(cls)
    _handle.append(bpy.types.SpaceImageEditor.draw_handler_add(_draw_points, (), "WINDOW", "POST_PIXEL"))


def unregister():
    while _handle:
        bpy.types.SpaceImageEditor.draw_handler_remove(_handle.pop(), "WINDOW")
    for cls in reversed(_classes):
        bpy.utils.unregister_class(cls)

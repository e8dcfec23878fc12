"""Runs in Blender's UI (under Xvfb, from scripts/make_ui_screenshots.sh): goes through the
README's Quickstart as a user would, from the factory startup scene, and takes one screenshot
per step into the folder after `--` (quickstart_<n>.png). Each step does what the README tells
the user to do, through the same operators the buttons run; the tools that need the mouse
(the intelligent scissors) are driven by real clicks with xdotool.

Blender 3.4 (Debian's): the Grease Pencil calls are the v2 API."""
import math
import os
import subprocess
import sys

import bpy
import numpy as np

OUT = sys.argv[sys.argv.index("--") + 1]
STEPS = []


def step(delay=1.5):
    def register(fn):
        STEPS.append((fn, delay))
        return fn
    return register


def area(kind):
    return next(a for a in bpy.context.screen.areas if a.type == kind)


def override(kind):
    a = area(kind)
    return bpy.context.temp_override(area=a, region=next(r for r in a.regions if r.type == "WINDOW"))


def shot(name):
    bpy.ops.screen.screenshot(filepath=os.path.join(OUT, name))


def top_view(distance=5.0, location=(0.0, 0.0, 0.0)):
    space = area("VIEW_3D").spaces[0]
    space.region_3d.view_perspective = "ORTHO"
    space.region_3d.view_rotation = (1, 0, 0, 0)
    space.region_3d.view_location = location
    space.region_3d.view_distance = distance
    space.show_region_ui = True
    return space


def xdotool(*args):
    """Real input through the X server; Blender reads it after this timer step returns."""
    subprocess.run(["xdotool", *[str(a) for a in args]], check=True)


def screen_point(a, region, x, y):
    """X screen coordinates of a point in a region (Blender counts from the window's bottom
    left; the window sits at the screen's top left under Xvfb without a window manager)."""
    return region.x + x, bpy.context.window.height - (region.y + y)


def show_livecanvas_tab():
    """Clicks the sidebar's LiveCanvas tab (the fourth, after Item, Tool and View; Blender 3.4
    has no API to pick one). The tabs are a strip at the sidebar's right edge."""
    a = area("VIEW_3D")
    region = next(r for r in a.regions if r.type == "UI")  # shown a step before: laid out by now
    x, y = screen_point(a, region, region.width - 9, region.height - 172)
    xdotool("mousemove", x, y, "sleep", 0.3, "click", 1)


def blob(n=48):
    """A hand-drawn looking closed outline: a squashed circle with a wobble, crossing itself
    where the pen overshoots the start."""
    t = np.linspace(0.0, 2.0 * math.pi * 1.06, n)
    r = 1.0 + 0.08 * np.sin(3 * t) + 0.04 * np.cos(7 * t)
    return np.stack([1.3 * r * np.cos(t), r * np.sin(t), np.zeros(n)], axis=1)


# 1. The engine, and the Standard view transform (Filmic greys the paper).
@step()
def engine():
    scene = bpy.context.scene
    for name in ("Cube",):
        if name in bpy.data.objects:
            bpy.data.objects.remove(bpy.data.objects[name])
    scene.render.engine = "LIVECANVAS"
    area("PROPERTIES").spaces[0].context = "RENDER"
    area("VIEW_3D").spaces[0].show_region_ui = True


@step()
def engine_shot():
    shot("quickstart_1.png")
    with override("PROPERTIES"):
        bpy.ops.livecanvas.use_standard_view()
    show_livecanvas_tab()


# 2. Draw a closed outline with Grease Pencil. The stroke is written through the API (a
#    mouse-drawn stroke under Xvfb would be a different stroke on every run); what follows from
#    it is clicked.
@step()
def draw():
    with override("VIEW_3D"):
        bpy.ops.object.gpencil_add(type="EMPTY", location=(0, 0, 0))
    gp = bpy.context.active_object
    gp.name = "Drawing"
    layer = gp.data.layers.active
    frame = layer.active_frame or layer.frames.new(bpy.context.scene.frame_current)
    stroke = frame.strokes.new()
    points = blob()
    stroke.points.add(len(points))
    stroke.points.foreach_set("co", points.astype(np.float32).ravel())
    stroke.line_width = 40
    top_view()
    with override("VIEW_3D"):
        bpy.ops.object.mode_set(mode="PAINT_GPENCIL")


@step()
def draw_shot():
    shot("quickstart_2.png")


# 3. Draw Region: the drawing becomes a LiveCanvas region.
@step()
def region():
    # A real click on the sidebar's first button, Draw Region.
    a = area("VIEW_3D")
    sidebar = next(r for r in a.regions if r.type == "UI")
    xdotool("mousemove", *screen_point(a, sidebar, sidebar.width // 2, sidebar.height - 46), "sleep", 0.3, "click", 1)
    a.spaces[0].overlay.show_wireframes = True


@step()
def region_shot():
    shot("quickstart_3.png")


# 4. A style: Object Properties › LiveCanvas › Style, and the Rendered viewport.
@step()
def style():
    region = bpy.context.active_object
    region.livecanvas.style = "BRUSH"
    region.livecanvas.stroke.size = 0.12
    region.livecanvas.color = (0.85, 0.35, 0.15, 1.0)
    area("PROPERTIES").spaces[0].context = "OBJECT"
    space = area("VIEW_3D").spaces[0]
    space.overlay.show_wireframes = False
    space.shading.type = "RENDERED"


@step(delay=3.0)
def style_shot():
    shot("quickstart_4.png")


# 5. Handles: Tab into Edit Mode, select vertices at each end, Add Handle.
@step()
def handles():
    region = bpy.context.active_object
    area("VIEW_3D").spaces[0].shading.type = "SOLID"
    co = np.empty(len(region.data.vertices) * 3)
    region.data.vertices.foreach_get("co", co)
    co = co.reshape(-1, 3)
    with override("VIEW_3D"):
        for mask in (co[:, 0] < -0.9, co[:, 0] > 0.9):
            bpy.ops.object.mode_set(mode="EDIT")
            bpy.ops.mesh.select_all(action="DESELECT")
            bpy.ops.object.mode_set(mode="OBJECT")
            region.data.vertices.foreach_set("select", mask)
            bpy.ops.object.mode_set(mode="EDIT")
            bpy.ops.livecanvas.add_handle()
    area("PROPERTIES").spaces[0].context = "OBJECT"


@step()
def handles_shot():
    shot("quickstart_5.png")
    with override("VIEW_3D"):
        bpy.ops.object.mode_set(mode="OBJECT")


# 6. Animate: Key Pose at frame 1; at frame 24 move the right handle and Key Pose again.
@step()
def animate():
    scene = bpy.context.scene
    region = next(o for o in bpy.data.objects if o.livecanvas.is_region)
    scene.frame_end = 24
    bpy.context.view_layer.objects.active = region
    scene.frame_set(1)
    with override("VIEW_3D"):
        bpy.ops.livecanvas.key_pose()
    scene.frame_set(24)
    right = region.livecanvas.handles[1].object
    right.location.x += 0.35
    right.location.y += 0.3
    right.rotation_euler.z = 0.4
    with override("VIEW_3D"):
        bpy.ops.livecanvas.key_pose()
    scene.frame_set(12)
    scene.livecanvas.onion.use = True


@step()
def animate_shot():
    shot("quickstart_6.png")
    bpy.context.scene.livecanvas.onion.use = False


# 7. The camera: look at the drawing from the front of its plane (here: from the top), then
#    View › Align View › Align Active Camera to View.
@step()
def camera():
    top_view(distance=6.0, location=(0.3, 0.2, 0.0))
    scene = bpy.context.scene
    scene.camera = bpy.data.objects["Camera"]
    scene.render.resolution_x, scene.render.resolution_y = 960, 720
    with override("VIEW_3D"):
        bpy.ops.view3d.camera_to_view()
    camera_data = scene.camera.data
    camera_data.type = "ORTHO"
    camera_data.ortho_scale = 5.0


@step()
def camera_shot():
    shot("quickstart_7.png")


# 8. F12.
@step()
def render():
    bpy.ops.render.render()
    # Where F12 shows its result: an Image Editor on "Render Result" (the area changes type
    # here; its regions exist only after the next redraw).
    image_area = area("PROPERTIES")
    image_area.type = "IMAGE_EDITOR"
    image_area.spaces[0].image = bpy.data.images["Render Result"]


@step()
def render_fit():
    image_area = area("IMAGE_EDITOR")
    with bpy.context.temp_override(area=image_area,
                                   region=next(r for r in image_area.regions if r.type == "WINDOW")):
        bpy.ops.screen.screen_full_area()


@step()
def render_zoom():
    image_area = area("IMAGE_EDITOR")
    with bpy.context.temp_override(area=image_area,
                                   region=next(r for r in image_area.regions if r.type == "WINDOW")):
        bpy.ops.image.view_all(fit_view=True)


@step()
def render_shot():
    shot("quickstart_8.png")
    bpy.ops.screen.back_to_previous()


# 9. The animation: Render › Render Animation (or `blender -b shot.blend -a` on a farm); the
#    frames 1, 12 and 24 side by side.
@step()
def animation():
    scene = bpy.context.scene
    frames = []
    for frame in (1, 12, 24):
        scene.frame_set(frame)
        path = os.path.join(OUT, f"quickstart_frame_{frame}.png")
        scene.render.filepath = path
        bpy.ops.render.render(write_still=True)
        image = bpy.data.images.load(path)
        pixels = np.empty(image.size[0] * image.size[1] * 4, dtype=np.float32)
        image.pixels.foreach_get(pixels)
        frames.append(pixels.reshape(image.size[1], image.size[0], 4))
        bpy.data.images.remove(image)
        os.remove(path)
    gap = np.ones((frames[0].shape[0], 12, 4), dtype=np.float32)
    strip = np.concatenate([frames[0], gap, frames[1], gap, frames[2]], axis=1)
    out = bpy.data.images.new("Strip", strip.shape[1], strip.shape[0])
    out.pixels.foreach_set(strip.ravel())
    out.filepath_raw, out.file_format = os.path.join(OUT, "quickstart_9.png"), "PNG"
    out.save()


# The magic wand, for docs/animating.md: coins.png (python3-skimage) in the Image Editor, the
# Intelligent Scissors started as its sidebar button starts it (the operator, invoked in the
# editor), seeds clicked round a coin with xdotool, the live path following the mouse.
COINS = "/usr/lib/python3/dist-packages/skimage/data/coins.png"
COIN, COIN_RADIUS = (334.0, 259.0), 29.0  # pixels, origin bottom-left


@step()
def scissors_open():
    area("IMAGE_EDITOR").type = "PROPERTIES"  # F12's Image Editor back to the Properties
    a = area("VIEW_3D")
    a.type = "IMAGE_EDITOR"
    a.spaces[0].image = bpy.data.images.load(COINS, check_existing=True)


@step()
def scissors_fit():
    a = area("IMAGE_EDITOR")
    with bpy.context.temp_override(area=a, region=next(r for r in a.regions if r.type == "WINDOW")):
        bpy.ops.image.view_all(fit_view=True)


@step()
def scissors_start():
    a = area("IMAGE_EDITOR")
    with bpy.context.temp_override(area=a, region=next(r for r in a.regions if r.type == "WINDOW")):
        bpy.ops.livecanvas.scissors_region("INVOKE_DEFAULT", follow="EDGES", density=3000)


def coin_point(degrees):
    a = area("IMAGE_EDITOR")
    region = next(r for r in a.regions if r.type == "WINDOW")
    image = a.spaces[0].image
    t = math.radians(degrees)
    u = (COIN[0] + COIN_RADIUS * math.cos(t)) / image.size[0]
    v = (COIN[1] + COIN_RADIUS * math.sin(t)) / image.size[1]
    return screen_point(a, region, *region.view2d.view_to_region(u, v, clip=False))


def input_sequence(actions, interval=0.4):
    """Sends each xdotool action from its own timer step: Blender reads the X events between
    steps, and takes a click where the last motion it read left the mouse."""
    if actions:
        xdotool(*actions[0])
        bpy.app.timers.register(lambda: input_sequence(actions[1:], interval), first_interval=interval)
    return None


@step(delay=7.0)
def scissors_clicks():
    actions = []
    for degrees in (10, 80, 150, 220):
        actions += [("mousemove", *coin_point(degrees - 5)), ("mousemove", *coin_point(degrees)), ("click", 1)]
    actions += [("mousemove", *coin_point(260)), ("mousemove", *coin_point(290))]
    input_sequence(actions)


@step()
def scissors_shot():
    shot("ui_scissors.png")
    xdotool("key", "Return")


def run_steps(steps, label, index=0):
    """Runs steps [(fn, delay)] one per timer step, each `delay` seconds after the last, then
    quits Blender."""
    if index == len(steps):
        bpy.ops.wm.quit_blender()
        return None
    fn, delay = steps[index]
    print(f"{label}: {fn.__name__}", flush=True)
    fn()
    bpy.app.timers.register(lambda: run_steps(steps, label, index + 1), first_interval=delay)
    return None


if __name__ == "__main__":
    bpy.app.timers.register(lambda: run_steps(STEPS, "quickstart"), first_interval=2.0)

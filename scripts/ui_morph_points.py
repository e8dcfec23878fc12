"""Runs in Blender's UI (under Xvfb, from scripts/make_ui_screenshots.sh): picks a morph's
corresponding points as docs/animating.md tells a user to — the cat in one Image Editor, the
astronaut's face in another, Pick Points, then a click on each feature of A and its partner on
B, with real clicks through xdotool — and takes the screenshots of that page into the folder
after `--` (ui_morph_points.png, ui_morph_result.png)."""
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ui_quickstart as ui  # noqa: E402  (its helpers; its own steps are not run on import)

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "examples"))
DATA = "/usr/lib/python3/dist-packages/skimage/data"
# The example's points (scripts/examples/morph_faces.py), from each picture's top-left.
from morph_faces import ASTRONAUT, CAT, FACE_BOX  # noqa: E402

OUT = sys.argv[sys.argv.index("--") + 1]
STEPS = []
step = lambda delay=1.5: (lambda fn: (STEPS.append((fn, delay)), fn)[1])


def editors():
    """The two Image Editors, left (A) then right (B)."""
    found = sorted((a for a in bpy.context.screen.areas if a.type == "IMAGE_EDITOR"), key=lambda a: a.x)
    return found[0], found[1]


def window_region(a):
    return next(r for r in a.regions if r.type == "WINDOW")


def face_image():
    full = bpy.data.images.load(os.path.join(DATA, "astronaut.png"))
    w, h = full.size
    px = np.empty(w * h * 4, np.float32)
    full.pixels.foreach_get(px)
    left, top, right, bottom = FACE_BOX
    rows = px.reshape(h, w, 4)[h - bottom:h - top, left:right]  # Blender's rows: bottom first
    face = bpy.data.images.new("AstronautFace", right - left, bottom - top, alpha=True)
    face.pixels.foreach_set(np.ascontiguousarray(rows).ravel())
    return face


@step()
def open_images():
    scene = bpy.context.scene
    for name in ("Cube",):
        if name in bpy.data.objects:
            bpy.data.objects.remove(bpy.data.objects[name])
    scene.render.engine = "LIVECANVAS"
    scene.view_settings.view_transform = "Standard"  # as Use Standard View sets it (Filmic greys the paper)
    # The sidebar beside the image rather than over it, so that no point hides under the panel.
    bpy.context.preferences.system.use_region_overlap = False
    a = ui.area("VIEW_3D")
    a.type = "IMAGE_EDITOR"
    a.spaces[0].image = bpy.data.images.load(os.path.join(DATA, "chelsea.png"))
    with bpy.context.temp_override(area=a, region=window_region(a)):
        bpy.ops.screen.area_split(direction="VERTICAL", factor=0.5)


@step()
def show_both():
    left, right = editors()
    right.spaces[0].image = face_image()
    right.spaces[0].show_region_ui = True
    setup = bpy.context.scene.livecanvas.morph
    setup.image_a, setup.image_b = left.spaces[0].image, right.spaces[0].image
    setup.frame_start, setup.frame_end, setup.size, setup.columns = 1, 24, 3.0, 48
    for a in (left, right):
        with bpy.context.temp_override(area=a, region=window_region(a)):
            bpy.ops.image.view_all(fit_view=True)


@step()
def open_tab():
    """The sidebar's LiveCanvas tab: the last of the tab strip at its right edge."""
    _, right = editors()
    sidebar = next(r for r in right.regions if r.type == "UI")
    x, y = ui.screen_point(right, sidebar, sidebar.width - 9, sidebar.height - int(os.environ.get("LC_TAB_Y", "250")))
    ui.xdotool("mousemove", x, y, "sleep", 0.3, "click", 1)


@step()
def probe_shot():
    if os.environ.get("LC_PROBE"):
        ui.shot("probe.png")


@step()
def pick():
    left, _ = editors()
    with bpy.context.temp_override(area=left, region=window_region(left)):
        bpy.ops.livecanvas.morph_points_pick("INVOKE_DEFAULT")


def on_image(a, x, y_from_top):
    """Screen point of a pixel given from the picture's top-left, in editor a."""
    region = window_region(a)
    image = a.spaces[0].image
    u, v = x / image.size[0], 1.0 - y_from_top / image.size[1]
    return ui.screen_point(a, region, *region.view2d.view_to_region(u, v, clip=False))


@step(delay=12.0)
def clicks():
    left, right = editors()
    actions = []
    for (xa, ya), (xb, yb) in zip(CAT, ASTRONAUT):
        for a, (x, y) in ((left, (xa, ya)), (right, (xb - FACE_BOX[0], yb - FACE_BOX[1]))):
            sx, sy = on_image(a, x, y)
            actions += [("mousemove", sx + 3, sy), ("mousemove", sx, sy), ("click", 1)]
    ui.input_sequence(actions, interval=0.25)


@step()
def points_shot():
    ui.shot("ui_morph_points.png")
    ui.xdotool("key", "Return")


@step(delay=3.0)
def morph():
    left, _ = editors()
    with bpy.context.temp_override(area=left, region=window_region(left)):
        result = bpy.ops.livecanvas.morph_points_run()
    print(f"morph_points: {result}", flush=True)
    region = bpy.context.active_object
    region.livecanvas.style = "BRUSH"
    region.livecanvas.stroke.size, region.livecanvas.stroke.follow_reference = 0.06, True
    region.livecanvas.particle_passes[0].count = 8000
    left.type = "VIEW_3D"
    space = ui.top_view(distance=3.6)
    space.show_region_ui = False
    space.shading.type = "RENDERED"
    space.overlay.show_overlays = False
    bpy.context.scene.frame_set(12)


@step(delay=4.0)
def result_shot():
    ui.shot("ui_morph_result.png")


bpy.app.timers.register(lambda: ui.run_steps(STEPS, "morph points"), first_interval=2.0)

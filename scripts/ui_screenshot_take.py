"""Runs in Blender's UI (under Xvfb): takes the screenshots for docs/images/ and quits.
Arguments after `--`: the output folder."""
import os
import sys

import bpy

OUT = sys.argv[sys.argv.index("--") + 1]
REGION = "BezierCircle_LiveCanvas"


def full_area(kind):
    for area in bpy.context.screen.areas:
        if area.type == kind:
            window_region = next(r for r in area.regions if r.type == "WINDOW")
            with bpy.context.temp_override(area=area, region=window_region):
                bpy.ops.screen.screen_full_area()
            return


def step_properties():
    obj = bpy.data.objects[REGION]
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    for area in bpy.context.screen.areas:
        if area.type == "PROPERTIES":
            area.spaces[0].context = "OBJECT"
    full_area("PROPERTIES")
    bpy.app.timers.register(shot_properties, first_interval=1.5)


def shot_properties():
    bpy.ops.screen.screenshot(filepath=os.path.join(OUT, "ui_handles_panel.png"))
    bpy.ops.screen.back_to_previous()
    bpy.app.timers.register(step_viewport, first_interval=0.5)


def step_viewport():
    full_area("VIEW_3D")
    for area in bpy.context.screen.areas:
        if area.type == "VIEW_3D":
            space = area.spaces[0]
            space.region_3d.view_perspective = "ORTHO"
            space.region_3d.view_rotation = (1, 0, 0, 0)  # top view
            space.region_3d.view_location = (0.3, 0.0, 0.0)
            space.region_3d.view_distance = 3.2
            space.overlay.show_wireframes = True
            space.show_region_ui = True
            for region in area.regions:
                if region.type == "UI":
                    pass
    bpy.app.timers.register(shot_viewport, first_interval=1.5)


def shot_viewport():
    bpy.ops.screen.screenshot(filepath=os.path.join(OUT, "ui_viewport_deformed.png"))
    bpy.context.scene.livecanvas.onion.use = True  # ghosts of frames 1 and 21 around frame 11
    for area in bpy.context.screen.areas:
        if area.type == "VIEW_3D":
            area.spaces[0].overlay.show_wireframes = False
            area.tag_redraw()
    bpy.app.timers.register(shot_onion, first_interval=1.5)


def shot_onion():
    bpy.ops.screen.screenshot(filepath=os.path.join(OUT, "ui_onion_skin.png"))
    bpy.context.scene.livecanvas.onion.use = False
    for area in bpy.context.screen.areas:
        if area.type == "VIEW_3D":
            area.spaces[0].shading.type = "RENDERED"  # the LIVECANVAS preview (view_draw)
    bpy.app.timers.register(shot_rendered, first_interval=2.0)


def shot_rendered():
    bpy.ops.screen.screenshot(filepath=os.path.join(OUT, "ui_viewport_rendered.png"))
    bpy.ops.wm.quit_blender()


bpy.app.timers.register(step_properties, first_interval=1.0)

"""Builds the demo scene inside Blender and renders it: a ball region that bounces across the
frame over a few key frames and squashes on each landing (two ARAP handles), drawn by the
LIVECANVAS engine: the ball in the BRUSH style — brush stamps born once on its mesh, coloured
from a beach-ball image reference and carried by the mesh as it squashes — its shadow in
HALFTONE dots, the floor in SKETCHY pencil lines over FACES, on a paper grain.

Run by scripts/render_demo.py:  blender -b --factory-startup --python demo_scene.py -- OUT_DIR
"""
import os
import sys

import addon_utils
import bpy
import numpy as np


def keyframes(obj, keys):
    for frame, (x, y) in keys:
        obj.location = (x, y, 0.0)
        obj.keyframe_insert("location", frame=frame)


def region_from_curve(curve_obj, color, density, seed=0):
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    curve_obj.select_set(True)
    bpy.context.view_layer.objects.active = curve_obj
    result = bpy.ops.livecanvas.mesh_from_region(density=density, seed=seed)
    assert result == {"FINISHED"}, result
    obj = bpy.context.active_object
    obj.livecanvas.particle_passes.clear()  # the demo sets its own passes
    obj.livecanvas.color = color
    curve_obj.hide_render = curve_obj.hide_viewport = True
    return obj


def add_handle(obj, select):
    """Makes the vertices where select(x, y) holds a handle, through the real operator."""
    mesh = obj.data
    co = [v.co for v in mesh.vertices]
    bpy.context.view_layer.objects.active = obj
    # Edge and face selection cleared through Edit Mode (foreach_set on edges crashes Blender 5.0).
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="DESELECT")
    bpy.ops.object.mode_set(mode="OBJECT")
    mesh.vertices.foreach_set("select", [bool(select(c.x, c.y)) for c in co])
    bpy.ops.object.mode_set(mode="EDIT")
    assert bpy.ops.livecanvas.add_handle() == {"FINISHED"}
    bpy.ops.object.mode_set(mode="OBJECT")
    return obj.livecanvas.handles[-1].object


def squash_on_landings(handles, landings):
    """Keys the handles to squash the ball on each landing (top down, sides out) and back to
    rest three frames either side. handles: {name: (object, (dx, dy) at full squash)}."""
    for obj, (dx, dy) in handles.values():
        rest = obj.location.copy()
        for frame in landings:
            for f, amount in ((frame - 3, 0.0), (frame, 1.0), (frame + 3, 0.0)):
                obj.location.x = rest.x + dx * amount
                obj.location.y = rest.y + dy * amount
                obj.keyframe_insert("location", frame=f)
        obj.location = rest


def beach_ball_image(size=256):
    """Six coloured segments around a white cap, made here and packed into the .blend."""
    y, x = (np.mgrid[0:size, 0:size] + 0.5) / size * 2.0 - 1.0
    colours = np.array([(0.85, 0.10, 0.08), (0.95, 0.75, 0.05), (0.10, 0.35, 0.80),
                        (0.90, 0.90, 0.85), (0.10, 0.55, 0.25), (0.95, 0.45, 0.05)], np.float32)
    segment = ((np.arctan2(y, x) + np.pi) / (2 * np.pi) * 6).astype(int) % 6
    rgb = colours[segment]
    rgb[np.hypot(x, y) < 0.22] = (0.97, 0.97, 0.95)
    pixels = np.concatenate([rgb, np.ones((size, size, 1), np.float32)], axis=2)
    image = bpy.data.images.new("BeachBall", size, size, float_buffer=True)
    image.pixels.foreach_set(pixels.ravel())
    image.pack()
    return image


def build():
    """The demo scene; returns its objects by name (the bouncing-ball example reuses it)."""
    bpy.ops.wm.read_factory_settings(use_empty=True)
    addon_utils.enable("livecanvas", default_set=True)
    scene = bpy.context.scene
    scene.render.engine = "LIVECANVAS"
    scene.render.resolution_x, scene.render.resolution_y = 960, 540
    scene.render.resolution_percentage = 100
    scene.frame_start, scene.frame_end = 1, 48
    scene.render.fps = 24
    scene.view_settings.view_transform = "Standard"
    scene.livecanvas.paper_color = (0.93, 0.90, 0.82)

    cam_data = bpy.data.cameras.new("Camera")
    cam_data.type = "ORTHO"
    cam_data.ortho_scale = 16.0
    camera = bpy.data.objects.new("Camera", cam_data)
    camera.location = (0.0, 0.0, 10.0)
    scene.collection.objects.link(camera)
    scene.camera = camera

    bpy.ops.curve.primitive_bezier_circle_add(radius=1.0)
    ball = region_from_curve(bpy.context.active_object, (0.80, 0.18, 0.10, 1.0), density=120, seed=1)
    ball.name = "Ball"
    # Three bounces from left to right; the floor is at y = -3.
    keys = [(1, (-6.5, 2.5)), (9, (-4.5, -2.0)), (17, (-2.0, 1.2)), (25, (0.5, -2.0)),
            (33, (2.8, 0.4)), (41, (5.0, -2.0)), (48, (6.5, -1.2))]
    keyframes(ball, keys)
    # Squash and stretch: the bottom of the ball stays, its top comes down on each landing.
    ball.livecanvas.deformer = "ARAP"
    squash = {
        "bottom": (add_handle(ball, lambda x, y: y < -0.85), (0.0, 0.0)),
        "top": (add_handle(ball, lambda x, y: y > 0.85), (0.0, -0.25)),
    }
    squash_on_landings(squash, (9, 25, 41))
    # Brush stamps born once on the ball's rest mesh, coloured by the image where they were born.
    ball.livecanvas.style = "BRUSH"
    stroke = ball.livecanvas.stroke
    stroke.brush, stroke.size, stroke.aspect = "ROUND", 0.16, 1.8
    stroke.follow_reference, stroke.angle_jitter, stroke.size_jitter, stroke.color_jitter = True, 0.3, 0.3, 0.12
    bpy.context.view_layer.objects.active = ball
    assert bpy.ops.livecanvas.particle_pass_add(distribution="BLUE_NOISE", count=1600, seed=2) == {"FINISHED"}
    assert bpy.ops.livecanvas.reference_add(kind="IMAGE", image=beach_ball_image().name, alignment="FIT") == {"FINISHED"}

    bpy.ops.mesh.primitive_plane_add(size=1.0)
    floor_src = bpy.context.active_object
    floor_src.scale = (16.0, 2.5, 1.0)
    bpy.ops.object.transform_apply(scale=True)
    floor_src.location = (0.0, -4.25, -1.0)
    floor = region_from_curve(floor_src, (0.25, 0.35, 0.30, 1.0), density=4)
    floor.name = "Floor"
    floor.livecanvas.order_offset = -1

    # The floor's grass: pencil lines over the flat green.
    bpy.ops.mesh.primitive_plane_add(size=1.0)
    grass_src = bpy.context.active_object
    grass_src.scale = (16.0, 2.5, 1.0)
    bpy.ops.object.transform_apply(scale=True)
    grass_src.location = (0.0, -4.25, -0.9)
    grass = region_from_curve(grass_src, (0.1, 0.2, 0.12, 1.0), density=4)
    grass.name = "Grass"
    grass.livecanvas.style = "SKETCHY"
    grass.livecanvas.stroke.use_reference_color = False
    grass.livecanvas.stroke.pencil_color = (0.08, 0.16, 0.10, 0.8)
    grass.livecanvas.stroke.angle, grass.livecanvas.stroke.length, grass.livecanvas.stroke.width = 1.45, 0.35, 0.03
    bpy.context.view_layer.objects.active = grass
    assert bpy.ops.livecanvas.particle_pass_add(distribution="BLUE_NOISE", count=1800, seed=3) == {"FINISHED"}

    # The ball's shadow on the floor: halftone dots, following the ball along x.
    bpy.ops.curve.primitive_bezier_circle_add(radius=1.0)
    shadow_src = bpy.context.active_object
    shadow_src.scale = (1.1, 0.25, 1.0)
    bpy.ops.object.transform_apply(scale=True)
    shadow = region_from_curve(shadow_src, (0.05, 0.06, 0.05, 1.0), density=60, seed=4)
    shadow.name = "Shadow"
    shadow.livecanvas.style = "HALFTONE"
    shadow.livecanvas.stroke.use_reference_color = False
    shadow.livecanvas.stroke.pencil_color = (0.05, 0.07, 0.05, 0.9)
    shadow.livecanvas.stroke.dot_size, shadow.livecanvas.stroke.threshold = 0.06, 0.0
    bpy.context.view_layer.objects.active = shadow
    assert bpy.ops.livecanvas.particle_pass_add(distribution="BLUE_NOISE", count=220, seed=5) == {"FINISHED"}
    assert bpy.ops.livecanvas.reference_add(kind="RADIAL") == {"FINISHED"}
    gradient = shadow.livecanvas.references[0]
    gradient.color, gradient.color_b = (0.0, 0.0, 0.0, 1.0), (1.0, 1.0, 1.0, 1.0)
    gradient.gradient_start, gradient.gradient_end = (0.5, 0.5), (0.5, 1.0)
    for frame, (x, _) in keys:
        shadow.location = (x, -3.05, -0.5)
        shadow.keyframe_insert("location", frame=frame)
    scene.livecanvas.paper_texture = "GRAIN"
    scene.livecanvas.paper_strength = 0.25
    return {"Ball": ball, "Floor": floor, "Grass": grass, "Shadow": shadow}


def main(out_dir):
    build()
    scene = bpy.context.scene
    os.makedirs(out_dir, exist_ok=True)
    scene.render.image_settings.file_format = "PNG"
    scene.render.filepath = os.path.join(out_dir, "frame_")
    bpy.ops.wm.save_as_mainfile(filepath=os.path.join(out_dir, "demo.blend"))
    bpy.ops.render.render(animation=True)


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1])

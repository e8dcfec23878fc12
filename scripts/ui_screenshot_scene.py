"""Builds a small scene for the UI screenshots (run in `blender -b`): a meshed circle with two
handles, the right one moved and turned, drawn with DOTS coloured by a radial gradient
reference. Saved to the path after `--`."""
import sys

import addon_utils
import bpy
import numpy as np


def select_vertices(mesh, mask):
    mesh.vertices.foreach_set("select", mask)
    mesh.edges.foreach_set("select", np.zeros(len(mesh.edges), bool))
    mesh.polygons.foreach_set("select", np.zeros(len(mesh.polygons), bool))


def main(path):
    bpy.ops.wm.read_factory_settings(use_empty=False)
    addon_utils.enable("livecanvas", default_set=True)
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    bpy.ops.curve.primitive_bezier_circle_add(radius=1)
    bpy.ops.livecanvas.mesh_from_region(density=150)
    region = bpy.context.active_object
    region.livecanvas.particle_passes.clear()  # the scene sets its own pass
    co = np.empty(len(region.data.vertices) * 3)
    region.data.vertices.foreach_get("co", co)
    co = co.reshape(-1, 3)
    for mask in (co[:, 0] < -0.8, co[:, 0] > 0.8):
        select_vertices(region.data, mask)
        bpy.ops.object.mode_set(mode="EDIT")
        bpy.ops.livecanvas.add_handle()
        bpy.ops.object.mode_set(mode="OBJECT")
    # Pose keys at frames 1 (rest), 11 (the pose the screenshots show) and 21, for onion skins.
    moved = region.livecanvas.handles[1].object
    scene = bpy.context.scene
    bpy.context.view_layer.objects.active = region
    for frame, (dx, dy, angle) in ((1, (0.0, 0.0, 0.0)), (11, (0.6, 0.0, 0.6)), (21, (0.3, -0.5, -0.5))):
        scene.frame_set(frame)
        rest = moved.matrix_world.copy() if frame == 1 else rest
        moved.location = (rest.translation.x + dx, rest.translation.y + dy, rest.translation.z)
        moved.rotation_euler.z = angle
        bpy.ops.livecanvas.key_pose()
    scene.frame_set(11)
    onion = scene.livecanvas.onion
    onion.mode, onion.before, onion.after = "KEYFRAMES", 1, 1
    region.livecanvas.style = "DOTS"
    region.livecanvas.dot_size = 0.035
    bpy.ops.livecanvas.particle_pass_add(distribution="BLUE_NOISE", count=1500, seed=1)
    bpy.ops.livecanvas.reference_add(kind="RADIAL")
    reference = region.livecanvas.references[0]
    reference.color, reference.color_b = (0.95, 0.75, 0.1, 1.0), (0.7, 0.05, 0.1, 1.0)
    reference.gradient_start, reference.gradient_end = (0.5, 0.5), (0.5, 1.0)
    bpy.context.scene.render.engine = "LIVECANVAS"
    bpy.context.scene.view_settings.view_transform = "Standard"
    bpy.context.view_layer.update()
    bpy.context.view_layer.update()
    bpy.ops.wm.save_as_mainfile(filepath=path)


main(sys.argv[sys.argv.index("--") + 1])

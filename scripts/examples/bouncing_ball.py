"""The bouncing ball of thesis figures 4.7 and 4.8: the demo's ball in brush strokes, squashing
on each landing by two ARAP handles, with its deformed mesh and the handles' vertices drawn
over the strokes (the region's Mesh Overlay), so that one sees the mesh carry the strokes; the
camera follows the ball in close-up.

    blender -b --factory-startup --python scripts/examples/bouncing_ball.py -- --out DIR
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.dirname(HERE))
import bpy  # noqa: E402
import demo_scene  # noqa: E402
import example_kit as kit  # noqa: E402

if __name__ == "__main__":
    args = kit.options()
    objects = demo_scene.build()
    objects["Ball"].livecanvas.show_mesh_overlay = True
    # A close-up that follows the ball (a Copy Location constraint on x and y), so that the mesh
    # and its control points read as in the thesis's figure; the floor comes into view as it lands.
    camera = bpy.context.scene.camera
    camera.data.ortho_scale = 5.0
    follow = camera.constraints.new("COPY_LOCATION")
    follow.target, follow.use_z = objects["Ball"], False
    kit.finish("bouncing_ball", args)

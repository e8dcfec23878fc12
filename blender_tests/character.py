"""The test character every style renders (blender_tests/test_styles.py and the gallery,
scripts/make_style_gallery.py): a fish-like blob meshed from a curve, with a painted reference
image (bands of colour with hard edges, a dark eye, a light belly) and two ARAP handles, head
and tail, so that it can bend.
"""
import bpy
import numpy as np

import harness

SIZE = (320, 240)
SCALE = 4.0  # ortho scale: 80 px per unit at 320 px wide


def reference_image(name="FishPicture", size=256):
    y, x = (np.mgrid[0:size, 0:size] + 0.5) / size
    rgb = np.zeros((size, size, 3), np.float32)
    bands = np.floor(x * 5).astype(int)
    palette = np.array([(0.85, 0.30, 0.10), (0.95, 0.65, 0.10), (0.20, 0.45, 0.75),
                        (0.15, 0.60, 0.35), (0.70, 0.15, 0.35)], np.float32)
    rgb[:] = palette[bands % 5]
    belly = y < 0.35
    rgb[belly] = rgb[belly] * 0.35 + 0.62
    eye = np.hypot(x - 0.82, y - 0.6) < 0.06
    rgb[eye] = (0.03, 0.03, 0.05)
    image = bpy.data.images.new(name, size, size, float_buffer=True)
    image.pixels.foreach_set(np.concatenate([rgb, np.ones((size, size, 1), np.float32)], axis=2).ravel())
    image.pack()
    return image


def build(style="DOTS", count=1500, distribution="BLUE_NOISE"):
    """The character at rest under an orthographic camera; returns (object, tail handle)."""
    harness.ortho_camera(SCALE, size=SIZE)
    n = 96
    t = np.arange(n) * 2 * np.pi / n
    r = 1.0 + 0.18 * np.cos(2 * t) + 0.06 * np.cos(5 * t)
    curve = harness.circle_curve("FishOutline", 1.0, splines=[(0, 0, 1, n)])
    co = np.stack([1.5 * r * np.cos(t), 0.8 * r * np.sin(t), np.zeros(n), np.ones(n)], axis=1)
    curve.data.splines[0].points.foreach_set("co", co.ravel())
    harness.make_active(curve)
    assert bpy.ops.livecanvas.mesh_from_region(method="BUDGET", vertex_budget=900, seed=2) == {"FINISHED"}
    obj = bpy.context.active_object
    curve.hide_render = True
    obj.livecanvas.particle_passes.clear()  # the scene sets its own passes
    settings = obj.livecanvas
    settings.style = style
    assert bpy.ops.livecanvas.particle_pass_add(distribution=distribution, count=count, seed=4) == {"FINISHED"}
    assert bpy.ops.livecanvas.reference_add(kind="IMAGE", image=reference_image().name,
                                            alignment="STRETCH") == {"FINISHED"}
    harness.add_handle(obj, lambda p: p[:, 0] > 1.3)   # head
    tail, _ = harness.add_handle(obj, lambda p: p[:, 0] < -1.3)
    return obj, tail


def bend(tail, amount):
    """Swings the tail handle up by `amount` (radians about the head side)."""
    tail.rotation_euler.z = amount
    tail.location.y = 0.8 * np.sin(amount)

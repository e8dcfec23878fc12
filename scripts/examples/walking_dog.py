"""The walking dog of thesis §5.4–5.6 (figures 5.4–5.6): a character made of one region per
body part — body, head, ear, tail and four legs — parented to the body, each with its own
handles, walking in place on a four-beat cycle (keys eased by the timing presets, repeated by
Blender's Cycles F-curve modifier) while a tween translates the background's mesh grid under
it. One coat picture colours every part (a Shared Bounds reference over the whole dog).

    blender -b --factory-startup --python scripts/examples/walking_dog.py -- --out DIR [--style BRUSH|SAND|MESH]

MESH draws every part's mesh with its handles' vertices in red over a flat background grid,
as figure 5.4 shows the key frames.

The far legs draw behind the body (Order Offset −1), the near legs and the head in front of it
(+1), the ear over the head (+2), each part hiding what lies behind it. Each leg's top reaches well into the body, and its hip
handle holds all of the leg under the body rigid, so the leg bends only below the belly and
the joint never opens however the paw swings.
"""
import math
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import example_kit as kit  # noqa: E402

CYCLE = 24          # frames per walk cycle (two steps of each leg pair)
CYCLES = 4          # the shot: 96 frames
STRIDE = 1.4        # how far a paw travels on the ground in one stance phase (units)
GROUND = -3.2       # where the paws stand
# Leg x at rest, phase in the cycle (frames), near (in front of the body) or far.
LEGS = {"LegBackNear": (-1.35, 0, True), "LegFrontNear": (1.45, 6, True),
        "LegBackFar": (-1.7, 12, False), "LegFrontFar": (1.1, 18, False)}


def coat_image(name="Coat", shade=1.0, size=256):
    """The dog's coat over the whole dog's box: warm brown, darker along the back, a pale chest
    and muzzle, a few patches; shade < 1 darkens it (the far legs, in the body's shadow)."""
    y, x = (np.mgrid[0:size, 0:size] + 0.5) / size  # row 0 at the top of the picture
    brown, dark, pale = np.array([0.62, 0.38, 0.18]), np.array([0.33, 0.18, 0.08]), np.array([0.93, 0.85, 0.70])
    back = np.clip(1.0 - y * 2.6, 0, 1)[..., None]
    rgb = brown * (1 - back) + dark * back
    chest = np.clip(1.0 - np.hypot((x - 0.8) / 0.1, (y - 0.5) / 0.16), 0, 1)[..., None]
    muzzle = np.clip(1.0 - np.hypot((x - 0.97) / 0.05, (y - 0.42) / 0.07), 0, 1)[..., None]
    rgb = rgb * (1 - chest) + pale * chest
    rgb = rgb * (1 - muzzle) + pale * muzzle
    for cx, cy, r in ((0.3, 0.42, 0.07), (0.5, 0.35, 0.05), (0.42, 0.5, 0.04)):
        rgb[np.hypot(x - cx, y - cy) < r] = dark
    rgb[y > 0.95] = dark  # the paws
    return kit.image_from_array(name, np.concatenate([rgb * shade, np.ones((size, size, 1))], axis=2))


def landscape_image(width=1100, height=360):
    """The background: sky, two rows of hills, a meadow and a path, as wide as the shot scrolls."""
    y, x = (np.mgrid[0:height, 0:width] + 0.5)
    u, v = x / width, 1.0 - y / height  # v = 0 at the bottom
    sky = np.array([0.55, 0.75, 0.92]) * (1 - v[..., None] * 0.3) + np.array([0.9, 0.93, 0.95]) * (v[..., None] * 0.3)
    rgb = sky.copy()
    far = 0.52 + 0.06 * np.sin(u * 19.0) + 0.03 * np.sin(u * 41.0 + 1.0)
    near = 0.38 + 0.05 * np.sin(u * 11.0 + 2.0) + 0.02 * np.sin(u * 53.0)
    rgb[v < far] = (0.45, 0.62, 0.45)
    rgb[v < near] = (0.30, 0.55, 0.25)
    path = (v > 0.07) & (v < 0.16)
    rgb[path] = (0.78, 0.66, 0.45)
    # Trees along the far hills, so that the motion of the background reads.
    for cx in np.arange(0.03, 1.0, 0.085):
        top = 0.52 + 0.06 * np.sin(cx * 19.0) + 0.03 * np.sin(cx * 41.0 + 1.0)
        crown = np.hypot((u - cx) * width / height, v - top - 0.07) < 0.05
        trunk = (np.abs(u - cx) * width / height < 0.008) & (v > top - 0.01) & (v < top + 0.04)
        rgb[trunk] = (0.35, 0.25, 0.15)
        rgb[crown] = (0.15, 0.40, 0.18)
    return kit.image_from_array("Landscape", np.concatenate([rgb, np.ones((height, width, 1))], axis=2))


def tail_outline():
    """A tapering tail from the rump up and back."""
    base, tip = np.array([-1.9, 0.35]), np.array([-3.3, 1.5])
    axis = (tip - base) / np.linalg.norm(tip - base)
    side = np.array([-axis[1], axis[0]])
    t = np.linspace(0, 1, 24)
    width = 0.2 * (1 - t) + 0.07 * t
    spine = base + (tip - base) * t[:, None]
    left, right = spine + side * width[:, None], spine - side * width[:, None]
    cap = [tip + 0.07 * (math.cos(a) * axis + math.sin(a) * side) for a in np.linspace(math.pi / 2, -math.pi / 2, 9)]
    return np.vstack([right, cap, left[::-1]])


BODY = (0.0, 0.0, 2.3, 0.95)  # the body's ellipse: centre, radii


def inside_body(p, shrink=0.97):
    cx, cy, rx, ry = BODY
    return ((p[:, 0] - cx) / (rx * shrink)) ** 2 + ((p[:, 1] - cy) / (ry * shrink)) ** 2 < 1.0


def build(style="BRUSH"):
    """The whole scene; returns {part name: object} (the test reads the rig from it)."""
    scene = kit.new_scene(frame_end=CYCLE * CYCLES)
    sand = style == "SAND"
    parts = {}
    parts["Body"] = kit.region("Body", kit.ellipse(*BODY, n=80), vertex_budget=700, seed=1)
    parts["Head"] = kit.boolean_region("Head", kit.ellipse(2.3, 1.0, 0.85, 0.8), kit.ellipse(3.15, 0.75, 0.7, 0.4),
                                       "UNION", vertex_budget=400, seed=2)
    parts["Ear"] = kit.region("Ear", kit.ellipse(2.05, 1.45, 0.24, 0.55, turn=-0.45), vertex_budget=120, seed=3)
    parts["Tail"] = kit.region("Tail", tail_outline(), vertex_budget=200, seed=4)
    for name, (x, _, near) in LEGS.items():
        parts[name] = kit.region(name, kit.capsule(x, 0.1, GROUND, 0.55), vertex_budget=300, seed=5)
    body = parts["Body"]
    order = {"Body": 0, "Head": 1, "Ear": 2, "Tail": -1}
    for name, part in parts.items():
        near = LEGS[name][2] if name in LEGS else True
        part.livecanvas.order_offset = order.get(name, 1 if near else -1)
        # Cut-out parts: a part in front hides what it overlaps (the far legs' and the tail's
        # tops under the body, the body under the near legs' tops), so that see-through
        # strokes (sand, brush) do not pile up darker where two parts overlap.
        part.livecanvas.hide_behind = True
        if part is not body:
            kit.parent(part, body)
    # Each part deforms by its own handles, ARAP with the fold-free repair: a swinging leg bends
    # hard at the knee, and no triangle may turn inside out.
    for part in parts.values():
        part.livecanvas.deformer = "ARAP"
        part.livecanvas.fold_free = True
    paws = {}
    for name, (x, phase, _) in LEGS.items():
        leg = parts[name]
        kit.add_handle(leg, inside_body)  # hip: all of the leg under the body, held rigid
        paws[name] = kit.add_handle(leg, lambda p: p[:, 1] < GROUND + 0.45)
    head = parts["Head"]
    kit.add_handle(head, lambda p: np.hypot(p[:, 0] - 2.05, p[:, 1] - 0.75) < 0.35)  # the neck, inside the body
    nose = kit.add_handle(head, lambda p: p[:, 0] > 3.45)
    tail = parts["Tail"]
    kit.add_handle(tail, lambda p: np.hypot(p[:, 0] + 1.9, p[:, 1] - 0.35) < 0.3)
    tail_tip = kit.add_handle(tail, lambda p: np.hypot(p[:, 0] + 3.3, p[:, 1] - 1.5) < 0.3)

    # The walk: each paw slides back along the ground during its stance (linear, at the
    # ground's speed) and swings forward, lifted, during its swing (eased).
    for name, (_, phase, _) in LEGS.items():
        paw = paws[name]
        x0, y0 = paw.location.x, paw.location.y
        frames = [1 + phase + f for f in (0, 6, 12, 18, 24)]
        kit.key_cycle(paw, "location", [x0 + STRIDE / 2, x0, x0 - STRIDE / 2, x0, x0 + STRIDE / 2], frames, index=0,
                      timing="LINEAR")
        kit.key_cycle(paw, "location", [y0, y0, y0, y0 + 0.45, y0], frames, index=1)
        kit.key_cycle(paw, "rotation_euler", [-0.2, 0.0, 0.25, 0.0, -0.2], frames, index=2)
    # The head nods twice a cycle, the tail wags once.
    kit.key_cycle(nose, "location", [nose.location.y, nose.location.y - 0.12, nose.location.y],
                  [1, 7, 13], index=1)
    ty = tail_tip.location.y
    kit.key_cycle(tail_tip, "location", [ty, ty - 0.45, ty, ty + 0.2, ty], [1, 7, 13, 19, 25], index=1)

    # The background: a mesh grid over the landscape, translated by a linear tween at the
    # ground's speed (the paws' stance), so that the dog walks in place on a moving world.
    # The frame shows x from -8 to 8, and the grid moves left by the shot's whole walk.
    travel = STRIDE / 12.0 * CYCLE * CYCLES
    ground = kit.region("Background", np.array([[-8.5, -4.6], [8.5 + travel, -4.6], [8.5 + travel, 4.6], [-8.5, 4.6]]),
                        z=-1.0, vertex_budget=2500, seed=6)
    ground.livecanvas.order_offset = -5
    speed = STRIDE / 12.0
    ground.location.x = 0.0
    ground.keyframe_insert("location", index=0, frame=1)
    ground.location.x = -speed * CYCLE * CYCLES
    ground.keyframe_insert("location", index=0, frame=1 + CYCLE * CYCLES)
    ground.location.x = 0.0
    for fc in kit.animated_fcurves(ground):
        for k in fc.keyframe_points:
            k.interpolation = "LINEAR"
    kit.select_only(ground)
    assert bpy.ops.livecanvas.reference_add(kind="IMAGE", image=landscape_image().name, alignment="STRETCH") == {"FINISHED"}

    # One coat picture over the whole dog.
    kit.select_only(body, *[p for p in parts.values() if p is not body])
    assert bpy.ops.livecanvas.reference_add(kind="IMAGE", image=coat_image().name, projection="SHARED",
                                            alignment="STRETCH") == {"FINISHED"}
    # The far legs are in the body's shadow: the same coat, placed the same way, darker; the ear
    # is the dark of the back.
    shade = coat_image("CoatShade", shade=0.7)
    for name in ("LegBackFar", "LegFrontFar"):
        parts[name].livecanvas.references[-1].image = shade
    ear = parts["Ear"].livecanvas.references[-1]
    ear.kind, ear.color = "COLOR", (0.28, 0.15, 0.07, 1.0)
    for i, part in enumerate(parts.values()):
        part.livecanvas.style = style
        part.livecanvas.show_mesh_overlay = style == "MESH"  # fig. 5.4: the meshes and their control points
        kit.particles_by_density(part, 420 if sand else 220, seed=10 + i)
    ground.livecanvas.style = "FACES" if style == "MESH" else style
    ground.livecanvas.show_mesh_overlay = style == "MESH"
    ground.livecanvas.color = (0.86, 0.88, 0.80, 1.0)  # the flat grid under the MESH drawing
    kit.particles(ground, 9000 if sand else 5000, seed=3)
    for part in list(parts.values()) + [ground]:
        s = part.livecanvas.stroke
        if sand:
            s.size, s.threshold = 0.2 if part is ground else 0.13, 0.4
        else:
            s.brush, s.size, s.aspect = "ROUND", 0.22 if part is ground else 0.14, 1.8
            s.follow_reference, s.angle_jitter, s.size_jitter, s.color_jitter = True, 0.3, 0.3, 0.08
    scene.livecanvas.paper_texture = "GRAIN"
    scene.livecanvas.paper_strength = 0.2
    return dict(parts, Background=ground)


if __name__ == "__main__":
    args = kit.options(extra={"--style": "BRUSH"})
    build(args.style)
    kit.finish("walking_dog", args)

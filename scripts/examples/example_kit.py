"""What every example script shares: the command line, an empty LiveCanvas scene with an
orthographic camera, outlines made into regions through the add-on's own operators, handles,
packed images, and the render into OUT (the .blend, PNG frames).

An example runs inside Blender with the add-on installed (`make examples` does that):
    blender -b --factory-startup --python scripts/examples/walking_dog.py -- --out DIR
Options after `--`: --out DIR (required), --resolution WxH (1280x720), --frames all|smoke|N,M,...
(smoke: the first, middle and last frame), --no-render (build and save the scene only).
"""
import argparse
import math
import os
import sys

import addon_utils
import bpy
import numpy as np


def animated_fcurves(obj):
    """An object's F-curves on every Blender (5.0 keeps them in the action's slotted layers)."""
    from livecanvas.blender.compat.fcurves import animated_fcurves as fcurves_of  # the add-on is enabled by now

    return fcurves_of(obj)


def options(extra=None):
    """The command line after `--`; extra: {"--name": default} options of one example."""
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(prog=os.path.basename(sys.argv[0]) if sys.argv else "example")
    parser.add_argument("--out", required=True, help="folder for the .blend and the frames")
    parser.add_argument("--resolution", default="1280x720", help="W x H in pixels")
    parser.add_argument("--frames", default="all", help="all, smoke (first, middle, last) or a list 1,12,24")
    parser.add_argument("--no-render", action="store_true", help="build and save the scene only")
    for flag, default in (extra or {}).items():
        parser.add_argument(flag, default=default)
    args = parser.parse_args(argv)
    try:
        args.width, args.height = (int(v) for v in args.resolution.lower().split("x"))
    except ValueError:
        parser.error(f"--resolution must look like 1280x720, not '{args.resolution}'")
    return args


def new_scene(frame_end, ortho_scale=16.0, paper=(0.94, 0.91, 0.84), fps=24):
    """An empty scene drawn by LiveCanvas: frames 1..frame_end, an orthographic camera looking
    down -Z at the XY plane, ortho_scale units across."""
    bpy.ops.wm.read_factory_settings(use_empty=True)
    addon_utils.enable("livecanvas", default_set=True)
    scene = bpy.context.scene
    scene.render.engine = "LIVECANVAS"
    scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage = 1280, 720, 100
    scene.frame_start, scene.frame_end = 1, frame_end
    scene.render.fps = fps
    scene.view_settings.view_transform = "Standard"
    scene.livecanvas.paper_color = paper
    camera_data = bpy.data.cameras.new("Camera")
    camera_data.type, camera_data.ortho_scale = "ORTHO", ortho_scale
    camera = bpy.data.objects.new("Camera", camera_data)
    camera.location = (0.0, 0.0, 20.0)
    scene.collection.objects.link(camera)
    scene.camera = camera
    return scene


def select_only(*objects):
    for o in bpy.context.view_layer.objects:
        o.select_set(False)
    for o in objects:
        o.select_set(True)
    bpy.context.view_layer.objects.active = objects[0]


def outline(name, points, z=0.0):
    """A closed poly curve through points (N, 2): the outline a user would draw."""
    data = bpy.data.curves.new(name + "Outline", "CURVE")
    spline = data.splines.new("POLY")
    spline.points.add(len(points) - 1)
    co = np.zeros((len(points), 4))
    co[:, :2], co[:, 3] = points, 1.0
    spline.points.foreach_set("co", co.ravel())
    spline.use_cyclic_u = True
    obj = bpy.data.objects.new(name + "Outline", data)
    obj.location.z = z
    bpy.context.scene.collection.objects.link(obj)
    return obj


def region(name, points, z=0.0, vertex_budget=600, seed=1, color=(0.5, 0.5, 0.5, 1.0), **meshing):
    """A LiveCanvas region meshed from an outline by Mesh from Region; the outline is hidden."""
    source = outline(name, points, z)
    select_only(source)
    result = bpy.ops.livecanvas.mesh_from_region(method="BUDGET", vertex_budget=vertex_budget, seed=seed, **meshing)
    assert result == {"FINISHED"}, (name, result)
    obj = bpy.context.active_object
    obj.name = obj.data.name = name
    obj.livecanvas.color = color
    obj.livecanvas.particle_passes.clear()  # each example sets its own passes
    source.hide_render = source.hide_viewport = True
    return obj


def boolean_region(name, a, b, operation, vertex_budget=600, seed=1, color=(0.5, 0.5, 0.5, 1.0)):
    """Region Boolean (thesis fig. 4.3) of two outlines (N, 2): a new region; both hidden."""
    source_a, source_b = outline(name + "A", a), outline(name + "B", b)
    select_only(source_a, source_b)
    result = bpy.ops.livecanvas.region_boolean(operation=operation, method="BUDGET", vertex_budget=vertex_budget,
                                               seed=seed)
    assert result == {"FINISHED"}, (name, result)
    obj = bpy.context.active_object
    obj.name = obj.data.name = name
    obj.livecanvas.color = color
    obj.livecanvas.particle_passes.clear()
    for s in (source_a, source_b):
        s.hide_render = s.hide_viewport = True
    return obj


def add_handle(obj, mask):
    """A handle on the vertices where mask(xy (V, 2)) is true, through Add Handle."""
    select_only(obj)
    co = np.empty(len(obj.data.vertices) * 3)
    obj.data.vertices.foreach_get("co", co)
    selected = mask(co.reshape(-1, 3)[:, :2])
    assert selected.any(), f"no vertex of '{obj.name}' for this handle"
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="DESELECT")
    bpy.ops.object.mode_set(mode="OBJECT")
    obj.data.vertices.foreach_set("select", selected)
    bpy.ops.object.mode_set(mode="EDIT")
    assert bpy.ops.livecanvas.add_handle() == {"FINISHED"}
    bpy.ops.object.mode_set(mode="OBJECT")
    return obj.livecanvas.handles[-1].object


def particles(obj, count, seed, distribution="BLUE_NOISE"):
    select_only(obj)
    assert bpy.ops.livecanvas.particle_pass_add(distribution=distribution, count=count, seed=seed) == {"FINISHED"}


def area(obj):
    """The region's mesh area in its own units."""
    co = np.empty(len(obj.data.vertices) * 3)
    obj.data.vertices.foreach_get("co", co)
    p = co.reshape(-1, 3)[:, :2]
    obj.data.calc_loop_triangles()
    tris = np.empty(len(obj.data.loop_triangles) * 3, np.int32)
    obj.data.loop_triangles.foreach_get("vertices", tris)
    a, b, c = (p[tris.reshape(-1, 3)[:, k]] for k in range(3))
    return float(np.abs(np.cross(b - a, c - a)).sum() / 2)


def particles_by_density(obj, per_unit_area, seed, distribution="BLUE_NOISE"):
    """A particle pass as dense as per_unit_area: parts of one character at one density, so
    that no part looks lighter or darker than its neighbour where they meet."""
    particles(obj, max(1, round(area(obj) * per_unit_area)), seed, distribution)


def parent(child, parent_obj):
    """Parents child to parent_obj, keeping where it is (as Ctrl P › Object, Keep Transform)."""
    world = child.matrix_world.copy()
    child.parent = parent_obj
    child.matrix_parent_inverse = parent_obj.matrix_world.inverted()
    child.matrix_world = world


def image_from_array(name, rgba):
    """A packed Blender image from an (H, W, 4) float array, row 0 at the top."""
    h, w = rgba.shape[:2]
    image = bpy.data.images.new(name, w, h, alpha=True, float_buffer=True)
    image.pixels.foreach_set(np.ascontiguousarray(rgba[::-1], dtype=np.float32).ravel())
    image.pack()
    return image


def load_image(path):
    """A Debian-packaged picture, loaded and packed so that the .blend carries it."""
    if not os.path.exists(path):
        raise SystemExit(f"{path} is missing: install Debian's python3-skimage (scripts/setup.sh does)")
    image = bpy.data.images.load(path)
    image.pack()
    return image


def ellipse(cx, cy, rx, ry, n=64, turn=0.0):
    t = np.arange(n) * 2 * math.pi / n
    x, y = rx * np.cos(t), ry * np.sin(t)
    c, s = math.cos(turn), math.sin(turn)
    return np.stack([cx + c * x - s * y, cy + s * x + c * y], axis=1)


def capsule(x, y_top, y_bottom, width, n=48):
    """A rounded bar from y_top down to y_bottom (a leg, a tail segment)."""
    r = width / 2
    top = [(x + r * math.cos(a), y_top - r + r * math.sin(a)) for a in np.linspace(0, math.pi, n // 2)]
    bottom = [(x + r * math.cos(a), y_bottom + r + r * math.sin(a)) for a in np.linspace(math.pi, 2 * math.pi, n // 2)]
    return np.array(top + bottom)


def key_cycle(obj, path, values, frames, index=-1, timing="EASE_IN_OUT"):
    """Keys obj.path (or one of its components) at frames with values, eases them with the
    timing preset, and repeats the cycle with the Cycles F-curve modifier."""
    for frame, value in zip(frames, values):
        if index >= 0:
            getattr(obj, path)[index] = value
        else:
            setattr(obj, path, value)
        obj.keyframe_insert(path, index=index, frame=frame)
    select_only(obj)
    every = animated_fcurves(obj)
    fcurves = [fc for fc in every if fc.data_path == path and (index < 0 or fc.array_index == index)]
    for fc in fcurves:
        for k in fc.keyframe_points:
            k.select_control_point = True
        if not any(m.type == "CYCLES" for m in fc.modifiers):
            fc.modifiers.new("CYCLES")
    for fc in every:
        if fc not in fcurves:
            for k in fc.keyframe_points:
                k.select_control_point = False
    assert bpy.ops.livecanvas.timing_preset(preset=timing) == {"FINISHED"}


def finish(name, args):
    """Saves OUT/<OUT's own name>.blend (e.g. walking_dog_sand.blend; `name` when OUT has none)
    and renders the frames asked for into OUT/frame_####.png."""
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y = args.width, args.height
    scene.render.image_settings.file_format = "PNG"
    scene.render.image_settings.color_mode = "RGB"
    out = os.path.abspath(args.out)
    os.makedirs(out, exist_ok=True)
    scene.render.filepath = os.path.join(out, "frame_")
    scene.frame_set(scene.frame_start)
    bpy.context.preferences.filepaths.save_version = 0  # no .blend1 beside it on a rerun
    bpy.ops.wm.save_as_mainfile(filepath=os.path.join(out, (os.path.basename(out) or name) + ".blend"))
    if args.no_render:
        return
    first, last = scene.frame_start, scene.frame_end
    if args.frames == "all":
        bpy.ops.render.render(animation=True)
        return
    wanted = [first, (first + last) // 2, last] if args.frames == "smoke" else [int(f) for f in args.frames.split(",")]
    for frame in wanted:
        scene.frame_set(frame)
        scene.render.filepath = os.path.join(out, f"frame_{frame:04d}")
        bpy.ops.render.render(write_still=True)

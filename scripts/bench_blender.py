"""Blender-side benchmarks, run inside one Blender process so that ours and the peer share the
same interpreter, machine state and inputs.

  arap_frame_10k / arap_frame_40k / tps_frame_10k / feature_frame_10k: one frame of handle
  motion until the evaluated mesh holds the new positions. Ours: move the handle Empty, the
  depsgraph handler solves and writes the "LiveCanvas" shape key, the mesh is evaluated
  (two view-layer updates). Peer: Blender's Laplacian Deform modifier on a copy of the same
  mesh with the same anchor vertices, the moved ones driven by a Hook to an Empty moved the
  same way (one update). Both then read the evaluated positions with foreach_get.
  arap_bind_10k: our precompute (first update after the cache is cleared: vertex groups,
  triangles, factorisations, first solve, write, evaluation) against Laplacian Deform's bind
  (the bind operator plus the evaluation that performs it).

  render_frame_1080p_100k: bpy.ops.render.render of a 1920x1080 BRUSH frame with 100k stamps
  (particles cached, as in an animation) against Cycles CPU rendering the same stamps as
  Geometry-Nodes-instanced alpha-textured quads at 1 sample. painterly_1080p: a PAINTERLY frame
  with three brushes (first frame with planning, and a later one). scaling_brush_strokes: our
  frame at 25k, 100k, 400k stamps and the fitted exponent.

  mesh_generation_10k: livecanvas_native.mesh_region producing a 10k-vertex mesh of a disc,
  Lloyd relaxation included (default 30 iterations), against
  mathutils.geometry.delaunay_2d_cdt triangulating 10k points (the same count) with the
  disc's boundary edges as constraints. Inputs are built before the clock starts on both sides.

Run by scripts/run_bench.py:  blender -b --factory-startup --python bench_blender.py -- OUT.json
"""
import json
import os
import statistics
import sys
import time

import addon_utils
import bpy  # noqa: F401 - Blender must be up for mathutils and the add-on
import numpy as np
from mathutils import Matrix, Vector
from mathutils.geometry import delaunay_2d_cdt

REPEATS = 7


def median_ms(fn):
    times = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        fn()
        times.append((time.perf_counter() - start) * 1000.0)
    return statistics.median(times)


def bar_mesh(lc, vertices):
    rect = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 2.0], [0.0, 2.0]])
    return lc.mesh_region([rect], vertex_budget=vertices, lloyd_iterations=10, seed=1)


def read_evaluated(obj):
    depsgraph = bpy.context.evaluated_depsgraph_get()
    mesh = obj.evaluated_get(depsgraph).data
    co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    return co


def make_empty(name, location):
    empty = bpy.data.objects.new(name, None)
    empty.location = location
    bpy.context.scene.collection.objects.link(empty)
    return empty


def deform_setup(lc, vertices, kind):
    """Our region object with two handles (left and right ends), and the peer's copy."""
    from livecanvas.blender import live_deform as deform
    from livecanvas.blender.operators.region_object import build_mesh

    bpy.ops.wm.read_factory_settings(use_empty=True)
    addon_utils.enable("livecanvas", default_set=True)
    m = bar_mesh(lc, vertices)
    v = m["vertices"]
    left, right = np.flatnonzero(v[:, 0] < 0.25).tolist(), np.flatnonzero(v[:, 0] > 9.75).tolist()
    ours = bpy.data.objects.new("Ours", build_mesh("Ours", v, m["triangles"]))
    bpy.context.scene.collection.objects.link(ours)
    ours.livecanvas.is_region = True
    ours.livecanvas.deformer = kind
    handles = []
    for name, members in (("Left", left), ("Right", right)):
        group = ours.vertex_groups.new(name=name)
        group.add(members, 1.0, "REPLACE")
        empty = make_empty("H" + name, (*v[members].mean(axis=0), 0.0))
        h = ours.livecanvas.handles.add()
        h.object, h.vertex_group = empty, name
        # The Empty's matrix_world is only evaluated at the next update: bind to its location.
        h.rest_matrix = ours.matrix_world.inverted() @ Matrix.Translation(empty.location)
        handles.append(empty)
    deform.ensure_shape_keys(ours)

    peer = bpy.data.objects.new("Peer", build_mesh("Peer", v, m["triangles"]))
    bpy.context.scene.collection.objects.link(peer)
    anchors = peer.vertex_groups.new(name="Anchors")
    anchors.add(left + right, 1.0, "REPLACE")
    peer.vertex_groups.new(name="Right").add(right, 1.0, "REPLACE")
    hook_empty = make_empty("Hook", (*v[right].mean(axis=0), 0.0))
    hook = peer.modifiers.new("Hook", "HOOK")
    hook.object, hook.vertex_group = hook_empty, "Right"
    hook.matrix_inverse = hook_empty.matrix_world.inverted()
    laplacian = peer.modifiers.new("LaplacianDeform", "LAPLACIANDEFORM")
    laplacian.vertex_group = "Anchors"
    bpy.context.view_layer.update()
    return ours, handles[1], peer, hook_empty, len(v)


def bind_peer(peer):
    bpy.context.view_layer.objects.active = peer
    with bpy.context.temp_override(object=peer, active_object=peer):
        bpy.ops.object.laplaciandeform_bind(modifier="LaplacianDeform")
    bpy.context.view_layer.update()
    read_evaluated(peer)


def frame_times(move, finish, frames=41):
    times = []
    for i in range(frames):
        start = time.perf_counter()
        move(0.05 * (i + 1))
        finish()
        times.append((time.perf_counter() - start) * 1000.0)
    return statistics.median(times)


def deform_benchmarks(lc):
    from livecanvas.blender import invalidation
    from livecanvas.blender import live_deform as deform

    results = {}
    for name, vertices, kind in (("10k", 10000, "ARAP"), ("40k", 40000, "ARAP"), ("tps10k", 10000, "TPS"),
                                 ("feature10k", 10000, "FEATURE")):
        ours, handle, peer, hook, count = deform_setup(lc, vertices, kind)
        # Bind / precompute.
        handle.location.x += 0.01  # a pose the handler has not written yet
        bpy.context.view_layer.update()
        invalidation.invalidate()  # forget the precomputed deformer: the next update binds afresh
        start = time.perf_counter()
        changed = deform.update_object(ours, bpy.context.evaluated_depsgraph_get())
        bpy.context.view_layer.update()
        read_evaluated(ours)
        ours_bind = (time.perf_counter() - start) * 1000.0
        assert changed, "the bind did not write a new pose"
        start = time.perf_counter()
        bind_peer(peer)
        peer_bind = (time.perf_counter() - start) * 1000.0
        assert deform.last_error(ours) is None, deform.last_error(ours)
        x0, hx0 = handle.location.x, hook.location.x

        def move_ours(dx):
            handle.location.x = x0 + dx

        def finish_ours():
            bpy.context.view_layer.update()  # handle moves, the handler solves and writes
            bpy.context.view_layer.update()  # the shape key is evaluated
            read_evaluated(ours)

        def move_peer(dx):
            hook.location.x = hx0 + dx

        def finish_peer():
            bpy.context.view_layer.update()
            read_evaluated(peer)

        ours_frame = frame_times(move_ours, finish_ours)
        peer_frame = frame_times(move_peer, finish_peer)
        moved = read_evaluated(ours).reshape(-1, 3)
        assert moved[:, 0].max() > 10.5, "our mesh did not follow the handle"
        note = (f"{count} vertices, one handle of two moved along the bar; peer: Laplacian Deform modifier "
                f"(Hook-driven anchors, default iterations) on the same mesh and anchors; median of 41 frames, "
                f"both counting until the evaluated mesh holds the positions" +
                ("; target speedup >= 10" if name == "10k" else ""))
        label = {"10k": "arap_frame_10k", "40k": "arap_frame_40k", "tps10k": "tps_frame_10k",
                 "feature10k": "feature_frame_10k"}[name]
        results[label] = {"ours_ms": round(ours_frame, 3), "peer_ms": round(peer_frame, 3),
                          "speedup": round(peer_frame / ours_frame, 3), "notes": f"{kind}: " + note}
        if name == "10k":
            results["arap_drag_10k"] = {
                "ours_ms": round(ours_frame, 3), "peer_ms": None, "speedup": None, "target_ms": 4.0,
                "notes": f"arap_frame_10k's figure against the drag limit: from the handle's move to the evaluated "
                         f"mesh holding the new positions, {count} vertices; target <= 4 ms"}
            results["arap_bind_10k"] = {
                "ours_ms": round(ours_bind, 3), "peer_ms": round(peer_bind, 3), "speedup": round(peer_bind / ours_bind, 3),
                "notes": f"ARAP precompute (groups, triangles, both factorisations, first solve and write) vs "
                         f"Laplacian Deform bind (operator + the evaluation that binds), {count} vertices"}
        if name == "tps10k":
            results["tps_bind_10k"] = {
                "ours_ms": round(ours_bind, 3), "peer_ms": round(peer_bind, 3), "speedup": round(peer_bind / ours_bind, 3),
                "notes": f"TPS precompute (groups, the spline's system and its response to the handles' maps, first "
                         f"solve and write) vs Laplacian Deform bind (operator + the evaluation that binds), {count} vertices"}
    return results


def onion_benchmarks(lc):
    """onion_skin_10k_6ghosts: the ghosts of a 10k-vertex ARAP region, 3 each side of the
    current frame (Keyframes mode), as the 3D View overlay asks for them on a redraw: kept (the
    usual redraw) and made again after a key changed. The GPU drawing itself needs a window and
    is not in this figure."""
    from livecanvas.blender import onion_skin

    ours, handle, _, _, _ = deform_setup(lc, 10000, "ARAP")
    scene = bpy.context.scene
    x0 = handle.location.x
    for frame in range(1, 71, 10):  # keys at 1, 11, …, 61
        scene.frame_set(frame)
        handle.location.x = x0 + 0.02 * frame
        handle.keyframe_insert("location", frame=frame)
    scene.frame_set(31)
    onion = scene.livecanvas.onion
    onion.use, onion.mode, onion.before, onion.after = True, "KEYFRAMES", 3, 3
    assert len(onion_skin.ghosts(scene, ours)) == 6
    cached = median_ms(lambda: onion_skin.ghosts(scene, ours))
    curve = [c for c in harness_fcurves(handle) if c.data_path == "location" and c.array_index == 0][0]
    rebuild = []
    for i in range(7):
        curve.keyframe_points[0].co[1] += 0.001  # a key changes: every ghost is made again
        curve.update()
        start = time.perf_counter()
        onion_skin.ghosts(scene, ours)
        rebuild.append((time.perf_counter() - start) * 1000.0)
    return {"onion_skin_10k_6ghosts": {
        "ours_ms": round(cached, 3), "peer_ms": None, "speedup": None, "rebuild_ms": round(statistics.median(rebuild), 2),
        "notes": ("the 6 ghosts (3 before, 3 after) of a 10k-vertex ARAP region as a redraw asks for them: ours_ms "
                  "kept (goal <= 4 ms), rebuild_ms after a key changed (goal <= 30 ms); CPU only, the GPU drawing "
                  "needs a window")}}


def viewport_scene(lc):
    """brush_scene at 1280 x 720 with 50k stamps, deformed by ARAP with a handle at each end;
    returns (scene, region, right handle, view, projection) for the camera's view."""
    from livecanvas.blender import live_deform
    from livecanvas.core.planar import matrix_array

    scene, obj = brush_scene(lc, 50000, 1280, 720)
    obj.livecanvas.deformer = "ARAP"
    co = np.empty(len(obj.data.vertices) * 3, np.float32)
    obj.data.vertices.foreach_get("co", co)
    co = co.reshape(-1, 3)
    handles = []
    for name, members in (("Left", co[:, 0] < -7.5), ("Right", co[:, 0] > 7.5)):
        members = np.flatnonzero(members).tolist()
        obj.vertex_groups.new(name=name).add(members, 1.0, "REPLACE")
        empty = make_empty("H" + name, (*co[members, :2].mean(axis=0), 0.0))
        h = obj.livecanvas.handles.add()
        h.object, h.vertex_group = empty, name
        h.rest_matrix = obj.matrix_world.inverted() @ Matrix.Translation(empty.location)
        handles.append(empty)
    live_deform.ensure_shape_keys(obj)
    scene.render.engine = "LIVECANVAS"
    bpy.context.view_layer.update()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    camera = scene.camera.evaluated_get(depsgraph)
    view = matrix_array(camera.matrix_world.inverted())
    projection = matrix_array(camera.calc_matrix_camera(depsgraph, x=1280, y=720))
    return scene, obj, handles[1], view, projection


def viewport_benchmarks(lc):
    """viewport_preview_720p_50k: one Rendered-viewport picture while a handle is dragged (the
    handle moves, the depsgraph update solves ARAP and writes the shape key, then the preview:
    snapshot, particles, stamps, paper), drawn as view_draw draws it: at full size, and coarse
    at the divisor core/preview_schedule.py picks during a drag. viewport_scrub_720p_50k: the
    same per frame of a keyed handle, stepping the timeline (frame_set, then the preview). The
    texture upload is measured in Blender's window (scripts/run_bench.py)."""
    from livecanvas.blender import viewport
    from livecanvas.core.preview_schedule import PreviewSchedule, coarse_size

    scene, obj, handle, view, projection = viewport_scene(lc)
    x0 = handle.location.x

    def picture(divisor):
        w, h = coarse_size(1280, 720, divisor)
        start = time.perf_counter()
        pixels = viewport.preview_pixels(bpy.context.evaluated_depsgraph_get(), view, projection, w, h)
        return (time.perf_counter() - start) * 1000.0, pixels

    def drag_step(i, divisor):
        start = time.perf_counter()
        handle.location.x = x0 + 0.01 * i
        bpy.context.view_layer.update()
        _, pixels = picture(divisor)
        assert pixels[..., 3].min() == 1.0, "the paper does not cover the view"
        return (time.perf_counter() - start) * 1000.0

    drag_step(0, 1)  # particles, textures and the deformer made: what a first picture costs
    full = statistics.median(drag_step(i, 1) for i in range(1, 12))
    schedule, coarse, divisors = PreviewSchedule(), [], []
    for i in range(12, 36):  # a drag: a change every 20 ms of the schedule's clock
        divisor = schedule.plan(i, 0.02 * i)
        ms = drag_step(i, divisor)
        schedule.drawn(divisor, ms)
        if i >= 16:  # the divisor has settled
            coarse.append(ms)
            divisors.append(divisor)
    drag_coarse = statistics.median(coarse)
    results = {"viewport_preview_720p_50k": {
        "ours_ms": round(drag_coarse, 2), "peer_ms": None, "speedup": None, "target_ms": 42.0,
        "full_size_ms": round(full, 2), "coarse_divisor": max(set(divisors), key=divisors.count),
        "notes": ("one Rendered-viewport picture while a handle of an ARAP region with 50k BRUSH stamps is "
                  "dragged, 1280x720: the handle's move and depsgraph update (solve, shape key) and the preview; "
                  "ours_ms is the coarse picture a drag shows (coarse_divisor), full_size_ms the full one "
                  "(drawn when the drag stops); the upload is viewport_upload_720p; target <= 42 ms")}}

    for frame, x in ((1, x0), (48, x0 + 3.0)):
        handle.location.x = x
        handle.keyframe_insert("location", frame=frame)

    def scrub_step(frame, divisor):
        start = time.perf_counter()
        scene.frame_set(frame)
        picture(divisor)
        return (time.perf_counter() - start) * 1000.0

    scrub_step(1, 1)
    scrub_full = statistics.median(scrub_step(f, 1) for f in range(2, 14))
    scrub_coarse = statistics.median(scrub_step(f, schedule.coarse_divisor) for f in range(14, 26))
    results["viewport_scrub_720p_50k"] = {
        "ours_ms": round(scrub_coarse, 2), "peer_ms": None, "speedup": None, "target_ms": 42.0,
        "full_size_ms": round(scrub_full, 2), "coarse_divisor": schedule.coarse_divisor,
        "notes": ("stepping the timeline one frame at a time (frame_set: the keyed handle, the live solve and "
                  "shape key; then the Rendered-viewport picture) over the same 50k-stamp region at 1280x720: "
                  "ours_ms coarse as while scrubbing, full_size_ms at full size; target <= 42 ms per frame")}
    return results


def harness_fcurves(obj):
    from livecanvas.blender.compat.fcurves import animated_fcurves

    return animated_fcurves(obj)


def brush_scene(lc, strokes, width=1920, height=1080):
    """A 16 x 9 rectangle region filling an orthographic 1080p frame, drawn in BRUSH with a
    UNIFORM pass of `strokes` particles (stamps 6–30 px across)."""
    from livecanvas.blender.operators.region_object import build_mesh

    bpy.ops.wm.read_factory_settings(use_empty=True)
    addon_utils.enable("livecanvas", default_set=True)
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage = width, height, 100
    scene.view_settings.view_transform = "Standard"
    cam = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    cam.data.type, cam.data.ortho_scale = "ORTHO", 16.0
    cam.location = (0.0, 0.0, 10.0)
    scene.collection.objects.link(cam)
    scene.camera = cam
    rect = np.array([[-8.0, -4.5], [8.0, -4.5], [8.0, 4.5], [-8.0, 4.5]])
    m = lc.mesh_region([rect], vertex_budget=2000, seed=1)
    obj = bpy.data.objects.new("Canvas", build_mesh("Canvas", m["vertices"], m["triangles"]))
    scene.collection.objects.link(obj)
    obj.livecanvas.is_region = True
    obj.livecanvas.deformer = "NONE"
    obj.livecanvas.style = "BRUSH"
    st = obj.livecanvas.stroke
    st.size, st.aspect, st.size_jitter, st.angle_jitter = 0.11, 2.0, 0.5, 3.1416  # 120 px per unit: ~7-26 px
    p = obj.livecanvas.particle_passes.add()
    p.distribution, p.count, p.seed = "UNIFORM", strokes, 1
    return scene, obj


def stamp_instances(lc, obj):
    """The object's BRUSH stamps as (positions (N, 2), angles (N,), lengths, widths) in object
    space, computed as the style does (rest space = object space here: no deformation)."""
    from livecanvas.blender.snapshot import read_settings, rest_mesh
    from livecanvas.core import strokes
    from livecanvas.frame import particles
    from livecanvas.frame.references import ReferenceProblem
    from livecanvas.frame.snapshot import ObjectSnapshot

    rest = rest_mesh(obj.data, ())
    found = {}
    item = ObjectSnapshot(obj.name, obj.name, 0, read_settings(obj.livecanvas, found), np.eye(4), rest.positions,
                          rest.triangles, rest)
    (key, p), = particles.object_particles(item, {}, ReferenceProblem(False))
    order = p["draw_order"]
    sub = {k: p[k][order] for k in ("triangle", "barycentric", "random")}
    st = obj.livecanvas.stroke
    angles = strokes.particle_angles(st.angle, sub["random"], st.angle_jitter)
    size = strokes.jittered(np.full(len(order), st.size), sub["random"][:, strokes.SIZE], st.size_jitter)
    return lc.map_particles(rest.xy, rest.triangles, sub), angles, size * st.aspect, size


def cycles_peer(scene, positions, angles, lengths, widths, brush_png):
    """The same stamps as Cycles sees them today: instanced alpha-textured quads (Geometry
    Nodes Instance on Points), emission through the brush's alpha, 1 sample, CPU."""
    mesh = bpy.data.meshes.new("Points")
    mesh.vertices.add(len(positions))
    co = np.zeros((len(positions), 3), np.float32)
    co[:, :2] = positions
    mesh.vertices.foreach_set("co", co.ravel())
    rot = np.zeros((len(positions), 3), np.float32)
    rot[:, 2] = angles
    scale = np.ones((len(positions), 3), np.float32)
    scale[:, 0], scale[:, 1] = lengths, widths
    for name, values in (("rot", rot), ("scl", scale)):
        attribute = mesh.attributes.new(name, "FLOAT_VECTOR", "POINT")
        attribute.data.foreach_set("vector", values.ravel())
    points = bpy.data.objects.new("Points", mesh)
    scene.collection.objects.link(points)
    bpy.ops.mesh.primitive_plane_add(size=1.0)
    quad = bpy.context.active_object
    quad.hide_render = True
    material = bpy.data.materials.new("Brush")
    material.use_nodes = True
    nodes, links = material.node_tree.nodes, material.node_tree.links
    nodes.clear()
    image = nodes.new("ShaderNodeTexImage")
    image.image = bpy.data.images.load(brush_png)
    emission, transparent = nodes.new("ShaderNodeEmission"), nodes.new("ShaderNodeBsdfTransparent")
    mix, out = nodes.new("ShaderNodeMixShader"), nodes.new("ShaderNodeOutputMaterial")
    links.new(image.outputs["Color"], emission.inputs["Color"])
    links.new(image.outputs["Alpha"], mix.inputs["Fac"])
    links.new(transparent.outputs[0], mix.inputs[1])
    links.new(emission.outputs[0], mix.inputs[2])
    links.new(mix.outputs[0], out.inputs["Surface"])
    quad.data.materials.append(material)
    group = bpy.data.node_groups.new("Stamps", "GeometryNodeTree")
    if hasattr(group, "interface"):  # Blender 4.0+: sockets are declared on the group's interface
        group.interface.new_socket("Geometry", in_out="INPUT", socket_type="NodeSocketGeometry")
        group.interface.new_socket("Geometry", in_out="OUTPUT", socket_type="NodeSocketGeometry")
    else:
        group.inputs.new("NodeSocketGeometry", "Geometry")
        group.outputs.new("NodeSocketGeometry", "Geometry")
    n = group.nodes
    gin, gout = n.new("NodeGroupInput"), n.new("NodeGroupOutput")
    info, inst = n.new("GeometryNodeObjectInfo"), n.new("GeometryNodeInstanceOnPoints")
    info.inputs["Object"].default_value = quad
    rot_attr, scl_attr = n.new("GeometryNodeInputNamedAttribute"), n.new("GeometryNodeInputNamedAttribute")
    for node, name in ((rot_attr, "rot"), (scl_attr, "scl")):
        node.data_type = "FLOAT_VECTOR"
        node.inputs["Name"].default_value = name
    group.links.new(gin.outputs["Geometry"], inst.inputs["Points"])
    group.links.new(info.outputs["Geometry"], inst.inputs["Instance"])
    group.links.new(rot_attr.outputs["Attribute"], inst.inputs["Rotation"])
    group.links.new(scl_attr.outputs["Attribute"], inst.inputs["Scale"])
    group.links.new(inst.outputs["Instances"], gout.inputs["Geometry"])
    modifier = points.modifiers.new("Stamps", "NODES")
    modifier.node_group = group
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = 1
    scene.cycles.use_denoising = False
    scene.cycles.use_adaptive_sampling = False
    scene.render.film_transparent = True
    return points


def timed_render():
    start = time.perf_counter()
    bpy.ops.render.render()
    return (time.perf_counter() - start) * 1000.0


def render_benchmarks(lc):
    """render_frame_1080p_100k: our BRUSH frame against Cycles' instanced quads, and the
    scaling series of our frame at 1x, 4x and 16x strokes."""
    from livecanvas.frame import textures

    results = {}
    scene, obj = brush_scene(lc, 100000)
    scene.render.engine = "LIVECANVAS"
    timed_render()  # particles and textures made and cached: a frame of an animation
    ours = statistics.median(timed_render() for _ in range(3))
    positions, angles, lengths, widths = stamp_instances(lc, obj)
    obj.hide_render = True
    cycles_peer(scene, positions, angles, lengths, widths, os.path.join(textures.SHIPPED, "brush_round.png"))
    peer = statistics.median(timed_render() for _ in range(2))
    results["render_frame_1080p_100k"] = {
        "ours_ms": round(ours, 1), "peer_ms": round(peer, 1), "speedup": round(peer / ours, 2),
        "notes": ("blender -b, bpy.ops.render.render of a 1920x1080 frame with 100k BRUSH stamps (particles cached, "
                  "as in an animation) against Cycles CPU rendering the same stamps as Geometry-Nodes-instanced "
                  "alpha-textured quads (emission through the brush alpha), 1 sample, no denoising; target >= 50"),
    }
    # PAINTERLY at 1080p, three brushes, on a painted picture: the first frame plans the
    # strokes (once per shot), later frames only carry and draw them.
    scene, obj = brush_scene(lc, 1)
    obj.livecanvas.style = "PAINTERLY"
    obj.livecanvas.particle_passes.clear()
    size = 512
    y, x = (np.mgrid[0:size, 0:size] + 0.5) / size
    rgb = np.stack([0.5 + 0.4 * np.sin(9 * x + 3 * y), 0.5 + 0.4 * np.sin(5 * y - 4 * x * x), 0.45 + 0.3 * x], axis=2)
    picture = bpy.data.images.new("Picture", size, size, float_buffer=True)
    picture.pixels.foreach_set(np.concatenate([rgb, np.ones((size, size, 1))], axis=2).astype(np.float32).ravel())
    bpy.context.view_layer.objects.active = obj
    with bpy.context.temp_override(object=obj, active_object=obj):
        bpy.ops.livecanvas.reference_add(kind="IMAGE", image=picture.name, alignment="STRETCH")
    st = obj.livecanvas.stroke
    st.brush_radii, st.plan_resolution = (0.25, 0.12, 0.06), 960
    scene.render.engine = "LIVECANVAS"
    first = timed_render()
    later = statistics.median(timed_render() for _ in range(3))
    from livecanvas.frame.styles import painterly

    strokes = sum(len(plan["first"]) - 1 for plan in painterly._plans.values())
    results["painterly_1080p"] = {
        "ours_ms": round(later, 1), "peer_ms": None, "speedup": None, "first_frame_ms": round(first, 1),
        "notes": (f"a 1920x1080 PAINTERLY frame, three brushes (30, 14, 7 px), {strokes} strokes planned on a "
                  "960-px picture: first_frame_ms includes planning (once per shot), ours_ms is a later frame; "
                  "target <= 100 ms"),
    }
    counts, times = [], []
    for count in (25000, 100000, 400000):
        scene, obj = brush_scene(lc, count)
        scene.render.engine = "LIVECANVAS"
        timed_render()
        counts.append(count)
        times.append(statistics.median(timed_render() for _ in range(3)))
    exponent = float(np.polyfit(np.log(counts), np.log(times), 1)[0])
    results["scaling_brush_strokes"] = {
        "ours_ms": round(times[-1], 1), "peer_ms": None, "speedup": None, "exponent": round(exponent, 3),
        "series": {str(c): round(t, 1) for c, t in zip(counts, times)},
        "notes": ("whole 1080p BRUSH frames with 25k, 100k, 400k strokes (1x, 4x, 16x); exponent of the fitted "
                  "time ~ strokes^k, target <= 1.1 (fixed per-frame costs push it below 1)"),
    }
    return results


def main(out_path):
    addon_utils.enable("livecanvas", default_set=True)
    from livecanvas import native

    lc = native.module()
    n_boundary = 256
    t = np.arange(n_boundary) * 2 * np.pi / n_boundary
    disc = np.stack([100 * np.cos(t), 100 * np.sin(t)], axis=1)
    result = lc.mesh_region([disc], vertex_budget=10000)
    vertices = len(result["vertices"])
    ours = median_ms(lambda: lc.mesh_region([disc], vertex_budget=10000))

    # The peer triangulates as many points: ours' final vertices, boundary edges constrained.
    points = [Vector(p) for p in result["vertices"]]
    nb = result["boundary_vertex_count"]
    edges = [(i, (i + 1) % nb) for i in range(nb)]
    peer = median_ms(lambda: delaunay_2d_cdt(points, edges, [], 0, 1e-9))

    results = {
        "mesh_generation_10k": {
            "ours_ms": round(ours, 3),
            "peer_ms": round(peer, 3),
            "speedup": round(peer / ours, 3),
            "notes": (f"mesh_region: {vertices} vertices incl. {result['lloyd_iterations_run']} Lloyd iterations, "
                      f"min angle {result['min_angle_degrees']:.1f} deg; peer: mathutils.geometry.delaunay_2d_cdt "
                      f"on the same {vertices} points with the {nb} boundary edges (CDT only); "
                      f"median of {REPEATS}, one Blender {bpy.app.version_string} process; target speedup >= 0.33"),
        }
    }
    results.update(deform_benchmarks(lc))
    results.update(viewport_benchmarks(lc))
    results.update(onion_benchmarks(lc))
    results.update(render_benchmarks(lc))
    with open(out_path, "w") as f:
        json.dump(results, f, indent=2)


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1])

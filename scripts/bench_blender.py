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

  mesh_generation_10k: livecanvas_native.mesh_region producing a 10k-vertex mesh of a disc,
  Lloyd relaxation included (default 30 iterations), against
  mathutils.geometry.delaunay_2d_cdt triangulating 10k points (the same count) with the
  disc's boundary edges as constraints. Inputs are built before the clock starts on both sides.

Run by scripts/run_bench.py:  blender -b --factory-startup --python bench_blender.py -- OUT.json
"""
import json
import statistics
import sys
import time

import addon_utils
import bpy  # noqa: F401 - Blender must be up for mathutils and the add-on
import numpy as np
from mathutils import Vector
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
    from livecanvas import deform
    from livecanvas.operators.region_object import build_mesh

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
        h.rest_matrix = ours.matrix_world.inverted() @ empty.matrix_world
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
    from livecanvas import deform

    results = {}
    for name, vertices, kind in (("10k", 10000, "ARAP"), ("40k", 40000, "ARAP"), ("tps10k", 10000, "TPS"),
                                 ("feature10k", 10000, "FEATURE")):
        ours, handle, peer, hook, count = deform_setup(lc, vertices, kind)
        # Bind / precompute.
        handle.location.x += 0.01  # a pose the handler has not written yet
        bpy.context.view_layer.update()
        deform.invalidate()  # forget the precomputed deformer: the next update binds afresh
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
                f"both counting until the evaluated mesh holds the positions")
        label = {"10k": "arap_frame_10k", "40k": "arap_frame_40k", "tps10k": "tps_frame_10k",
                 "feature10k": "feature_frame_10k"}[name]
        results[label] = {"ours_ms": round(ours_frame, 3), "peer_ms": round(peer_frame, 3),
                          "speedup": round(peer_frame / ours_frame, 3), "notes": f"{kind}: " + note}
        if name == "10k":
            results["arap_bind_10k"] = {
                "ours_ms": round(ours_bind, 3), "peer_ms": round(peer_bind, 3), "speedup": round(peer_bind / ours_bind, 3),
                "notes": f"ARAP precompute (groups, triangles, both factorisations, first solve and write) vs "
                         f"Laplacian Deform bind (operator + the evaluation that binds), {count} vertices"}
    return results


def main(out_path):
    addon_utils.enable("livecanvas", default_set=True)
    from livecanvas.engine import native

    lc = native()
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
    with open(out_path, "w") as f:
        json.dump(results, f, indent=2)


main(sys.argv[sys.argv.index("--") + 1])

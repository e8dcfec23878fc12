"""Blender-side benchmarks, run inside one Blender process so that ours and the peer share the
same interpreter, machine state and inputs.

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
    with open(out_path, "w") as f:
        json.dump(results, f, indent=2)


main(sys.argv[sys.argv.index("--") + 1])

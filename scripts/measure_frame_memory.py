"""The figures behind the frame-memory policy (docs/rendering.md, "Frame memory"): a 1080p frame
of 100k BRUSH stamps rendered again and again, and previewed, with Reuse Frame Memory on and
off: time per frame, the process's resident memory while rendering and after the kept memory
is given back.

    BLENDER_USER_SCRIPTS=build/blender_scripts blender -b --factory-startup --python-exit-code 1 \\
        --python scripts/measure_frame_memory.py -- out/frame_memory.json
"""
import json
import os
import statistics
import sys
import time

import addon_utils
import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_blender  # noqa: E402


def rss_mb():
    with open("/proc/self/status") as f:
        fields = dict(line.split(":", 1) for line in f)
    return int(fields["VmRSS"].split()[0]) / 1024.0


def measure(reuse, frames=6):
    from livecanvas import native
    from livecanvas.blender import memory, viewport
    from livecanvas.blender.snapshot import camera_matrices

    scene, _ = bench_blender.brush_scene(native.module(), 100000)  # factory settings: set the preference after
    bpy.context.preferences.addons["livecanvas"].preferences.reuse_frame_memory = reuse
    scene.render.engine = "LIVECANVAS"
    bench_blender.timed_render()  # particles and textures made: a frame of an animation
    times, rss = [], []
    for _ in range(frames):
        times.append(bench_blender.timed_render())
        rss.append(rss_mb())
    depsgraph = bpy.context.evaluated_depsgraph_get()
    view, projection = camera_matrices(depsgraph, scene.camera.evaluated_get(depsgraph), 1920, 1080)
    previews = []
    for _ in range(frames):
        start = time.perf_counter()
        viewport.preview_pixels(depsgraph, view, projection, 1920, 1080)
        previews.append((time.perf_counter() - start) * 1000.0)
    held = rss_mb()
    kept = native.module().freed_memory_state()["active"]
    memory.release_kept_frames()
    return {"reuse_frame_memory": reuse, "render_ms": round(statistics.median(times), 1),
            "preview_ms": round(statistics.median(previews), 1), "rss_while_rendering_mb": round(max(rss), 1),
            "rss_held_after_mb": round(held, 1), "rss_after_release_mb": round(rss_mb(), 1),
            "kept_while_rendering": kept}


def main(out):
    addon_utils.enable("livecanvas", default_set=True)
    results = {"blender": bpy.app.version_string, "runs": [measure(True), measure(False), measure(True)]}
    print(json.dumps(results, indent=1))
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    with open(out, "w") as f:
        json.dump(results, f, indent=1)


main(sys.argv[sys.argv.index("--") + 1])

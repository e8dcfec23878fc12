#!/usr/bin/env python3
"""`make bench`: runs the native Google Benchmark suite and the Blender-side benchmarks, and
writes out/bench/results.json as {"<name>": {"ours_ms", "peer_ms", "speedup", "notes", "blender"}}
(speedup = peer_ms / ours_ms), plus the raw native JSON beside it. The native benchmarks with a
peer run a second time as repetitions interleaved with the peer's (native-paired.json), and
their ratios are of those medians.

The Blender-side benchmarks run in Debian's `blender` (their entries at the top level, as the
table in docs/benchmarks.md has always shown) and again in the newest bpy environment of the
matrix, ours and the peer in the same process each time, under results["in bpy X.Y.Z"]."""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import blender_matrix  # noqa: E402


# The native benchmarks that have a peer, run again as repetitions in random order: ours and
# the peer's then sample the same moments of a shared machine, whose speed drifts by half within
# minutes, and their medians are what the ratios compare.
PAIRED = ("^BM_(stamps_1080p_100k_(ours|ours_1thread|ours_avx2|cairo)|faces_1080p_(ours|ours_1thread|cairo)|"
          "lloyd_(ours|cgal)_10k|composite_4k_(ours|memcpy)|particle_map_1m(_memcpy)?)$")
PAIRED_REPETITIONS = 5


def native_results(build, out):
    binary = os.path.join(build, "native", "bench", "livecanvas_bench")
    raw, paired = os.path.join(out, "native.json"), os.path.join(out, "native-paired.json")
    subprocess.run([binary, f"--benchmark_out={raw}", "--benchmark_out_format=json", "--benchmark_min_time=1"],
                   check=True)
    subprocess.run([binary, f"--benchmark_filter={PAIRED}", f"--benchmark_repetitions={PAIRED_REPETITIONS}",
                    "--benchmark_enable_random_interleaving=true", "--benchmark_report_aggregates_only=true",
                    f"--benchmark_out={paired}", "--benchmark_out_format=json", "--benchmark_min_time=1"], check=True)
    with open(raw) as f:
        runs = {b["name"]: b for b in json.load(f)["benchmarks"]}
    with open(paired) as f:
        medians = {b["run_name"]: b for b in json.load(f)["benchmarks"] if b.get("aggregate_name") == "median"}
    missing = {name for name in runs if re.match(PAIRED, name)} - set(medians)
    assert not missing, f"no interleaved median for {sorted(missing)}"
    runs.update(medians)
    ms = lambda name: runs[name]["real_time"]  # units are milliseconds (set in the bench)

    def against_cairo(prefix, variants):
        """prefix_ours against prefix_cairo, and each prefix_ours_<variant> against it too."""
        peer = ms(prefix + "_cairo")
        out = {"ours_ms": round(ms(prefix + "_ours"), 3), "peer_ms": round(peer, 3),
               "speedup": round(peer / ms(prefix + "_ours"), 3)}
        for variant in variants:
            ours = ms(f"{prefix}_ours_{variant}")
            out[f"ours_{variant}_ms"], out[f"speedup_{variant}"] = round(ours, 3), round(peer / ours, 3)
        return out

    def reported(bench, notes, **extra):
        """A bench with no peer: its time, and its one-thread time where a <bench>_1thread run exists."""
        out = {"ours_ms": round(ms(bench), 3), "peer_ms": None, "speedup": None, **extra}
        name, slash, options = bench.partition("/")  # a run name may carry options: <bench>/iterations:2
        one_thread = name + "_1thread" + slash + options
        if one_thread in runs:
            out["ours_1thread_ms"] = round(ms(one_thread), 3)
        return {**out, "notes": notes}

    ours, peer = runs["BM_lloyd_ours_10k"], runs["BM_lloyd_cgal_10k"]
    stipple_ms = ms("BM_stipple_lloyd_1mpx_20k")
    stamps = runs["BM_stamps_1080p_100k_ours"]
    composite_gbs = runs["BM_composite_4k_ours"]["bytes_per_second"] / 1e9
    memcpy_gbs = runs["BM_composite_4k_memcpy"]["bytes_per_second"] / 1e9
    return {
        "stamps_1080p_100k": {
            # The AVX2 loop is what CPUs without AVX-512 run (the same bits).
            **against_cairo("BM_stamps_1080p_100k", ("1thread", "avx2")),
            "notes": (f"100k oriented, bilinear-textured (mipmapped) stamps 6-30 px into a 1920x1080 float frame on "
                      f"{int(stamps.get('threads', 0))} threads, against Cairo (ARGB32, bilinear, one thread) drawing "
                      "the same stamps with the brush as a mask; medians of 5 repetitions interleaved with the peer's; "
                      "target >= 12 (AVX2 loop >= 8)"),
        },
        "faces_1080p": {
            **against_cairo("BM_faces_1080p", ("1thread",)),
            "notes": (f"FACES: {int(runs['BM_faces_1080p_ours']['triangles'])} triangles of a mesh filling a "
                      f"1920x1080 float frame, each its own colour, 16 samples a pixel, on "
                      f"{int(runs['BM_faces_1080p_ours']['threads'])} threads, against Cairo (ARGB32, "
                      "antialiased) filling the same triangles one by one; medians of 5 repetitions interleaved "
                      "with the peer's; reported"),
        },
        "composite_4k": {
            "ours_ms": round(ms("BM_composite_4k_ours"), 3),
            "peer_ms": round(ms("BM_composite_4k_memcpy"), 3),
            "speedup": round(composite_gbs / memcpy_gbs, 3),
            "notes": (f"premultiplied 'over' of two 3840x2160 float RGBA frames: {composite_gbs:.1f} GB/s of frame "
                      f"bytes against memcpy of one frame {memcpy_gbs:.1f} GB/s (speedup = bandwidth ratio; target "
                      ">= 0.8)"),
        },
        "particle_map_1m": {
            "ours_ms": round(ms("BM_particle_map_1m"), 3),
            "peer_ms": round(ms("BM_particle_map_1m_memcpy"), 3),
            "speedup": round(ms("BM_particle_map_1m_memcpy") / ms("BM_particle_map_1m"), 3),
            "notes": ("map_particles: 1M particles (triangle + barycentric) onto a deformed 10k-vertex mesh; peer: "
                      "memcpy of the same input arrays plus the output's bytes (the floor: mapping must read them)"),
        },
        "stipple_lloyd_1mpx_20k": reported(
            "BM_stipple_lloyd_1mpx_20k",
            "one weighted Voronoi stippling Lloyd iteration (Voronoi cells, exact row-integrated centroids) on a "
            "1000 x 1000 density with 20k stipples, cells integrated on all threads; target >= 100 iterations per second",
            iterations_per_second=round(1000.0 / stipple_ms, 1)),
        "painterly_strokes_1080p": reported(
            "BM_painterly_strokes_1080p",
            f"draw_strokes of a three-layer PAINTERLY frame's strokes at 1920x1080 "
            f"({int(runs['BM_painterly_strokes_1080p']['strokes'])} strokes, "
            f"{int(runs['BM_painterly_strokes_1080p']['points'])} points after smoothing), the native "
            "part of painterly_1080p; reported"),
        "painterly_strokes_1080p_blank": reported(
            "BM_painterly_strokes_1080p_blank",
            "the same strokes on a blank frame, as the PAINTERLY style draws its layer (draw_strokes clears "
            "each tile and gathers the colour in it); reported"),
        "painterly_plan_960": reported(
            "BM_painterly_plan_960",
            f"painterly_strokes planning the strokes that painterly_strokes_1080p draws "
            f"({int(runs['BM_painterly_plan_960']['strokes'])} strokes) on a 960x540 picture, brushes "
            "15 / 7.2 / 3.6 px, on all cores (ours_ms) and on one thread (the same plan); reported"),
        "painterly_plan_2048": reported(
            "BM_painterly_plan_2048/iterations:3",
            f"painterly_strokes planning {int(runs['BM_painterly_plan_2048/iterations:3']['strokes'])} strokes on a "
            "2048x2048 picture with the default brushes at a 2048-px Plan Resolution (245 / 123 / 61 px, "
            "box-cascade blurs), on all cores; reported"),
        "mosaic_tiles_2048": reported(
            "BM_mosaic_tiles_2048/iterations:2",
            f"mosaic_tiles placing {int(runs['BM_mosaic_tiles_2048/iterations:2']['tiles'])} 12-px tiles on a "
            "2048x2048 reference of hard-edged bands and a disc, 20 relaxation steps, on all cores (ours_ms) and "
            "on one thread (the same tiles); reported"),
        "lloyd_10k_vs_cgal": {
            "ours_ms": round(ms("BM_lloyd_ours_10k"), 3),
            "peer_ms": round(ms("BM_lloyd_cgal_10k"), 3),
            "speedup": round(ms("BM_lloyd_cgal_10k") / ms("BM_lloyd_ours_10k"), 3),
            "notes": (f"30 Lloyd iterations on a 10k-vertex disc: our region-confined Lloyd (whole mesh_region) "
                      f"min angle {ours['min_angle_deg']:.1f} deg vs CGAL lloyd_optimize_mesh_2 from the same "
                      f"boundary and start points (CDT + Lloyd) min angle {peer['min_angle_deg']:.1f} deg"),
        }
    }


def scissors_results(build, out):
    """scissors_map_4k and scissors_live_1080p: ours and OpenCV's IntelligentScissorsMB on the same
    images, in one Python process (scripts/bench_scissors.py)."""
    path = os.path.join(out, "scissors.json")
    module_dir = os.path.join(build, "blender_scripts", "addons", "livecanvas")
    subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "bench_scissors.py"), module_dir, path], check=True)
    with open(path) as f:
        return json.load(f)


def blender_results(build, out, target):
    """The Blender-side benchmarks in one Blender of the matrix, each entry naming it."""
    path = os.path.join(out, "blender-" + target.label.replace(" ", "-") + ".json")
    with tempfile.TemporaryDirectory(prefix="livecanvas-bench-") as config:
        env = dict(os.environ, BLENDER_USER_SCRIPTS=os.path.abspath(os.path.join(build, "blender_scripts")),
                   BLENDER_USER_CONFIG=config)
        subprocess.run(target.command + ["-b", "--factory-startup", "--python-exit-code", "1",
                                         "--python", os.path.join(ROOT, "scripts", "bench_blender.py"), "--", path],
                       env=env, check=True, stdout=subprocess.DEVNULL)
    with open(path) as f:
        results = json.load(f)
    for entry in results.values():
        entry["blender"] = target.label
    return results


def viewport_upload_results(build, out, target):
    """viewport_upload_720p: view_draw's texture upload of a 1280 x 720 picture, in Debian's
    Blender's window under Xvfb (software OpenGL: Mesa's llvmpipe), as RGBA32F (what view_draw
    uploads) against RGBA16F (what it uploaded before). None without xvfb-run."""
    import shutil

    if shutil.which("xvfb-run") is None:
        return {}
    path = os.path.join(out, "viewport.json")
    env = dict(os.environ, BLENDER_USER_SCRIPTS=os.path.abspath(os.path.join(build, "blender_scripts")))
    subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 1280x900x24"] + target.command +
                   ["--factory-startup", "--python", os.path.join(ROOT, "blender_tests", "viewport_case.py"), "--", path],
                   env=env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=600)
    with open(path) as f:
        log = json.load(f)
    ours, peer = min(log["upload_32f_ms"]), min(log["upload_16f_ms"])
    return {"viewport_upload_720p": {
        "ours_ms": round(ours, 2), "peer_ms": round(peer, 2), "speedup": round(peer / ours, 2), "blender": target.label,
        "notes": "GPUTexture upload of a 1280x720 float picture in Blender's window under Xvfb (software OpenGL, "
                 "Mesa llvmpipe): RGBA32F as view_draw uploads it, against RGBA16F; best of 5"}}


def print_table(title, results):
    print(title)
    print(f"{'benchmark':28} {'ours ms':>10} {'peer ms':>10} {'speedup':>8}")
    for name, r in sorted(results.items()):
        if "ours_ms" not in r:
            continue
        peer = f"{r['peer_ms']:10.2f}" if r["peer_ms"] is not None else f"{'-':>10}"
        speedup = f"{r['speedup']:8.2f}" if r["speedup"] is not None else f"{'-':>8}"
        extra = f"  ({r['iterations_per_second']} it/s)" if "iterations_per_second" in r else ""
        print(f"{name:28} {r['ours_ms']:10.2f} {peer} {speedup}{extra}")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--build", default="build")
    parser.add_argument("--out", default="out/bench")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    results = {}
    results.update(native_results(args.build, args.out))
    results.update(scissors_results(args.build, args.out))
    debian = blender_matrix.debian_blender()
    if debian is None:
        sys.exit("no `blender` on PATH: run `make setup`")
    results.update(blender_results(args.build, args.out, debian))
    results.update(viewport_upload_results(args.build, args.out, debian))
    newest = max(blender_matrix.bpy_targets(args.build), key=lambda t: t.version, default=None)
    if newest is not None:
        results[f"in {newest.label}"] = blender_results(args.build, args.out, newest)
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump(results, f, indent=2, sort_keys=True)
    print_table(f"native, and Blender-side in {debian.label}", results)
    if newest is not None:
        print_table(f"Blender-side in {newest.label}", results[f"in {newest.label}"])
    print(f"wrote {os.path.join(args.out, 'results.json')}")


if __name__ == "__main__":
    sys.exit(main())

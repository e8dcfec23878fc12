"""Intelligent scissors against its peer, OpenCV's cv2.segmentation.IntelligentScissorsMB.

    python3 scripts/bench_scissors.py <dir with livecanvas_native> <out.json>

Writes {"scissors_map_4k": {...}, "scissors_live_1080p": {...}}, each with ours_ms, peer_ms,
speedup (peer / ours) and notes; times are medians of RUNS runs, in milliseconds.

  scissors_map_4k      from a 3840 by 2160 uint8 image to the whole cheapest-path map from one
                       seed. Ours: ScissorsImage (uint8 → float, features) + scissors_map.
                       OpenCV: applyImage (features) + buildMap (Dijkstra from the seed).
  scissors_live_1080p  one mouse move of the live tool on a 1920 by 1080 image whose features
                       are ready, the cursor about 300 px from the seed along an edge. Ours: a
                       fresh ScissorsSearch extended to the cursor, and its path. OpenCV has no
                       partial search, so there is no like-for-like peer (peer_ms null, the
                       target 16 ms): peer_contour_after_map_ms is its getContour once the whole
                       map from the seed is built, peer_fresh_seed_ms the map + getContour,
                       what a new seed costs it (ours: the same fresh search, nothing more).

Both get the same synthetic picture: a light background with deterministic noise and dark
antialiased discs and boxes (the shapes of native/bench/bench_scissors.cpp). Both use the paper's
weights (0.43, 0.43, 0.14); each library keeps its own zero-crossing noise threshold.
"""
import json
import os
import statistics
import sys
import time

import numpy as np

RUNS = 5


def shapes_image(w, h, seed=2024):
    """(h, w) uint8, row 0 at the bottom (it does not matter to either library)."""
    rng = np.random.default_rng(seed)
    img = 0.75 + rng.uniform(-0.05, 0.05, (h, w))
    y, x = np.mgrid[0:h, 0:w] + 0.5
    cover = np.zeros((h, w))
    for cx, cy, r in [(0.3, 0.5, 0.2), (0.7, 0.35, 0.12), (0.75, 0.75, 0.08)]:
        cover = np.maximum(cover, r * h + 0.5 - np.hypot(x - cx * w, y - cy * h))
    for x0, y0, x1, y1 in [(0.05, 0.05, 0.2, 0.3), (0.5, 0.6, 0.62, 0.9)]:
        inside = np.minimum(np.minimum(x - x0 * w, x1 * w - x), np.minimum(y - y0 * h, y1 * h - y))
        cover = np.maximum(cover, inside + 0.5)
    img -= 0.5 * np.clip(cover, 0.0, 1.0)
    return np.clip(np.rint(img * 255.0), 0, 255).astype(np.uint8)


def median_ms(fn, runs=RUNS):
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(times)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.path.insert(0, os.path.abspath(sys.argv[1]))
    import cv2
    import livecanvas_native as ln

    weights = (0.43, 0.43, 0.14)

    def opencv_tool():
        tool = cv2.segmentation.IntelligentScissorsMB()
        tool.setWeights(*weights)
        return tool

    results = {}

    # --- whole map, 4K ---
    w, h = 3840, 2160
    img = shapes_image(w, h)
    seed = (int(0.3 * w + 0.2 * h), int(0.5 * h))  # on the big disc's edge

    def ours_map():
        si = ln.ScissorsImage(img, weights=weights)
        return ln.scissors_map(si, seed)

    def peer_map():
        tool = opencv_tool()
        tool.applyImage(img)
        tool.buildMap(seed)
        return tool

    ours = median_ms(ours_map)
    peer = median_ms(peer_map)
    results["scissors_map_4k"] = {
        "ours_ms": round(ours, 3),
        "peer_ms": round(peer, 3),
        "speedup": round(peer / ours, 3),
        "notes": f"3840x2160 uint8, features + Dijkstra over every pixel from one seed; ours "
                 f"ScissorsImage+scissors_map (bucket queue, 1 thread), OpenCV {cv2.__version__} "
                 f"applyImage+buildMap; median of {RUNS}",
    }

    # --- live update, 1080p ---
    w, h = 1920, 1080
    img = shapes_image(w, h)
    cx, cy, r = 0.3 * w, 0.5 * h, 0.2 * h
    t = 2.0 * np.arcsin(300.0 / (2.0 * r))  # 300 px chord along the disc's edge
    seed = (cx + r, cy)
    cursor = (cx + r * np.cos(t), cy + r * np.sin(t))
    si = ln.ScissorsImage(img, weights=weights)
    path = None

    def ours_live():
        nonlocal path
        search = ln.ScissorsSearch(si, seed)
        path = search.path_to(cursor)

    ours = median_ms(ours_live, runs=max(RUNS, 20))
    tool = opencv_tool()
    tool.applyImage(img)
    iseed, icursor = (int(seed[0]), int(seed[1])), (int(cursor[0]), int(cursor[1]))
    tool.buildMap(iseed)
    contour = tool.getContour(icursor)
    peer_contour = median_ms(lambda: tool.getContour(icursor), runs=max(RUNS, 20))

    def peer_fresh():
        tool.buildMap(iseed)
        tool.getContour(icursor)

    peer_fresh_ms = median_ms(peer_fresh)
    # The target is absolute (a mouse move within a 60 Hz frame). OpenCV's two figures bound what
    # it would cost: getContour is a lookup once the whole map exists, and that map is what each
    # new seed costs it before the first move can be drawn.
    results["scissors_live_1080p"] = {
        "ours_ms": round(ours, 3),
        "peer_ms": None,
        "speedup": None,
        "target_ms": 16.0,
        "peer_contour_after_map_ms": round(peer_contour, 3),
        "peer_fresh_seed_ms": round(peer_fresh_ms, 3),
        "speedup_vs_fresh_seed": round(peer_fresh_ms / ours, 3),
        "notes": f"1920x1080, features ready, cursor 300 px from the seed along an edge; ours: fresh "
                 f"ScissorsSearch + path_to ({len(path)} points), target <= 16 ms; OpenCV: getContour after its "
                 f"whole map ({len(contour)} points) in peer_contour_after_map_ms, buildMap + getContour (what a "
                 f"new seed costs it) in peer_fresh_seed_ms; median of >= {RUNS}",
    }

    with open(sys.argv[2], "w") as f:
        json.dump(results, f, indent=2)
    for name, r in results.items():
        peer = f"peer {r['peer_ms']:9.2f} ms  speedup {r['speedup']:.2f}" if r["peer_ms"] is not None else \
            f"target {r['target_ms']:.0f} ms (OpenCV: {r['peer_fresh_seed_ms']:.1f} ms per new seed)"
        print(f"{name:22} ours {r['ours_ms']:9.2f} ms  {peer}")


if __name__ == "__main__":
    main()

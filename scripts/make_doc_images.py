#!/usr/bin/env python3
"""Regenerates the pictures in docs/images/ with the project's own native library (meshing,
booleans, tracing, deformers, particles, stippling and the FACES and DOTS rasterisers). Run
with `make docs-images`.

Triangles are drawn shrunk towards their centroids, so the paper between them shows the mesh
edges, and coloured by their smallest angle (red = thin, green = near-equilateral).
"""
import argparse
import os
import struct
import sys
import zlib

import numpy as np

PAPER = (0.94, 0.92, 0.87)


def write_png(path, frame):
    """frame: (H, W, 4) premultiplied linear float, row 0 at the bottom → 8-bit sRGB PNG."""
    rgb = np.clip(frame[::-1, :, :3], 0.0, 1.0)
    srgb = np.where(rgb <= 0.0031308, rgb * 12.92, 1.055 * np.power(rgb, 1 / 2.4) - 0.055)
    data = (srgb * 255 + 0.5).astype(np.uint8)
    h, w = data.shape[:2]
    raw = b"".join(b"\x00" + data[y].tobytes() for y in range(h))
    chunk = lambda tag, body: struct.pack(">I", len(body)) + tag + body + struct.pack(">I", zlib.crc32(tag + body) & 0xFFFFFFFF)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def linear(c):
    c = np.asarray(c, float)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def min_angles(v, f):
    p = v[f]
    angles = []
    for k in range(3):
        a, b, c = p[:, k], p[:, (k + 1) % 3], p[:, (k + 2) % 3]
        u, w = b - a, c - a
        angles.append(np.degrees(np.arctan2(np.abs(u[:, 0] * w[:, 1] - u[:, 1] * w[:, 0]), (u * w).sum(1))))
    return np.min(angles, axis=0)


def draw_mesh(lc, mesh_v, mesh_f, size, bounds, shrink=0.8, flat=False):
    (x0, y0), (x1, y1) = bounds
    scale = min(size[0] / (x1 - x0), size[1] / (y1 - y0))
    px = (np.asarray(mesh_v) - [x0, y0]) * scale
    f = np.asarray(mesh_f)
    centroid = px[f].mean(axis=1, keepdims=True)
    shrunk = (centroid + shrink * (px[f] - centroid)).reshape(-1, 2)
    tris = np.arange(len(shrunk), dtype=np.int32).reshape(-1, 3)
    t = np.clip(min_angles(np.asarray(mesh_v), f) / 60.0, 0, 1)[:, None]
    bad, good = linear([0.85, 0.2, 0.15]), linear([0.2, 0.55, 0.35])
    if flat:
        t[:] = 1.0
        good = linear([0.72, 0.75, 0.78])
    colors = np.hstack([(1 - t) * bad + t * good, np.ones((len(f), 1))]).astype(np.float32)
    frame = np.zeros((size[1], size[0], 4), np.float32)
    frame[:, :, :3] = PAPER
    frame[:, :, 3] = 1
    lc.composite_faces(frame, shrunk, tris, colors, 4)
    return frame


def disc(cx, cy, r, n):
    t = np.arange(n) * 2 * np.pi / n
    return np.stack([cx + r * np.cos(t), cy + r * np.sin(t)], 1)


def square(x0, y0, x1, y1):
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], float)


def edge_distortion(rest, now, tris):
    total = 0.0
    for k in range(3):
        i, j = tris[:, k], tris[:, (k + 1) % 3]
        r = np.linalg.norm(rest[i] - rest[j], axis=1)
        total += np.sum(np.abs(np.linalg.norm(now[i] - now[j], axis=1) - r) / r)
    return total / (3 * len(tris))


def draw_deformed(lc, v, f, handles, size, bounds, flat=False):
    """The mesh as in draw_mesh (flat: every triangle light grey), with handle vertices drawn as
    dark squares."""
    frame = draw_mesh(lc, v, f, size, bounds, flat=flat)
    (x0, y0), (x1, y1) = bounds
    scale = min(size[0] / (x1 - x0), size[1] / (y1 - y0))
    marks = []
    for h in handles:
        for p in (v[h] - [x0, y0]) * scale:
            marks += [p + d for d in ([-1.5, -1.5], [1.5, -1.5], [1.5, 1.5], [-1.5, 1.5])]
    if marks:
        pts = np.array(marks)
        quads = np.arange(len(pts)).reshape(-1, 4)
        tris = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]]).astype(np.int32)
        lc.composite_faces(frame, pts, tris, np.tile(np.float32([0.05, 0.05, 0.1, 1]), (len(tris), 1)), 4)
    return frame


def deformer_images(lc, out):
    """A 10 x 1 bar with handles at both ends and the middle; the right end swung up 90°."""
    bar = np.array([[0, 0], [10, 0], [10, 1], [0, 1]], float)
    m = lc.mesh_region([bar], vertex_budget=700, seed=3)
    v, f = m["vertices"], m["triangles"]
    handles = [np.flatnonzero(v[:, 0] < 0.6), np.flatnonzero(v[:, 0] > 9.4), np.flatnonzero(np.abs(v[:, 0] - 5) < 0.3)]
    c, s_ = 0.0, 1.0  # 90° about (5, 0.5)
    swing = np.array([[[1, 0, 0], [0, 1, 0]], [[c, -s_, 5 - c * 5 + s_ * 0.5], [s_, c, 0.5 - s_ * 5 - c * 0.5]],
                      [[1, 0, 0], [0, 1, 0]]], float)
    bounds, size = ((-0.5, -0.8), (10.5, 6.2)), (330, 210)
    report = []
    write_png(os.path.join(out, "deform_rest.png"), draw_deformed(lc, v, f, handles, size, bounds))
    for kind in ("ARAP", "TPS", "FEATURE"):
        d = lc.Deformer(kind, v, f, [h.astype(np.int32) for h in handles], feature_a=0.5)
        u = d.solve_transforms(swing)
        write_png(os.path.join(out, f"deform_{kind.lower()}.png"), draw_deformed(lc, u, f, handles, size, bounds))
        report.append(f"{kind}: mean edge-length distortion {edge_distortion(v, u, f):.4f}")
    return report


def fold_images(lc, out):
    """The bent blob of issue 14 (a wobbly ellipse held by three patches; the right one lifted
    by 0.5 and turned 29°, the top one pushed 0.3 towards it): two-step ARAP, fold-free ARAP
    and TPS, inside-out triangles in red over the others in grey."""
    t = np.arange(64) * 2 * np.pi / 64
    r = 1.0 + 0.08 * np.sin(3 * t) + 0.04 * np.cos(7 * t)
    m = lc.mesh_region([np.stack([1.3 * r * np.cos(t), r * np.sin(t)], 1)], vertex_budget=306, seed=1)
    v, f = m["vertices"], m["triangles"]
    centres = np.array([[-0.8, 0.0], [0.8, 0.0], [0.0, 0.5]])
    handles = [np.flatnonzero(np.hypot(*(v - c).T) < 0.25).astype(np.int32) for c in centres]
    a = np.radians(29.0)
    c, s_ = np.cos(a), np.sin(a)
    lifted = centres[1] + [0.0, 0.5]
    toward = 0.3 * (lifted - centres[2]) / np.linalg.norm(lifted - centres[2])
    pose = np.array([[[1, 0, 0], [0, 1, 0]],
                     [[c, -s_, lifted[0] - (c * centres[1, 0] - s_ * centres[1, 1])],
                      [s_, c, lifted[1] - (s_ * centres[1, 0] + c * centres[1, 1])]],
                     [[1, 0, toward[0]], [0, 1, toward[1]]]], float)
    bounds, size = ((-1.6, -1.2), (1.7, 1.7)), (330, 290)
    report = []
    for name, kind, fold_free in (("fold_arap", "ARAP", False), ("fold_free_arap", "ARAP", True), ("fold_tps", "TPS", False)):
        u = lc.Deformer(kind, v, f, handles, fold_free=fold_free).solve_transforms(pose)
        inverted = lc.count_inverted_triangles(v, u, f)
        frame = draw_deformed(lc, u, f, handles, size, bounds, flat=True)
        def signed_area(p):
            a, b, c = p[f[:, 0]], p[f[:, 1]], p[f[:, 2]]
            return (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
        bad = np.flatnonzero(signed_area(u) * signed_area(v) <= 0)
        if len(bad):
            (x0, y0), (x1, y1) = bounds
            scale = min(size[0] / (x1 - x0), size[1] / (y1 - y0))
            px = (u - [x0, y0]) * scale
            tris = np.arange(3 * len(bad), dtype=np.int32).reshape(-1, 3)
            # Wound either way: draw each inverted triangle as it lies, in red.
            lc.composite_faces(frame, np.ascontiguousarray(px[f[bad]].reshape(-1, 2)), tris,
                               np.tile(np.float32([0.9, 0.1, 0.08, 1.0]), (len(bad), 1)), 4)
        write_png(os.path.join(out, name + ".png"), frame)
        report.append(f"{name}: {inverted} inverted triangles of {len(f)}, smallest area ratio "
                      f"{lc.smallest_area_ratio(v, u, f):.2f}")
    return report


def paper(size):
    frame = np.zeros((size[1], size[0], 4), np.float32)
    frame[:, :, :3], frame[:, :, 3] = PAPER, 1.0
    return frame


def draw_particles(lc, positions, size, radius, colors=None):
    frame = paper(size)
    n = len(positions)
    if colors is None:
        colors = np.tile(np.float32([0.08, 0.08, 0.12, 1.0]), (n, 1))
    lc.draw_dots(frame, np.ascontiguousarray(positions, float), np.full(n, float(radius)),
                 np.ascontiguousarray(colors, np.float32))
    return frame


def particle_images(lc, out):
    """The four particle distributions on a square, and the same dots riding a bent bar."""
    report = []
    size = (240, 240)
    m = lc.mesh_region([square(0, 0, 1, 1)], vertex_budget=400, seed=1)
    v, f = m["vertices"], m["triangles"]
    to_px = lambda p: p * 220 + 10  # noqa: E731
    for kind in ("UNIFORM", "BLUE_NOISE"):
        p = lc.particles(kind, v, f, 1200, 3)
        write_png(os.path.join(out, f"particles_{kind.lower()}.png"),
                  draw_particles(lc, to_px(lc.map_particles(v, f, p)), size, 2.2))
    candidates = lc.particles("UNIFORM", v, f, 6000, 3)
    xy = lc.map_particles(v, f, candidates)
    tone = lc.select_by_tone(candidates, xy[:, 0].astype(np.float32), 0.9)
    write_png(os.path.join(out, "particles_tone.png"), draw_particles(lc, to_px(lc.map_particles(v, f, tone)), size, 2.2))
    report.append(f"tone: {len(tone['triangle'])} of 6000 kept on a left-to-right ramp")
    # Stippling: a dark disc and a ramp, 200 x 200 density.
    y, x = (np.mgrid[0:200, 0:200] + 0.5) / 200
    density = np.clip(0.15 + 0.6 * x + 0.8 * np.exp(-((x - 0.35) ** 2 + (y - 0.6) ** 2) / 0.02), 0, 1).astype(np.float32)
    st = lc.weighted_voronoi_stipples(density, 1500, iterations=40, seed=2)
    write_png(os.path.join(out, "particles_stipple.png"), draw_particles(lc, st["points"] * 1.1 + 10, size, 2.0))
    e = st["energy"]
    report.append(f"stipple: energy {e[0]:.4g} -> {e[-1]:.4g} over {st['iterations_run']} iterations")
    # Coherence: dots coloured by stripes at rest ride an ARAP bend.
    bar = np.array([[0, 0], [6, 0], [6, 1.2], [0, 1.2]], float)
    m = lc.mesh_region([bar], vertex_budget=600, seed=3)
    v, f = m["vertices"], m["triangles"]
    p = lc.particles("BLUE_NOISE", v, f, 1500, 5)
    rest_xy = lc.map_particles(v, f, p)
    stripes = (np.floor(rest_xy[:, 0] * 1.5) % 2).astype(int)
    palette = np.float32([[0.80, 0.20, 0.12, 1.0], [0.12, 0.30, 0.70, 1.0]])
    colors = palette[stripes]
    handles = [np.flatnonzero(v[:, 0] < 0.4).astype(np.int32), np.flatnonzero(v[:, 0] > 5.6).astype(np.int32)]
    c, s_ = np.cos(1.0), np.sin(1.0)
    bend = np.array([[[1, 0, 0], [0, 1, 0]], [[c, -s_, 3.0 - 3.0 * c], [s_, c, -1.2 - 3.0 * s_ + 1.5]]], float)
    bent = lc.Deformer("ARAP", v, f, handles).solve_transforms(bend)
    for name, verts in (("rest", v), ("bent", bent)):
        xy = lc.map_particles(verts, f, p)
        scale = np.sqrt(np.abs(np.linalg.det(lc.triangle_jacobians(v, verts, f).reshape(-1, 2, 2))))[p["triangle"]]
        frame = paper((300, 240))
        lc.draw_dots(frame, np.ascontiguousarray((xy - [-0.5, -1.0]) * 40), 0.06 * 40 * scale, colors)
        write_png(os.path.join(out, f"particles_riding_{name}.png"), frame)
    return report


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--build", default="build")
    parser.add_argument("--out", default="docs/images")
    args = parser.parse_args()
    sys.path.insert(0, os.path.join(args.build, "blender_scripts", "addons"))
    from livecanvas import native

    lc = native.module()

    os.makedirs(args.out, exist_ok=True)
    region = [disc(0, 0, 10, 96), disc(3, 2, 3.5, 48)]
    bounds = ((-10.5, -10.5), (10.5, 10.5))
    report = []
    for iterations in (0, 30):
        m = lc.mesh_region(region, vertex_budget=800, lloyd_iterations=iterations, seed=2)
        write_png(os.path.join(args.out, f"mesh_lloyd_{iterations}.png"), draw_mesh(lc, m["vertices"], m["triangles"], (320, 320), bounds))
        report.append(f"lloyd {iterations}: {len(m['vertices'])} vertices, min angle {m['min_angle_degrees']:.1f} deg")
    a = [square(-6, -4, 2, 4)]
    b = [disc(2, 0, 4.5, 64)]
    for op in ("UNION", "INTERSECTION", "DIFFERENCE"):
        loops = lc.region_boolean(a, b, op)
        m = lc.mesh_region(loops, vertex_budget=500, seed=1)
        write_png(os.path.join(args.out, f"boolean_{op.lower()}.png"),
                  draw_mesh(lc, m["vertices"], m["triangles"], (260, 200), ((-7, -5), (7, 5))))
        report.append(f"{op.lower()}: area {m['mesh_area']:.3f}")
    # A silhouette: a star-shaped alpha mask traced, simplified and meshed.
    y, x = np.mgrid[0:200, 0:200] + 0.5
    ang = np.arctan2(y - 100, x - 100)
    alpha = (np.hypot(x - 100, y - 100) < 60 + 25 * np.cos(5 * ang)).astype(np.float32)
    loops = lc.trace_alpha_contours(alpha, 0.5, 1.0)
    m = lc.mesh_region(loops, vertex_budget=600, seed=4)
    write_png(os.path.join(args.out, "silhouette_star.png"), draw_mesh(lc, m["vertices"], m["triangles"], (300, 300), ((10, 10), (190, 190))))
    report.append(f"silhouette: {len(loops)} loop(s), {len(m['vertices'])} vertices")
    report += deformer_images(lc, args.out)
    report += fold_images(lc, args.out)
    report += particle_images(lc, args.out)
    print("\n".join(report))


if __name__ == "__main__":
    main()

"""The walking dog of scripts/examples/walking_dog.py (issue 14 §2): a character of parented
parts, driven by a cycled walk, over a background tweened across the frame. The scene is the
example's own, so the example cannot rot without this failing."""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "scripts", "examples"))
import bpy  # noqa: E402
import numpy as np  # noqa: E402
import harness  # noqa: E402
import walking_dog  # noqa: E402

W, H = 320, 180
# Parts that overlap at rest, child first: the joints.
JOINTS = [("LegBackNear", "Body"), ("LegFrontNear", "Body"), ("LegBackFar", "Body"), ("LegFrontFar", "Body"),
          ("Head", "Body"), ("Tail", "Body"), ("Ear", "Head")]
# One whole cycle, frame by frame, and frames of later cycles (the Cycles modifier's repeats).
FRAMES = list(range(1, walking_dog.CYCLE + 1)) + [37, 60, 96]


def coverage(items):
    """{part name: (H, W) coverage in 0..1} of each draw item, rasterised by the native
    compositor as the FACES style would fill it."""
    from livecanvas import native

    lc = native.module()
    out = {}
    for item in items:
        frame = np.zeros((H, W, 4), np.float32)
        tris = np.ascontiguousarray(item.triangles, dtype=np.int32)
        colors = np.ones((len(tris), 4), np.float32)
        lc.composite_faces(frame, np.ascontiguousarray(item.pixels[:, :2], dtype=np.float64), tris, colors, 4)
        out[item.name] = frame[:, :, 3]
    return out


def world_positions(obj, evaluated):
    depsgraph = bpy.context.evaluated_depsgraph_get()
    mesh = obj.evaluated_get(depsgraph).data if evaluated else obj.data
    co = np.empty(len(mesh.vertices) * 3)
    keys = obj.data.shape_keys
    (mesh.vertices if evaluated or keys is None else keys.reference_key.data).foreach_get("co", co)
    m = np.array(obj.matrix_world)
    return co.reshape(-1, 3) @ m[:3, :3].T + m[:3, 3]


def triangles(obj):
    obj.data.calc_loop_triangles()
    tris = np.empty(len(obj.data.loop_triangles) * 3, np.int32)
    obj.data.loop_triangles.foreach_get("vertices", tris)
    return tris.reshape(-1, 3)


def boundary_vertices(obj):
    tris = triangles(obj)
    edges = np.sort(np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]]), axis=1)
    unique, counts = np.unique(edges, axis=0, return_counts=True)
    return unique[counts == 1]


def inside(points, xy, tris):
    """(N,) bool: each point (N, 2) lies in some triangle of the mesh xy (V, 2), tris (F, 3)."""
    a, b, c = xy[tris[:, 0]], xy[tris[:, 1]], xy[tris[:, 2]]
    def cross(o, p, q):
        return (p[None, :, 0] - o[None, :, 0]) * (q[:, None, 1] - o[None, :, 1]) - \
               (p[None, :, 1] - o[None, :, 1]) * (q[:, None, 0] - o[None, :, 0])
    d1, d2, d3 = cross(a, b, points), cross(b, c, points), cross(c, a, points)
    has_neg = (d1 < 0) | (d2 < 0) | (d3 < 0)
    has_pos = (d1 > 0) | (d2 > 0) | (d3 > 0)
    return (~(has_neg & has_pos)).any(axis=1)


def distance_to_edges(points, xy, edges):
    p, q = xy[edges[:, 0]][None], xy[edges[:, 1]][None]
    d = q - p
    t = np.clip(((points[:, None] - p) * d).sum(-1) / (d * d).sum(-1), 0, 1)
    return np.linalg.norm(points[:, None] - (p + t[..., None] * d), axis=-1).min(axis=1)


def seams(parts, margin=0.05):
    """Per joint (child, parent): the parent's outline vertices that lie inside the child at
    rest, at least margin inside: where the child covers the parent's edge."""
    out = {}
    for child, par in JOINTS:
        c, p = parts[child], parts[par]
        c_xy = world_positions(c, False)[:, :2]
        edge = boundary_vertices(p)
        candidates = np.unique(edge)
        p_xy = world_positions(p, False)[candidates, :2]
        keep = inside(p_xy, c_xy, triangles(c)) & (distance_to_edges(p_xy, c_xy, boundary_vertices(c)) > margin)
        out[(child, par)] = candidates[keep]
    return out


def build():
    parts = walking_dog.build("BRUSH")
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y = W, H
    return scene, parts


def test_parts_draw_in_rig_order():
    scene, _ = build()
    for frame in (1, 13):
        scene.frame_set(frame)
        names = [item.name for item in harness.draw_items(W, H)]
        position = {name: names.index(name) for name in names}
        assert names[0] == "Background", names
        for behind, front in (("LegBackFar", "Body"), ("LegFrontFar", "Body"), ("Tail", "Body"),
                              ("Body", "LegBackNear"), ("Body", "LegFrontNear"), ("Body", "Head"), ("Head", "Ear")):
            assert position[behind] < position[front], (frame, behind, front, names)


def test_joints_stay_closed_and_no_triangle_turns_inside_out_at_any_frame():
    from livecanvas import native

    lc = native.module()
    scene, parts = build()
    dog = [name for name in parts if name != "Background"]
    scene.frame_set(1)
    seam = seams(parts)
    assert all(len(v) >= 3 for v in seam.values()), {k: len(v) for k, v in seam.items()}  # every joint overlaps
    rest_overlap = None
    worst = {}
    for frame in FRAMES:
        scene.frame_set(frame)
        # No gap opens at a joint: where the child covered the parent's outline at rest, it
        # still does, so no background shows between the two parts.
        for (child, par), vertices in seam.items():
            c = parts[child]
            covered = inside(world_positions(parts[par], True)[vertices, :2], world_positions(c, True)[:, :2], triangles(c))
            assert covered.all(), (frame, child, par, int((~covered).sum()), len(vertices))
        # And, as drawn: each pair keeps most of its overlap in pixels.
        cover = coverage(i for i in harness.draw_items(W, H) if i.name in dog)
        overlap = {(a, b): float(np.minimum(cover[a], cover[b]).sum()) for a, b in JOINTS}
        rest_overlap = rest_overlap or overlap
        for joint, area in overlap.items():
            worst[joint] = min(worst.get(joint, np.inf), area / rest_overlap[joint])
        for name in dog:
            obj = parts[name]
            inverted = lc.count_inverted_triangles(world_positions(obj, False)[:, :2].copy(),
                                                   world_positions(obj, True)[:, :2].copy(), triangles(obj))
            assert inverted == 0, (frame, name, inverted)
    assert all(ratio > 0.6 for ratio in worst.values()), worst


def test_the_walk_moves_the_paws_and_the_background_slides_under_them():
    scene, parts = build()
    bg = parts["Background"]

    def paw_x(frame):
        scene.frame_set(frame)
        obj = parts["LegFrontNear"]
        co = np.empty(len(obj.data.vertices) * 3)
        obj.evaluated_get(bpy.context.evaluated_depsgraph_get()).data.vertices.foreach_get("co", co)
        rest = np.empty(len(obj.data.vertices) * 3)
        obj.data.vertices.foreach_get("co", rest)
        return co.reshape(-1, 3)[rest.reshape(-1, 3)[:, 1] < walking_dog.GROUND + 0.2, 0].mean()

    # A full cycle later the pose is the same (the Cycles modifier), half a cycle later it is not.
    a, b, c = paw_x(3), paw_x(3 + walking_dog.CYCLE), paw_x(3 + walking_dog.CYCLE // 2)
    assert abs(a - b) < 1e-4 and abs(a - c) > 0.3, (a, b, c)
    scene.frame_set(1)
    x1 = bg.matrix_world.translation.x
    scene.frame_set(49)
    assert abs((x1 - bg.matrix_world.translation.x) - 48 * walking_dog.STRIDE / 12) < 1e-4


harness.run(globals())

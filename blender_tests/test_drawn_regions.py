"""Regions drawn the way animators draw: lassos that cross themselves, Draw Region in one
click, and Re-mesh from Source after the outline was edited (issue 13 §3)."""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402
import numpy as np  # noqa: E402
import harness  # noqa: E402
from harness import circle_curve, expect_error, make_active, mesh_area  # noqa: E402


def square(x0, y0, x1, y1, z=0.0):
    return [(x0, y0, z), (x1, y0, z), (x1, y1, z), (x0, y1, z)]


def test_a_lasso_that_crosses_itself_becomes_the_area_it_encloses():
    # A square lasso whose right side curls out and back across itself (crossing at (4.5, 2.5)):
    # the square, the bulge to the crossing and the curl beyond it.
    lasso = [(0, 0, 0), (4, 0, 0), (4, 2, 0), (5, 3, 0), (5, 2, 0), (4, 3, 0), (4, 4, 0), (0, 4, 0)]
    gp = harness.grease_pencil_object("Lasso", [lasso])
    make_active(gp)
    assert bpy.ops.livecanvas.mesh_from_region(density=20) == {"FINISHED"}
    assert abs(mesh_area(bpy.context.active_object) - 16.5) < 1e-4
    make_active(gp)
    expect_error("crosses itself", bpy.ops.livecanvas.mesh_from_region, density=20, fill_crossings=False)


def test_a_lasso_that_runs_past_its_start_meshes_as_one_lap():
    n = 48
    t = 2 * math.pi * 1.06 * np.arange(n) / (n - 1)
    r = 1.0 + 0.08 * np.sin(3 * t) + 0.04 * np.cos(7 * t)
    stroke = np.stack([1.3 * r * np.cos(t), r * np.sin(t), np.zeros(n)], axis=1)
    gp = harness.grease_pencil_object("Overshoot", [stroke])
    make_active(gp)
    assert bpy.ops.livecanvas.mesh_from_region(density=60) == {"FINISHED"}
    region = bpy.context.active_object
    # A clean mesh: the boundary is the lap's, not split into hundreds of pieces where the
    # overshoot nearly retraces the start (the hairline needles there made 690 boundary
    # vertices and 0° triangles before the lasso was closed at its crossing).
    assert len(region.data.vertices) < 300
    assert abs(mesh_area(region) - 4.08) < 0.03


def test_a_lasso_drawn_round_twice_and_a_figure_eight():
    twice = square(0, 0, 1, 1) + square(0, 0, 1, 1)
    eight = [(0, 0, 0), (1, 1, 0), (2, 0, 0), (3, 1, 0), (2, 2, 0), (1, 1, 0), (0, 2, 0), (-1, 1, 0)]
    for strokes, area in (([twice], 1.0), ([eight], 4.0)):
        gp = harness.grease_pencil_object("Lasso", strokes)
        make_active(gp)
        assert bpy.ops.livecanvas.mesh_from_region(density=200) == {"FINISHED"}
        assert abs(mesh_area(bpy.context.active_object) - area) < 1e-4, (strokes, mesh_area(bpy.context.active_object))


def test_a_stroke_inside_another_is_a_hole_whichever_way_it_was_drawn():
    outer = square(0, 0, 4, 4)
    inner = square(1, 1, 3, 3)  # drawn the same way round as the outer one
    gp = harness.grease_pencil_object("Ring", [outer, inner])
    make_active(gp)
    assert bpy.ops.livecanvas.mesh_from_region(density=50) == {"FINISHED"}
    assert abs(mesh_area(bpy.context.active_object) - 12.0) < 1e-6


def test_a_lasso_that_encloses_nothing_is_refused_and_creates_nothing():
    line = [(0, 0, 0), (1, 0, 0), (2, 0, 0), (1, 0, 0)]
    gp = harness.grease_pencil_object("Line", [line])
    make_active(gp)
    before = set(bpy.data.objects.keys())
    expect_error("encloses no area", bpy.ops.livecanvas.mesh_from_region)
    assert set(bpy.data.objects.keys()) == before


def test_draw_region_makes_the_active_layer_a_region_and_hides_the_drawing():
    gp = harness.grease_pencil_object("Drawing", [square(10, 10, 11, 11)])  # layer "L"
    harness.add_grease_pencil_layer(gp, "Body", [square(0, 0, 2, 1), square(3, 0, 4, 1)])
    make_active(gp)
    assert bpy.ops.livecanvas.draw_region(density=100) == {"FINISHED"}
    region = bpy.context.active_object
    assert region.livecanvas.is_region and region.name.startswith("Drawing_Body")
    assert abs(mesh_area(region) - 3.0) < 1e-6, "both strokes of the active layer, not layer L"
    assert region.livecanvas.source == gp and region.livecanvas.source_layer == "Body"
    assert region.livecanvas.source_stroke == -1
    assert gp.hide_get() and gp.hide_render, "the drawing is hidden, in renders too"
    assert len(region.livecanvas.particle_passes) == 1
    # Only the last stroke.
    gp.hide_set(False)
    make_active(gp)
    assert bpy.ops.livecanvas.draw_region(strokes="LAST", density=100) == {"FINISHED"}
    last = bpy.context.active_object
    assert abs(mesh_area(last) - 1.0) < 1e-6
    world = np.array([last.matrix_world @ v.co for v in last.data.vertices])
    assert world[:, 0].min() > 2.99, "the stroke drawn last: the one at x = 3…4"
    assert last.livecanvas.source_stroke == 1


def test_draw_region_in_the_front_plane_of_the_2d_animation_template():
    gp = harness.grease_pencil_object("Front", [[(0, 0, 0), (2, 0, 0), (2, 0, 1), (0, 0, 1)]])
    make_active(gp)
    assert bpy.ops.livecanvas.draw_region(density=100) == {"FINISHED"}
    region = bpy.context.active_object
    world = np.array([region.matrix_world @ v.co for v in region.data.vertices])
    assert np.abs(world[:, 1]).max() < 1e-6
    # Edited in the same plane: re-meshed where it was drawn, even after the region moved.
    harness.map_stroke_points(gp, "L", lambda co: co * np.array([1.5, 1.0, 1.0]))
    region.location.x += 5.0
    make_active(region)
    assert bpy.ops.livecanvas.remesh_from_source() == {"FINISHED"}
    assert abs(mesh_area(region) - 3.0) < 1e-6
    bpy.context.view_layer.update()
    world = np.array([region.matrix_world @ v.co for v in region.data.vertices])
    assert np.allclose(world.min(axis=0), [5, 0, 0], atol=1e-5) and np.allclose(world.max(axis=0), [8, 0, 1], atol=1e-5)
    # Edited out of its plane: refused, with the distance, and the mesh is kept.
    vertices = len(region.data.vertices)
    harness.map_stroke_points(gp, "L", lambda co: co + np.outer(co[:, 0], [0, 0.5, 0]))
    make_active(region)
    expect_error("has left the plane", bpy.ops.livecanvas.remesh_from_source)
    assert len(region.data.vertices) == vertices


def test_remesh_from_source_keeps_handles_references_and_passes():
    src = circle_curve("Outline", 0, splines=[(0, 0, 1, 4)])
    src.data.splines[0].points.foreach_set("co", [-2, -0.5, 0, 1, 2, -0.5, 0, 1, 2, 0.5, 0, 1, -2, 0.5, 0, 1])
    make_active(src)
    assert bpy.ops.livecanvas.mesh_from_region(method="BUDGET", vertex_budget=600, seed=4, boundary="UNIFORM") \
        == {"FINISHED"}
    region = bpy.context.active_object
    assert region.livecanvas.source == src
    left, left_idx = harness.add_handle(region, lambda p: p[:, 0] < -1.5)
    right, right_idx = harness.add_handle(region, lambda p: p[:, 0] > 1.5)
    image = bpy.data.images.new("Ref", 8, 8)
    reference = region.livecanvas.references.add()
    reference.image = image
    region.livecanvas.particle_passes[0].count = 1234
    region.livecanvas.style = "DOTS"
    material = bpy.data.materials.new("Paint")
    region.data.materials.append(material)
    painted = region.vertex_groups.new(name="Painted")  # weights painted by the user, not a handle
    rest = harness.positions(region, evaluated=False)
    painted.add([int(i) for i in np.flatnonzero(rest[:, 1] > 0.05)], 0.5, "REPLACE")

    # The animator widens the outline to x = ±2.5.
    src.data.splines[0].points.foreach_set("co", [-2.5, -0.5, 0, 1, 2.5, -0.5, 0, 1, 2.5, 0.5, 0, 1,
                                                  -2.5, 0.5, 0, 1])
    make_active(region)
    assert bpy.ops.livecanvas.remesh_from_source() == {"FINISHED"}
    assert region.livecanvas.mesh_method == "BUDGET" and region.livecanvas.mesh_boundary == "UNIFORM"
    assert abs(len(region.data.vertices) - 600) <= 8, "re-meshed with the region's own settings"
    assert abs(mesh_area(region) - 5.0) < 1e-6
    rest = harness.positions(region, evaluated=False)
    from livecanvas.blender import mesh_data
    members = mesh_data.scan_handle_vertex_sets(region)
    assert len(members) == 2 and [h.object for h in region.livecanvas.handles] == [left, right]
    # Each handle holds the new vertices where its old ones were (x beyond ±1.5), none elsewhere.
    assert rest[members[0], 0].max() < -1.5 + 0.2 and rest[members[1], 0].min() > 1.5 - 0.2
    assert len(members[0]) >= 0.6 * len(left_idx) and len(members[1]) >= 0.6 * len(right_idx)
    assert len(region.livecanvas.references) == 1 and region.livecanvas.references[0].image == image
    assert region.livecanvas.particle_passes[0].count == 1234 and region.livecanvas.style == "DOTS"
    assert list(region.data.materials) == [material]
    painted = region.vertex_groups["Painted"]
    weights = {v.index: g.weight for v in region.data.vertices for g in v.groups if g.group == painted.index}
    rest_now = harness.positions(region, evaluated=False)
    assert weights and all(rest_now[i, 1] > 0.0 for i in weights), "the painted top half, carried over"
    assert abs(np.mean(list(weights.values())) - 0.5) < 1e-6
    # And it still deforms: moving the right handle moves the right end.
    right.location.x += 1.0
    bpy.context.view_layer.update()
    moved = harness.positions(region)
    assert np.allclose(moved[members[1], 0] - rest[members[1], 0], 1.0, atol=1e-4)
    assert np.abs(moved[members[0]] - rest[members[0]]).max() < 1e-4


def test_remesh_refuses_a_region_with_baked_shape_keys():
    make_active(circle_curve("C", 1.0))
    assert bpy.ops.livecanvas.mesh_from_region(density=50) == {"FINISHED"}
    region = bpy.context.active_object
    region.shape_key_add(name="Basis", from_mix=False)
    region.shape_key_add(name="LiveCanvas_0001", from_mix=False)
    vertices = len(region.data.vertices)
    expect_error("has baked shape keys (LiveCanvas_0001) that a new mesh would lose",
                 bpy.ops.livecanvas.remesh_from_source)
    assert len(region.data.vertices) == vertices


def test_remesh_warns_about_handles_the_new_outline_left_behind():
    src = circle_curve("Outline", 0, splines=[(0, 0, 1, 4)])
    src.data.splines[0].points.foreach_set("co", [-2, -0.5, 0, 1, 2, -0.5, 0, 1, 2, 0.5, 0, 1, -2, 0.5, 0, 1])
    make_active(src)
    assert bpy.ops.livecanvas.mesh_from_region(density=100) == {"FINISHED"}
    region = bpy.context.active_object
    harness.add_handle(region, lambda p: p[:, 0] > 1.5)
    src.data.splines[0].points.foreach_set("co", [-2, -0.5, 0, 1, 0, -0.5, 0, 1, 0, 0.5, 0, 1, -2, 0.5, 0, 1])
    make_active(region)
    assert bpy.ops.livecanvas.remesh_from_source() == {"FINISHED"}  # with a warning naming the handle
    assert abs(mesh_area(region) - 2.0) < 1e-6
    group = region.vertex_groups[region.livecanvas.handles[0].vertex_group]
    assert not any(g.group == group.index for v in region.data.vertices for g in v.groups)
    # The deformation then says which handle is empty, instead of moving anything.
    from livecanvas.blender import live_deform
    bpy.context.view_layer.update()
    assert "has no vertices" in (live_deform.last_error(region) or "")


def test_remesh_from_source_refuses_without_a_source_or_when_it_was_deleted():
    make_active(circle_curve("C", 1.0))
    assert bpy.ops.livecanvas.mesh_from_region(density=50) == {"FINISHED"}
    region = bpy.context.active_object
    source = region.livecanvas.source
    make_active(region)
    assert bpy.ops.livecanvas.remesh_from_source.poll()
    bpy.data.objects.remove(source)
    assert not bpy.ops.livecanvas.remesh_from_source.poll()
    # A region from an image has no source.
    image = bpy.data.images.new("Blob", 16, 16, alpha=True)
    pixels = np.zeros((16, 16, 4), dtype=np.float32)
    pixels[4:12, 4:12] = 1.0
    image.pixels.foreach_set(pixels.ravel())
    assert bpy.ops.livecanvas.mesh_from_image(image=image.name) == {"FINISHED"}
    assert bpy.context.active_object.livecanvas.source is None
    assert not bpy.ops.livecanvas.remesh_from_source.poll()


if __name__ == "__main__":
    harness.run(globals())

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402
from mathutils import Vector  # noqa: E402
import numpy as np  # noqa: E402
import harness  # noqa: E402
from harness import circle_curve, expect_error, make_active, mesh_area, ortho_camera  # noqa: E402


def ngon_area(r, n):
    return 0.5 * n * r * r * math.sin(2 * math.pi / n)


def test_curve_with_hole_meshes_to_exact_area():
    src = harness.circle_curve("Ring", 0, splines=[(0, 0, 2.0, 96), (0.3, 0.2, 0.8, 48)])
    make_active(src)
    assert bpy.ops.livecanvas.mesh_from_region(density=150, lloyd_iterations=30, seed=3) == {"FINISHED"}
    obj = bpy.context.active_object
    assert obj is not src and obj.livecanvas.is_region
    assert src.name in bpy.data.objects  # the source is kept
    expected = ngon_area(2.0, 96) - ngon_area(0.8, 48)
    assert abs(mesh_area(obj) - expected) / expected < 1e-6, (mesh_area(obj), expected)
    # Nothing inside the hole.
    co = np.empty(len(obj.data.vertices) * 3)
    obj.data.vertices.foreach_get("co", co)
    co = co.reshape(-1, 3)
    obj.data.calc_loop_triangles()
    tri = np.empty(len(obj.data.loop_triangles) * 3, dtype=np.int64)
    obj.data.loop_triangles.foreach_get("vertices", tri)
    centroids = co[tri.reshape(-1, 3)].mean(axis=1)
    assert np.all(np.hypot(centroids[:, 0] - 0.3, centroids[:, 1] - 0.2) > 0.79)
    assert abs(len(co) - 150 * expected) < 0.02 * 150 * expected


def test_same_seed_same_mesh_and_transform_follows_source():
    src = circle_curve("C", 1.0, location=(3, 1, 0))
    make_active(src)
    bpy.ops.livecanvas.mesh_from_region(seed=5)
    a = bpy.context.active_object
    make_active(src)
    bpy.ops.livecanvas.mesh_from_region(seed=5)
    b = bpy.context.active_object
    ca, cb = (np.empty(len(o.data.vertices) * 3) for o in (a, b))
    a.data.vertices.foreach_get("co", ca)
    b.data.vertices.foreach_get("co", cb)
    assert ca.tobytes() == cb.tobytes()
    assert tuple(a.location) == (3, 1, 0)


def test_bezier_curve_and_vertex_budget():
    bpy.ops.curve.primitive_bezier_circle_add(radius=1.5)
    src = bpy.context.active_object
    assert bpy.ops.livecanvas.mesh_from_region(method="BUDGET", vertex_budget=800) == {"FINISHED"}
    obj = bpy.context.active_object
    assert abs(len(obj.data.vertices) - 800) <= 8
    assert abs(mesh_area(obj) - math.pi * 1.5 ** 2) < 0.01 * math.pi * 1.5 ** 2
    assert src.name in bpy.data.objects
    make_active(src)
    assert bpy.ops.livecanvas.mesh_from_region(method="BUDGET", vertex_budget=100, boundary="UNIFORM") == {"FINISHED"}
    coarse = bpy.context.active_object
    assert abs(len(coarse.data.vertices) - 100) <= 2
    assert abs(mesh_area(coarse) - math.pi * 1.5 ** 2) < 0.03 * math.pi * 1.5 ** 2


def test_mesh_boundary_loops_become_region():
    bpy.ops.mesh.primitive_grid_add(x_subdivisions=4, y_subdivisions=4, size=2.0)
    assert bpy.ops.livecanvas.mesh_from_region(density=100) == {"FINISHED"}
    assert abs(mesh_area(bpy.context.active_object) - 4.0) / 4.0 < 1e-6


def test_grease_pencil_stroke_becomes_region():
    obj = harness.grease_pencil_object("GP", [[(0, 0, 0), (2, 0, 0), (2, 1, 0), (0, 1, 0)]])
    make_active(obj)
    assert bpy.ops.livecanvas.mesh_from_region(density=200) == {"FINISHED"}
    assert abs(mesh_area(bpy.context.active_object) - 2.0) / 2.0 < 1e-6


def test_bad_regions_give_clear_errors_and_change_nothing():
    curve = bpy.data.curves.new("Bow", "CURVE")
    spline = curve.splines.new("POLY")
    spline.points.add(3)
    spline.points.foreach_set("co", [0, 0, 0, 1, 1, 1, 0, 1, 1, 0, 0, 1, 0, 1, 0, 1])
    spline.use_cyclic_u = True
    bow = bpy.data.objects.new("Bow", curve)
    bpy.context.scene.collection.objects.link(bow)
    make_active(bow)
    before = set(bpy.data.objects.keys())
    # With Fill Crossings off, outlines are taken exactly as drawn, or refused.
    strict = dict(fill_crossings=False)
    expect_error("crosses itself", bpy.ops.livecanvas.mesh_from_region, **strict)
    # Duplicate consecutive points: refused, or dropped with repair.
    spline.points.foreach_set("co", [0, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 1, 1, 0, 1])
    expect_error("duplicate consecutive points", bpy.ops.livecanvas.mesh_from_region, **strict)
    assert bpy.ops.livecanvas.mesh_from_region(repair=True, **strict) == {"FINISHED"}
    make_active(bow)
    spline.points.foreach_set("co", [0, 0, 0, 1, 1, 0, 0, 1, float("nan"), 1, 0, 1, 0, 1, 0, 1])
    expect_error("non-finite", bpy.ops.livecanvas.mesh_from_region, **strict)
    expect_error("not finite", bpy.ops.livecanvas.mesh_from_region)
    spline.points.foreach_set("co", [0, 0, 0, 1, 1, 1, 0, 1, 2, 2, 0, 1, 3, 3, 0, 1])
    expect_error("doubles back", bpy.ops.livecanvas.mesh_from_region, **strict)
    expect_error("encloses no area", bpy.ops.livecanvas.mesh_from_region)
    spline.points.foreach_set("co", [0, 0, 0, 1, 1, 0, 0, 1, 1, 1, 0, 1, 0, 1, 0, 1])
    expect_error("vertex budget 0 is too small", bpy.ops.livecanvas.mesh_from_region, method="BUDGET", vertex_budget=0)
    expect_error("over the limit", bpy.ops.livecanvas.mesh_from_region, method="BUDGET", vertex_budget=10**9)
    expect_error("the limit is", bpy.ops.livecanvas.mesh_from_region, density=1e9)
    assert set(bpy.data.objects.keys()) - before == {"Bow_LiveCanvas"}  # only the repaired one


def test_outlines_in_any_plane_become_regions_where_they_were_drawn():
    # The 2D Animation template draws Grease Pencil in the front (XZ) plane.
    gp = harness.grease_pencil_object("Front", [[(0, 0, 0), (2, 0, 0), (2, 0, 1), (0, 0, 1)]])
    make_active(gp)
    assert bpy.ops.livecanvas.mesh_from_region(density=200) == {"FINISHED"}
    region = bpy.context.active_object
    assert abs(mesh_area(region) - 2.0) / 2.0 < 1e-6
    world = np.array([region.matrix_world @ v.co for v in region.data.vertices])
    assert np.abs(world[:, 1]).max() < 1e-6, "the region lies in the XZ plane it was drawn in"
    assert np.allclose(world.min(axis=0), [0, 0, 0], atol=1e-6) and np.allclose(world.max(axis=0), [2, 0, 1], atol=1e-6)
    normal = region.matrix_world.to_3x3() @ Vector((0, 0, 1))
    assert normal.y < -0.999, "it faces the front view"
    # A curve in a tilted plane.
    src = circle_curve("Tilted", 1.0, location=(5, 0, 0))
    src.rotation_euler = (0.6, 0.2, 0.0)
    src.data.dimensions = "3D"
    for point in src.data.splines[0].points:
        point.co.z = 0.3 * point.co.x  # still one plane, now tilted in the curve's own space
    make_active(src)
    assert bpy.ops.livecanvas.mesh_from_region(density=100) == {"FINISHED"}
    region = bpy.context.active_object
    world = np.array([region.matrix_world @ v.co for v in region.data.vertices])
    centre = world.mean(axis=0)
    _, _, axes = np.linalg.svd(world - centre)
    assert np.abs((world - centre) @ axes[2]).max() < 1e-5, "the region is flat"
    source = np.array([src.matrix_world @ p.co.xyz for p in src.data.splines[0].points])
    assert np.abs((source - centre) @ axes[2]).max() < 1e-5, "in the outline's own plane"


def test_a_new_region_has_nothing_selected_and_its_handles_show_in_front():
    make_active(circle_curve("C", 1.0))
    assert bpy.ops.livecanvas.mesh_from_region(density=60) == {"FINISHED"}
    region = bpy.context.active_object
    selected = np.empty(len(region.data.vertices), bool)
    region.data.vertices.foreach_get("select", selected)
    assert not selected.any(), "Tab + Add Handle would make one handle of the whole mesh"
    assert not bpy.ops.livecanvas.add_handle.poll(), "Add Handle waits for Edit Mode and a selection"
    harness.add_handle(region, lambda p: p[:, 0] > 0.8)
    assert region.livecanvas.handles[0].object.show_in_front


def test_tilted_source_is_refused():
    src = circle_curve("C", 1.0)
    src.data.dimensions = "3D"
    src.data.splines[0].points[3].co.z = 0.5
    make_active(src)
    expect_error("not flat", bpy.ops.livecanvas.mesh_from_region)


def _squares():
    a = circle_curve("A", 0, splines=[(0, 0, 1, 4)])  # a diamond of "radius" 1: area 2
    b = circle_curve("B", 0, splines=[(0, 0, 1, 4)], location=(1, 0, 0))
    return a, b


def test_region_boolean_union_intersection_difference():
    a, b = _squares()
    # Diamonds |x|+|y|<=1 and |x-1|+|y|<=1 overlap in a square of area 0.5.
    expected = {"UNION": 3.5, "INTERSECTION": 0.5, "DIFFERENCE": 1.5}
    for op, area in expected.items():
        make_active(a, b)
        assert bpy.ops.livecanvas.region_boolean(operation=op, density=300) == {"FINISHED"}, op
        out = bpy.context.active_object
        assert out.livecanvas.is_region and out.name.startswith("A_")
        # Blender stores positions in float32: relative error about 1e-8.
        assert abs(mesh_area(out) - area) / area < 1e-6, (op, mesh_area(out))


def test_region_boolean_needs_two_regions_and_reports_empty():
    a, b = _squares()
    make_active(a)
    expect_error("select exactly two regions", bpy.ops.livecanvas.region_boolean)
    b.location = (5, 0, 0)
    make_active(a, b)
    expect_error("is empty", bpy.ops.livecanvas.region_boolean, operation="INTERSECTION")


def _disc_image(name, size=64, radius=20):
    image = bpy.data.images.new(name, size, size, alpha=True)
    y, x = np.mgrid[0:size, 0:size] + 0.5
    alpha = (np.hypot(x - size / 2, y - size / 2) <= radius).astype(np.float32)
    rgba = np.ones((size, size, 4), np.float32)
    rgba[:, :, 3] = alpha
    image.pixels.foreach_set(rgba.ravel())
    return image


def test_mesh_from_image_grid_and_silhouette():
    image = _disc_image("Disc")
    assert bpy.ops.livecanvas.mesh_from_image(image="Disc", mode="GRID", columns=8, size=2.0) == {"FINISHED"}
    grid = bpy.context.active_object
    assert len(grid.data.vertices) == 81 and abs(mesh_area(grid) - 4.0) / 4.0 < 1e-6
    assert "LiveCanvas" in grid.data.uv_layers
    assert bpy.ops.livecanvas.mesh_from_image(image="Disc", mode="SILHOUETTE", size=2.0, density=200) == {"FINISHED"}
    sil = bpy.context.active_object
    expected = math.pi * (20 / 32) ** 2  # radius 20 px of 64 px across 2 units
    assert abs(mesh_area(sil) - expected) < 0.03 * expected, (mesh_area(sil), expected)


def test_mesh_from_image_errors():
    expect_error("no image named", bpy.ops.livecanvas.mesh_from_image, image="Nope")
    empty = bpy.data.images.new("Clear", 8, 8, alpha=True)
    empty.pixels.foreach_set(np.zeros(8 * 8 * 4, np.float32))
    expect_error("image 'Clear': no pixels with alpha", bpy.ops.livecanvas.mesh_from_image, image="Clear", mode="SILHOUETTE")
    expect_error("cannot open '/nonexistent/drawing.png'", bpy.ops.livecanvas.mesh_from_image,
                 filepath="/nonexistent/drawing.png")


def test_mesh_from_image_opens_a_file():
    image = _disc_image("Disc")
    path = os.path.join(harness.tmp_dir(), "disc.png")
    image.filepath_raw, image.file_format = path, "PNG"
    image.save()
    bpy.data.images.remove(image)
    assert bpy.ops.livecanvas.mesh_from_image(filepath=path, mode="SILHOUETTE", size=2.0, density=100) == {"FINISHED"}
    region = bpy.context.active_object
    assert region.name == "disc.png_LiveCanvas"
    expected = math.pi * (20 / 32) ** 2
    assert abs(mesh_area(region) - expected) < 0.03 * expected
    # Opening the same file again reuses the loaded image.
    assert bpy.ops.livecanvas.mesh_from_image(filepath=path) == {"FINISHED"}
    assert len([i for i in bpy.data.images if i.filepath == path]) == 1



def test_a_mesh_or_an_image_that_would_not_fit_in_memory_is_refused_before_it_is_made():
    os.environ["LIVECANVAS_MEMORY_LIMIT_GB"] = "0.5"  # a farm node's share
    try:
        curve = circle_curve("Big", 1.0)
        make_active(curve)
        objects = len(bpy.data.objects)
        message = harness.expect_error("would need about", bpy.ops.livecanvas.mesh_from_region,
                                       method="BUDGET", vertex_budget=1_000_000)
        assert "a mesh of about 1,000,000 vertices" in message and "LIVECANVAS_MEMORY_LIMIT_GB=0.5" in message, message
        assert len(bpy.data.objects) == objects, "a refused meshing must create nothing"
        assert bpy.ops.livecanvas.mesh_from_region(method="BUDGET", vertex_budget=500) == {"FINISHED"}
        region = bpy.context.active_object
        image = bpy.data.images.new("Huge", 4096, 4096)
        image.generated_type = "UV_GRID"
        make_active(region)
        assert bpy.ops.livecanvas.reference_add(kind="IMAGE", image="Huge") == {"FINISHED"}
        region.livecanvas.style = "DOTS"
        ortho_camera(4.0, size=(32, 32))
        with_error = harness.expect_error("image 'Huge' (4096 x 4096 px) would need about",
                                          bpy.ops.render.render)
        assert "use a smaller copy of it" in with_error
    finally:
        del os.environ["LIVECANVAS_MEMORY_LIMIT_GB"]

harness.run(globals())

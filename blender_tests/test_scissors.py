"""The magic wand: intelligent scissors from Python (issue 13 §2). The interactive tool in the
Image Editor runs the same code after its clicks; docs/animating.md shows it in use."""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402
import numpy as np  # noqa: E402
import harness  # noqa: E402
from harness import expect_error, mesh_area  # noqa: E402

SIZE, RADIUS, CENTRE = 512, 200.0, (250.0, 262.0)


def ring_image(name="Sketch"):
    """A dark antialiased circle, 1.5 px wide, on a noisy light background (a scanned sketch)."""
    y, x = np.mgrid[0:SIZE, 0:SIZE] + 0.5
    distance = np.abs(np.hypot(x - CENTRE[0], y - CENTRE[1]) - RADIUS)
    ink = np.clip(1.25 - distance, 0.0, 1.0)  # 1 within 0.25 px of the circle, 0 beyond 1.25 px
    noise = np.random.default_rng(7).normal(0.0, 0.04, (SIZE, SIZE))
    grey = np.clip(0.85 + noise - 0.7 * ink, 0.0, 1.0)
    rgba = np.ones((SIZE, SIZE, 4), dtype=np.float32)
    rgba[:, :, :3] = grey[:, :, None]
    image = bpy.data.images.new(name, SIZE, SIZE)
    image.pixels.foreach_set(rgba.ravel())
    return image


def seeds_on_circle(count, start=0.3):
    return [{"name": "", "co": (CENTRE[0] + RADIUS * math.cos(start + 2 * math.pi * i / count),
                                CENTRE[1] + RADIUS * math.sin(start + 2 * math.pi * i / count))}
            for i in range(count)]


def test_five_seeds_trace_the_circle_within_one_percent_of_its_area():
    image = ring_image()
    bpy.context.scene.cursor.location = (1.0, 2.0, 0.0)
    assert bpy.ops.livecanvas.scissors_region(image=image.name, seeds=seeds_on_circle(5), size=2.0,
                                              density=2000) == {"FINISHED"}
    region = bpy.context.active_object
    assert region.livecanvas.is_region and region.name == "Sketch_LiveCanvas"
    scale = 2.0 / SIZE
    true_area = math.pi * RADIUS ** 2 * scale ** 2
    assert abs(mesh_area(region) - true_area) / true_area < 0.01, (mesh_area(region), true_area)
    # Placed as Mesh from Image places its grid: the image centred on the 3D cursor, its UVs
    # laying the image over the region.
    assert tuple(region.location) == (1.0, 2.0, 0.0)
    co = harness.positions(region, evaluated=False)
    centre = (co[:, 0].min() + co[:, 0].max()) / 2, (co[:, 1].min() + co[:, 1].max()) / 2
    expected = ((CENTRE[0] - SIZE / 2) * scale, (CENTRE[1] - SIZE / 2) * scale)
    assert np.allclose(centre, expected, atol=2 * scale), (centre, expected)
    assert "LiveCanvas" in region.data.uv_layers


def test_four_to_six_seeds_along_dark_lines_give_the_area_whatever_the_first_seed():
    # Following edges, the path keeps to one side of the 1.5 px line or the other (within 1 %);
    # following dark lines it keeps to the line's middle.
    image = ring_image()
    true_area = math.pi * RADIUS ** 2 * (2.0 / SIZE) ** 2
    for count in (4, 5, 6):
        for start in (0.3, 1.1):
            assert bpy.ops.livecanvas.scissors_region(image=image.name, seeds=seeds_on_circle(count, start),
                                                      follow="LINES", density=2000) == {"FINISHED"}
            area = mesh_area(bpy.context.active_object)
            assert abs(area - true_area) / true_area < 0.004, (count, start, area, true_area)


def test_line_art_on_a_transparent_background_is_traced_where_it_shows():
    # Black lines in black RGB everywhere: only alpha says where the lines are.
    source = ring_image("Ink")
    rgba = np.empty(SIZE * SIZE * 4, dtype=np.float32)
    source.pixels.foreach_get(rgba)
    rgba = rgba.reshape(SIZE, SIZE, 4)
    ink = np.clip((0.85 - rgba[:, :, 0]) / 0.7, 0.0, 1.0)
    transparent = bpy.data.images.new("Transparent", SIZE, SIZE, alpha=True, float_buffer=True)
    transparent.pixels.foreach_set(np.dstack([np.zeros((SIZE, SIZE, 3)), ink]).astype(np.float32).ravel())
    assert bpy.ops.livecanvas.scissors_region(image="Transparent", seeds=seeds_on_circle(5), follow="LINES",
                                              density=2000) == {"FINISHED"}
    true_area = math.pi * RADIUS ** 2 * (2.0 / SIZE) ** 2
    assert abs(mesh_area(bpy.context.active_object) - true_area) / true_area < 0.004


def test_seeds_may_come_back_to_a_pixel_visited_before():
    image = ring_image()
    seeds = seeds_on_circle(5)
    seeds.insert(3, {"name": "", "co": seeds[1]["co"]})  # back to seed 2's pixel, not next to it
    assert bpy.ops.livecanvas.scissors_region(image=image.name, seeds=seeds, density=500) == {"FINISHED"}


def test_bad_input_says_what_is_wrong_and_creates_nothing():
    image = ring_image()
    before = set(bpy.data.objects.keys())
    run = bpy.ops.livecanvas.scissors_region
    expect_error("no image named 'Nope'", run, image="Nope", seeds=seeds_on_circle(4))
    expect_error("at least 2 seeds, got 1", run, image=image.name, seeds=seeds_on_circle(1))
    outside = seeds_on_circle(4) + [{"name": "", "co": (600.0, 10.0)}]
    expect_error("seed 5 at (600, 10) is outside the image (0 <= x < 512, 0 <= y < 512 pixels)", run,
                 image=image.name, seeds=outside)
    repeated = seeds_on_circle(4)
    repeated.insert(2, {"name": "", "co": repeated[1]["co"]})
    expect_error("seeds 2 and 3 follow each other in the same pixel", run, image=image.name, seeds=repeated)
    flat = bpy.data.images.new("Flat", 64, 64)
    flat.pixels.foreach_set(np.full(64 * 64 * 4, 0.5, dtype=np.float32))
    expect_error("image 'Flat' has no edges to follow", run, image="Flat",
                 seeds=[{"name": "", "co": c} for c in ((5, 5), (50, 5), (30, 50))])
    assert set(bpy.data.objects.keys()) == before


if __name__ == "__main__":
    harness.run(globals())

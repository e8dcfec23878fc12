"""Particles, references and the render engine's coherence (issue 4), on rendered frames."""
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402
import numpy as np  # noqa: E402
import harness  # noqa: E402
from harness import add_handle, circle_curve, make_active, ortho_camera, render_exr  # noqa: E402

PX_PER_UNIT = 50.0  # ortho scale 4 over 200 px


def split_image(name="Split", size=(64, 32)):
    """Left half red, right half blue, a generated image packed into the .blend."""
    image = bpy.data.images.new(name, *size, float_buffer=True)
    px = np.zeros((size[1], size[0], 4), np.float32)
    px[:, : size[0] // 2] = (1, 0, 0, 1)
    px[:, size[0] // 2:] = (0, 0, 1, 1)
    image.pixels.foreach_set(px.ravel())
    image.pack()
    return image


def dotted_bar(count=3000, distribution="BLUE_NOISE", image=None, handles=False):
    """A 2 x 1 bar region drawn with DOTS coloured by a reference image."""
    curve = circle_curve("BarSrc", 0, splines=[(0, 0, 1, 4)])
    curve.data.splines[0].points.foreach_set("co", [-1, -0.5, 0, 1, 1, -0.5, 0, 1, 1, 0.5, 0, 1, -1, 0.5, 0, 1])
    make_active(curve)
    assert bpy.ops.livecanvas.mesh_from_region(method="BUDGET", vertex_budget=400, seed=1) == {"FINISHED"}
    obj = bpy.context.active_object
    curve.hide_render = True
    obj.livecanvas.particle_passes.clear()  # the scene sets its own passes
    settings = obj.livecanvas
    settings.style = "DOTS"
    settings.dot_size = 0.03
    assert bpy.ops.livecanvas.particle_pass_add(distribution=distribution, count=count, seed=3) == {"FINISHED"}
    image = image or split_image()
    assert bpy.ops.livecanvas.reference_add(kind="IMAGE", image=image.name, alignment="STRETCH") == {"FINISHED"}
    if handles:
        add_handle(obj, lambda p: p[:, 0] < -0.9)
        add_handle(obj, lambda p: p[:, 0] > 0.9)
    return obj


def render(name):
    return render_exr(os.path.join(harness.tmp_dir(), name + ".exr"))


def test_dots_take_their_colour_from_the_image_reference():
    ortho_camera(4.0)
    bpy.context.scene.render.film_transparent = True
    dotted_bar()
    px = render("split")
    left, right = px[:, 40:90], px[:, 110:160]  # x in px: the bar spans 50..150
    assert left[:, :, 3].sum() > 100 and right[:, :, 3].sum() > 100, "no dots drawn"
    assert left[:, :, 0].sum() > 50 * left[:, :, 2].sum(), "left dots are not red"
    assert right[:, :, 2].sum() > 50 * right[:, :, 0].sum(), "right dots are not blue"


def test_fractional_reference_index_blends_in_linear_light():
    ortho_camera(4.0)
    bpy.context.scene.render.film_transparent = True
    obj = dotted_bar()
    bpy.ops.livecanvas.reference_add(kind="COLOR")
    obj.livecanvas.references[1].color = (0.0, 1.0, 0.0, 1.0)
    obj.livecanvas.reference_index = 1.0
    green = render("green")
    obj.livecanvas.reference_index = 0.5
    half = render("half")
    covered = green[:, :, 3] > 0.05
    assert covered.sum() > 50
    straight = lambda px: px[covered][:, :3] / px[covered][:, 3:4]  # noqa: E731 - un-premultiplied colour
    assert np.allclose(straight(green), (0, 1, 0), atol=1e-5)
    assert np.allclose(straight(half)[:, 1], 0.5, atol=1e-5), "the blend is not half-way in linear light"
    assert np.allclose(straight(half)[:, [0, 2]].sum(axis=1), 0.5, atol=1e-5)


def test_still_scene_renders_bit_identical_frames():
    ortho_camera(4.0)
    dotted_bar()
    a, b = render("still1"), render("still2")
    assert a.tobytes() == b.tobytes()


def test_whole_pixel_handle_moves_shift_the_frame_exactly():
    ortho_camera(4.0, size=(256, 256))  # 64 px per unit: whole pixels are exact binary fractions
    bpy.context.scene.render.film_transparent = True
    obj = dotted_bar(handles=True)
    for handle in obj.livecanvas.handles:  # start from locations a float32 holds exactly
        handle.object.location = [round(v * 64) / 64 for v in handle.object.location]
    before = render("shift0")
    for handle in obj.livecanvas.handles:
        handle.object.location.x += 3 / 64  # 3 px right
        handle.object.location.y += 2 / 64  # 2 px up
    after = render("shift1")
    # Inside the object (away from the frame edge) the frame moved by exactly (3, 2) px.
    assert before[:, :, 3].sum() > 100
    assert after[2:, 3:].tobytes() == before[:-2, :-3].tobytes(), \
        f"max difference {np.abs(after[2:, 3:] - before[:-2, :-3]).max()}"


def test_frame_order_and_thread_count_do_not_change_a_frame():
    ortho_camera(4.0)
    scene = bpy.context.scene
    obj = dotted_bar(handles=True)
    right = obj.livecanvas.handles[1].object
    right.location.x = 1.0
    right.keyframe_insert("location", frame=1)
    right.location.x = 1.6
    right.rotation_euler.z = 0.4
    right.keyframe_insert("location", frame=5)
    right.keyframe_insert("rotation_euler", frame=5)
    scene.render.threads_mode = "FIXED"
    scene.render.threads = 1
    sequential = {}
    for frame in (1, 2, 3, 4, 5):
        scene.frame_set(frame)
        sequential[frame] = render(f"seq{frame}")
    assert sequential[1].tobytes() != sequential[3].tobytes(), "the animation does not move"
    scene.render.threads = 4
    for frame in (4, 2, 5, 1, 3):  # shuffled, and on several threads
        scene.frame_set(frame)
        assert render(f"shuffled{frame}").tobytes() == sequential[frame].tobytes(), f"frame {frame} differs"
    # Frame 3 rendered alone by a fresh `blender -b` process, as a farm node would.
    blend = os.path.join(harness.tmp_dir(), "shot.blend")
    bpy.ops.wm.save_as_mainfile(filepath=blend)
    out = os.path.join(harness.tmp_dir(), "alone_")
    subprocess.run(harness.blender_command() + ["-b", blend, "-o", out + "#", "-F", "OPEN_EXR", "-f", "3"],
                   env=harness.farm_env(), check=True, capture_output=True)
    image = bpy.data.images.load(out + "3.exr")
    alone = np.empty(image.size[0] * image.size[1] * 4, np.float32)
    image.pixels.foreach_get(alone)
    assert alone.tobytes() == sequential[3].tobytes(), "frame 3 alone differs from frame 3 of the run"


def test_particles_are_made_once_and_again_only_when_their_inputs_change():
    import types

    from livecanvas.frame import cache, particles

    ortho_camera(4.0)
    obj = dotted_bar(handles=True)
    cache.clear_all()
    calls = []

    class CountingNative:
        def __init__(self, real):
            self.real = real

        def particles(self, *args, **kwargs):
            calls.append(args[0])
            return self.real.particles(*args, **kwargs)

        def __getattr__(self, name):
            return getattr(self.real, name)

    original = particles.native
    real = original.module()
    particles.native = types.SimpleNamespace(module=lambda: CountingNative(real))
    try:
        for frame in (1, 2, 3):
            bpy.context.scene.frame_set(frame)
            obj.livecanvas.handles[1].object.location.x += 0.1
            render(f"cache{frame}")
        assert len(calls) == 1, f"particles were made {len(calls)} times over three frames"
        obj.livecanvas.particle_passes[0].seed = 9
        render("cache_seed")
        assert len(calls) == 2, "a new seed did not make new particles"
    finally:
        particles.native = original


def test_a_new_region_draws_in_every_style_and_the_preview_leaves_out_what_cannot_be_drawn():
    from livecanvas.blender import viewport
    from livecanvas.blender.snapshot import camera_matrices

    ortho_camera(4.0)
    bpy.context.scene.render.film_transparent = True
    make_active(circle_curve("Blob", 1.0))
    assert bpy.ops.livecanvas.mesh_from_region(density=100) == {"FINISHED"}
    obj = bpy.context.active_object
    (first,) = obj.livecanvas.particle_passes
    assert first.distribution == "BLUE_NOISE" and 1000 < first.count < 1500, first.count  # ~400 per unit area
    for style in ("DOTS", "SKETCHY", "BRUSH", "HALFTONE", "SAND", "STIPPLE", "MOSAIC", "PAINTERLY", "CONTOUR"):
        obj.livecanvas.style = style  # no reference: the object's colour
        assert render(f"new_{style}")[:, :, 3].sum() > 200, f"{style} draws nothing on a new region"
    # A second region a modifier breaks: the preview still shows the first, and says why.
    make_active(circle_curve("Other", 0.5, location=(1.5, 0, 0)))
    assert bpy.ops.livecanvas.mesh_from_region(density=100) == {"FINISHED"}
    broken = bpy.context.active_object
    broken.livecanvas.style = "DOTS"
    broken.modifiers.new("More", "SUBSURF")
    depsgraph = bpy.context.evaluated_depsgraph_get()
    camera = bpy.context.scene.camera.evaluated_get(depsgraph)
    view, projection = camera_matrices(depsgraph, camera, 200, 200)
    pixels, warnings = viewport.preview_frame(depsgraph, view, projection, 200, 200)
    assert pixels[:, :, 3].sum() > 200, "the other objects are still drawn"
    assert any("a modifier changes its vertex count" in w for w in warnings), warnings


def test_missing_image_warns_with_a_placeholder_or_fails_when_strict():
    ortho_camera(4.0)
    bpy.context.scene.render.film_transparent = True
    image = bpy.data.images.new("Gone", 4, 4)
    image.source = "FILE"
    image.filepath = os.path.join(harness.tmp_dir(), "nowhere.png")  # a file that is not there
    image.reload()
    dotted_bar(image=image)
    px = render("missing")
    covered = px[:, :, 3] > 0.05
    assert covered.sum() > 50
    straight = px[covered][:, :3] / px[covered][:, 3:4]
    assert np.allclose(straight, (1, 0, 1), atol=1e-5), "missing image not drawn in the placeholder colour"
    bpy.context.scene.livecanvas.strict_references = True
    blend = os.path.join(harness.tmp_dir(), "strict.blend")
    bpy.ops.wm.save_as_mainfile(filepath=blend)
    run = subprocess.run(harness.blender_command() + ["-b", blend, "-o", os.path.join(harness.tmp_dir(), "strict_#"),
                          "-F", "PNG", "-f", "1"], env=harness.farm_env(), capture_output=True, text=True)
    assert run.returncode == 1, run.returncode
    said = run.stdout + run.stderr
    assert "image 'Gone' has no pixels (is its file missing?); Strict References stops the render" in said, said[-2000:]
    assert "magenta" not in said, "a stopped render does not say it draws a placeholder"


def compositor_output(scene):
    """An emptied compositor node tree of the scene and the input socket that makes the
    render's picture: Blender 5.0 keeps the tree as a node group with an output socket, before
    it the scene's own tree had a Composite node."""
    if hasattr(scene, "compositing_node_group"):
        tree = bpy.data.node_groups.new("Compositor", "CompositorNodeTree")
        tree.interface.new_socket("Image", in_out="OUTPUT", socket_type="NodeSocketColor")
        scene.compositing_node_group = tree
        return tree, tree.nodes.new("NodeGroupOutput").inputs["Image"]
    scene.use_nodes = True
    tree = scene.node_tree
    tree.nodes.clear()
    return tree, tree.nodes.new("CompositorNodeComposite").inputs["Image"]


def through_compositor(pass_name, name):
    """Renders with the compositor sending one pass of the Render Layers node to the output."""
    scene = bpy.context.scene
    tree, output = compositor_output(scene)
    layers = tree.nodes.new("CompositorNodeRLayers")
    assert pass_name in layers.outputs, f"the Render Layers node has no '{pass_name}' output"
    tree.links.new(layers.outputs[pass_name], output)
    try:
        return render(name)
    finally:
        if hasattr(scene, "compositing_node_group"):
            scene.compositing_node_group = None
        else:
            scene.use_nodes = False


def test_coverage_and_object_index_passes_reach_the_compositor():
    ortho_camera(4.0)
    scene = bpy.context.scene
    scene.render.film_transparent = True
    view_layer = scene.view_layers[0]
    view_layer.livecanvas.use_pass_coverage = True
    view_layer.use_pass_object_index = True
    obj = dotted_bar()
    obj.pass_index = 7
    combined = render("combined")
    coverage = through_compositor("LC Coverage", "coverage")
    index = through_compositor("IndexOB", "index")
    assert combined[:, :, 3].sum() > 100
    assert np.abs(coverage[:, :, 0] - combined[:, :, 3]).max() < 1e-6, "coverage pass is not the strokes' alpha"
    half = combined[:, :, 3] >= 0.5
    assert np.all(index[half][:, 0] == 7.0) and np.all(index[~half][:, 0] == 0.0)
    # With paper behind, Combined is opaque but the coverage pass still holds the strokes alone.
    scene.render.film_transparent = False
    coverage_on_paper = through_compositor("LC Coverage", "coverage_paper")
    assert np.abs(coverage_on_paper[:, :, 0] - combined[:, :, 3]).max() < 1e-6


def test_mesh_style_draws_the_wireframe():
    ortho_camera(4.0)
    bpy.context.scene.render.film_transparent = True
    obj = dotted_bar()
    obj.livecanvas.style = "MESH"
    obj.livecanvas.line_width = 1.0
    px = render("wire")
    inside = px[60:140, 60:140, 3]
    assert 0.1 < inside.mean() < 0.9, f"wire coverage {inside.mean()} is not a wireframe"
    assert px[:40, :, 3].max() == 0.0  # nothing outside the bar


def test_viewport_preview_shows_what_the_render_shows():
    from livecanvas.blender import viewport
    from livecanvas.blender.snapshot import camera_matrices

    ortho_camera(4.0)
    scene = bpy.context.scene
    scene.livecanvas.samples = "2"
    dotted_bar()
    rendered = render("for_preview")
    depsgraph = bpy.context.evaluated_depsgraph_get()
    camera = scene.camera.evaluated_get(depsgraph)
    view, projection = camera_matrices(depsgraph, camera, 200, 200)
    preview = viewport.preview_pixels(depsgraph, view, projection, 200, 200)
    assert np.abs(preview - rendered).max() < 1e-6
    # A preview keeps freed memory as a render does, and the idle timer gives it back 10 s
    # after the last preview (not sooner).
    from livecanvas import native
    from livecanvas.blender import memory, render_state

    memory.release_kept_frames()
    viewport.preview_pixels(depsgraph, view, projection, 200, 200)
    assert native.module().freed_memory_state()["active"]
    memory._release_when_idle()
    assert native.module().freed_memory_state()["active"], "given back right after the preview"
    render_state._state["ended"] -= memory.RELEASE_AFTER_S
    memory._release_when_idle()
    assert not native.module().freed_memory_state()["active"]


def test_stipple_pass_follows_the_reference_darkness():
    ortho_camera(4.0)
    obj = dotted_bar(count=800, distribution="STIPPLE")
    ref = obj.livecanvas.references[0]
    ref.kind = "LINEAR"
    ref.color, ref.color_b = (1, 1, 1, 1), (0, 0, 0, 1)  # white on the left, black on the right
    ref.gradient_start, ref.gradient_end = (0.0, 0.5), (1.0, 0.5)
    from livecanvas import native
    from livecanvas.frame import particles
    from livecanvas.frame.references import ReferenceProblem

    snapshot = harness.frame_snapshot(200, 200)
    (item,) = [o for o in snapshot.objects if o.name == obj.name]
    (_, p), = particles.object_particles(item, snapshot.images, ReferenceProblem(False))
    xy = native.module().map_particles(item.rest.xy, item.rest.triangles, p)
    counts, _ = np.histogram(xy[:, 0], bins=5, range=(-1, 1))
    assert all(a < b for a, b in zip(counts, counts[1:])), f"stipple density does not rise with darkness: {counts}"


def frame_items(obj_name=None):
    return harness.draw_items(200, 200)


def test_tone_pass_is_denser_where_the_reference_is_darker():
    ortho_camera(4.0)
    obj = dotted_bar(count=6000, distribution="TONE")
    ref = obj.livecanvas.references[0]
    ref.kind = "LINEAR"
    ref.color, ref.color_b = (1, 1, 1, 1), (0, 0, 0, 1)  # white left, black right
    obj.livecanvas.particle_passes[0].coverage = 0.8
    (item,) = frame_items()
    centers = np.concatenate([call.centers for call in item.calls])
    counts, _ = np.histogram(centers[:, 0], bins=4, range=(50, 150))  # the bar spans x 50..150 px
    assert all(a < b for a, b in zip(counts, counts[1:])), f"TONE density does not follow darkness: {counts}"
    assert counts[0] < 0.35 * counts[-1]


def test_several_passes_are_all_drawn():
    ortho_camera(4.0)
    obj = dotted_bar(count=700, distribution="BLUE_NOISE")
    assert bpy.ops.livecanvas.particle_pass_add(distribution="BLUE_NOISE", count=300, seed=1) == {"FINISHED"}
    (item,) = frame_items()
    assert sum(len(call.radii) for call in item.calls) == 1000
    obj.livecanvas.particle_passes[0].enabled = False
    (item,) = frame_items()
    assert sum(len(call.radii) for call in item.calls) == 300


def test_remove_operators_take_an_index_and_keep_the_active_item():
    obj = dotted_bar(count=700)
    settings = obj.livecanvas
    for count in (100, 200):
        assert bpy.ops.livecanvas.particle_pass_add(distribution="UNIFORM", count=count, seed=1) == {"FINISHED"}
    assert [p.count for p in settings.particle_passes] == [700, 100, 200] and settings.active_pass == 2
    assert bpy.ops.livecanvas.particle_pass_remove(index=0) == {"FINISHED"}
    assert [p.count for p in settings.particle_passes] == [100, 200]
    assert settings.particle_passes[settings.active_pass].count == 200, "the active pass should stay active"
    try:
        bpy.ops.livecanvas.particle_pass_remove(index=5)
    except RuntimeError as error:
        assert "no particle pass 5" in str(error)
    else:
        raise AssertionError("removing a pass that does not exist should fail in words")
    assert len(settings.particle_passes) == 2

    image_uv = settings.references[0].uv_map
    assert image_uv in obj.data.uv_layers
    assert bpy.ops.livecanvas.reference_add(kind="COLOR") == {"FINISHED"}
    assert bpy.ops.livecanvas.reference_remove(index=0) == {"FINISHED"}
    assert [r.kind for r in settings.references] == ["COLOR"]
    assert image_uv not in obj.data.uv_layers, "the removed reference's own UV map goes with it"
    assert settings.active_reference == 0


def test_project_from_current_pose_places_the_reference_on_the_deformed_mesh():
    ortho_camera(4.0)
    obj = dotted_bar(handles=True)
    right = obj.livecanvas.handles[1].object
    right.location.y += 0.5
    bpy.context.view_layer.update()
    bpy.context.view_layer.update()
    make_active(obj)
    assert bpy.ops.livecanvas.reference_project(source="CURRENT") == {"FINISHED"}
    now = harness.positions(obj)[:, :2]
    layer = obj.data.uv_layers[obj.livecanvas.references[0].uv_map]
    uv = np.empty(len(obj.data.loops) * 2, np.float32)
    layer.data.foreach_get("uv", uv)
    loops = np.empty(len(obj.data.loops), np.int32)
    obj.data.loops.foreach_get("vertex_index", loops)
    expected = (now - now.min(axis=0)) / (now.max(axis=0) - now.min(axis=0))  # STRETCH onto the bounds
    assert np.allclose(uv.reshape(-1, 2), expected[loops], atol=1e-5)


harness.run(globals())

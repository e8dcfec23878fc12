"""Shared by the bad-input sweep's Blender-side scripts (blender_tests/test_bad_input_sweep.py
runs them, each case in its own Blender process): the base shot, a fingerprint of the scene to
prove a refusing operator changed nothing, and the checks that one frame renders or refuses
cleanly in F12 and in the viewport."""
import hashlib
import json
import os
import sys

import bpy
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
import harness  # noqa: E402

# Every style, one region each, so that a setting is exercised by every style that reads it.
STYLES = ("FACES", "DOTS", "MESH", "SKETCHY", "BRUSH", "MOSAIC", "HALFTONE", "SAND", "PAINTERLY", "STIPPLE",
          "CONTOUR")
SIZE = (48, 36)


def build_base_scene():
    """Eleven small disc regions in a row (one per style), each with two ARAP handles, a particle
    pass and an image reference, under an orthographic camera; paper grain on."""
    harness.ortho_camera(12.0, size=SIZE)
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, 5
    scene.livecanvas.paper_texture = "GRAIN"
    image = bpy.data.images.new("Ref", 8, 8)
    px = np.random.default_rng(1).random((8, 8, 4)).astype(np.float32)
    px[:, :, 3] = 1.0
    image.pixels.foreach_set(px.ravel())
    image.pack()
    for number, style in enumerate(STYLES):
        src = harness.circle_curve(f"{style}_src", 0.5, splines=[(0, 0, 0.5, 24)])
        harness.make_active(src)
        assert bpy.ops.livecanvas.mesh_from_region(method="BUDGET", vertex_budget=60, seed=number) == {"FINISHED"}
        obj = bpy.context.active_object
        obj.name = style.title()
        obj.location = (-5.5 + number * 1.1, 0.0, 0.0)
        src.hide_render = True
        lc = obj.livecanvas
        lc.style = style
        lc.particle_passes.clear()
        assert bpy.ops.livecanvas.particle_pass_add(count=150, seed=number) == {"FINISHED"}
        assert bpy.ops.livecanvas.reference_add(kind="IMAGE", image="Ref") == {"FINISHED"}
        harness.add_handle(obj, lambda p: p[:, 0] < -0.3)
        harness.add_handle(obj, lambda p: p[:, 0] > 0.3)
        lc.handles[1].object.location.x += 0.1
    return scene


def enable_addon():
    import addon_utils

    addon_utils.enable("livecanvas", default_set=True, handle_error=harness._raise)


def regions():
    return [o for o in bpy.context.scene.objects if o.type == "MESH" and o.livecanvas.is_region]


def _rna_values(struct, depth=0):
    """Every RNA value of a struct as plain data, ID pointers by name (for the fingerprint)."""
    out = {}
    for prop in struct.bl_rna.properties:
        name = prop.identifier
        if name in ("rna_type",):
            continue
        value = getattr(struct, name)
        if prop.type == "POINTER":
            if isinstance(value, bpy.types.ID) or value is None:
                out[name] = getattr(value, "name", None)
            elif depth < 4:
                out[name] = _rna_values(value, depth + 1)
        elif prop.type == "COLLECTION":
            if depth < 4:
                out[name] = [_rna_values(item, depth + 1) for item in value]
        elif getattr(prop, "is_array", False) or (prop.type in ("FLOAT", "INT", "BOOLEAN") and prop.array_length):
            out[name] = [float(v) for v in np.array(value, dtype=np.float64).ravel()]
        elif prop.type == "ENUM" and prop.is_enum_flag:
            out[name] = sorted(value)
        else:
            out[name] = value
    return out


def fingerprint():
    """A digest of everything an operator could change: objects and their transforms, mesh data,
    vertex groups, modifiers, images, and every LiveCanvas setting."""
    bpy.context.view_layer.update()  # transforms set since the last update are not in matrix_world yet
    digest = hashlib.sha256()
    for obj in sorted(bpy.data.objects, key=lambda o: o.name):
        digest.update(obj.name.encode())
        digest.update(np.array(obj.matrix_world, dtype=np.float64).tobytes())
        digest.update(repr([(g.name, g.index) for g in obj.vertex_groups]).encode())
        digest.update(repr([m.type for m in obj.modifiers]).encode())
        digest.update(repr(obj.parent.name if obj.parent else None).encode())
        if obj.type == "MESH":
            mesh = obj.data
            co = np.empty(len(mesh.vertices) * 3)
            mesh.vertices.foreach_get("co", co)
            digest.update(co.tobytes())
            digest.update(repr((len(mesh.polygons), len(mesh.edges))).encode())
        digest.update(json.dumps(_rna_values(obj.livecanvas), sort_keys=True, default=str).encode())
        for curve in harness.animated_fcurves(obj):
            keys = np.empty(len(curve.keyframe_points) * 2)
            curve.keyframe_points.foreach_get("co", keys)
            digest.update(repr((curve.data_path, curve.array_index)).encode() + keys.tobytes())
    for scene in bpy.data.scenes:
        digest.update(json.dumps(_rna_values(scene.livecanvas), sort_keys=True, default=str).encode())
        digest.update(repr((scene.frame_start, scene.frame_end, scene.frame_current)).encode())
    for collection in (bpy.data.images, bpy.data.meshes, bpy.data.curves, bpy.data.actions, bpy.data.texts):
        digest.update(repr(sorted(item.name for item in collection)).encode())
    return digest.hexdigest()


def render_outcome(path):
    """F12 of the current frame at SIZE into path: ("ok", None) with finite pixels, or
    ("refused", message) when the render stopped with a message (LiveCanvas's, or Blender's own:
    "no camera"); an internal error, a saved frame after a refusal or NaN pixels are ("FAIL", why)."""
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y = SIZE
    scene.render.image_settings.file_format = "OPEN_EXR"
    scene.render.filepath = path
    if os.path.exists(path):
        os.remove(path)
    try:
        bpy.ops.render.render(write_still=True)
    except RuntimeError as error:
        message = str(error).strip()
        if "internal error" in message or "Traceback" in message:
            return "FAIL", message
        if os.path.exists(path):
            return "FAIL", f"refused ({message}) but a frame was saved"
        return "refused", message
    if not os.path.exists(path):
        return "FAIL", "no error, but no frame was saved"
    image = bpy.data.images.load(path)
    px = np.empty(image.size[0] * image.size[1] * 4, np.float32)
    image.pixels.foreach_get(px)
    bpy.data.images.remove(image)
    if not np.isfinite(px).all():
        return "FAIL", "the frame has non-finite pixels"
    return "ok", None


def viewport_outcome():
    """The rendered viewport's preview of the current frame: ("ok", warnings) or ("FAIL", why):
    the viewport never stops on a region, it leaves it out and says why."""
    from livecanvas.blender import viewport
    from livecanvas.blender.snapshot import camera_matrices
    from livecanvas.core.errors import LiveCanvasError

    depsgraph = bpy.context.evaluated_depsgraph_get()
    scene = bpy.context.scene
    try:
        view, projection = camera_matrices(depsgraph, scene.camera.evaluated_get(depsgraph), *SIZE)
        pixels, warnings = viewport.preview_frame(depsgraph, view, projection, *SIZE)
    except LiveCanvasError as error:
        return "ok", [f"preview refused: {error}"]
    except Exception as error:  # noqa: BLE001 - the sweep reports any exception as a failure
        return "FAIL", f"{type(error).__name__}: {error}"
    if not np.isfinite(pixels).all():
        return "FAIL", "the preview has non-finite pixels"
    return "ok", list(warnings)


def frame_outcome(path):
    """Both paths at the current frame, after a frame change (the live handlers run)."""
    scene = bpy.context.scene
    scene.frame_set(scene.frame_current)
    render, message = render_outcome(path)
    viewport, detail = viewport_outcome()
    result = {"render": render, "message": message, "viewport": viewport}
    if viewport == "FAIL":
        result["viewport_problem"] = detail
    return result


def write(out, result):
    with open(out, "w") as f:
        json.dump(result, f, indent=1, default=repr)


def argv():
    return sys.argv[sys.argv.index("--") + 1:]

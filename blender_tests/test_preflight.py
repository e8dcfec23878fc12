"""The preflight (scripts/preflight.py and the Preflight operator) on a good and on a broken shot,
and the build that made a frame written into the frame's file."""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402
import numpy as np  # noqa: E402
import harness  # noqa: E402
from harness import circle_curve, make_active, ortho_camera  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PREFLIGHT = os.path.join(ROOT, "scripts", "preflight.py")


def region(name, x, style="BRUSH"):
    src = circle_curve(name + "_src", 0.5, splines=[(0, 0, 0.5, 48)])
    make_active(src)
    assert bpy.ops.livecanvas.mesh_from_region(density=40) == {"FINISHED"}
    obj = bpy.context.active_object
    obj.name = name
    obj.location.x = x
    obj.livecanvas.style = style
    src.hide_render = True
    return obj


def good_shot(directory):
    ortho_camera(4.0, size=(160, 120))
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, 9
    ball = region("Ball", -1.0)
    image = bpy.data.images.new("Ref", 8, 8)
    image.filepath_raw = os.path.join(directory, "ref.png")
    image.file_format = "PNG"
    image.save()
    make_active(ball)
    assert bpy.ops.livecanvas.reference_add(kind="IMAGE", image="Ref") == {"FINISHED"}
    region("Leaf", 1.0, style="DOTS")
    path = os.path.join(directory, "good.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    return path


def preflight(blend):
    out = os.path.join(os.path.dirname(blend), os.path.basename(blend) + ".json")
    proc = subprocess.run(harness.blender_command() + ["-b", blend, "--python", PREFLIGHT, "--", "--out", out],
                          env=harness.farm_env(), capture_output=True, text=True)
    assert os.path.exists(out), proc.stdout[-3000:] + proc.stderr[-2000:]
    with open(out) as f:
        return proc.returncode, json.load(f), proc.stdout


def test_saving_records_the_addon_version_in_every_scene():
    from livecanvas import provenance

    extra = bpy.data.scenes.new("Second")
    assert bpy.context.scene.livecanvas.saved_with == ""
    bpy.ops.wm.save_as_mainfile(filepath=os.path.join(harness.tmp_dir(), "a.blend"))
    assert bpy.context.scene.livecanvas.saved_with == provenance.addon_version() != ""
    assert extra.livecanvas.saved_with == provenance.addon_version()


def test_preflight_of_a_good_shot_passes_and_names_the_build():
    from livecanvas import provenance

    code, found, stdout = preflight(good_shot(harness.tmp_dir()))
    assert code == 0, found
    assert found["ok"] and found["problems"] == [], found
    assert found["addon"] == found["saved_with"] == provenance.addon_version()
    assert found["native"].endswith("build " + provenance.native_build_id())
    assert found["frames"] == [1, 5, 9]
    assert [r["name"] for r in found["regions"]] == ["Ball", "Leaf"]
    assert all(r["ok"] and r["frames"] == [1, 5, 9] for r in found["regions"]), found["regions"]
    assert [(i["image"], i["problem"]) for i in found["images"]] == [("Ref", None)]
    assert '"ok": true' in stdout  # the JSON is printed too


def test_preflight_of_a_broken_shot_fails_listing_every_problem():
    directory = harness.tmp_dir()
    good_shot(directory)
    scene = bpy.context.scene
    os.remove(os.path.join(directory, "ref.png"))
    bad = region("Broken", 0.0)
    co = np.empty(len(bad.data.vertices) * 3, np.float32)
    bad.data.vertices.foreach_get("co", co)
    co[7] = np.inf
    bad.data.vertices.foreach_set("co", co)
    from livecanvas.blender import saved_version

    # As if another version had saved it: no handler overwrites the value this once.
    bpy.app.handlers.save_pre.remove(saved_version._on_save)
    try:
        scene.livecanvas.saved_with = "0.0.1"
        blend = os.path.join(directory, "broken.blend")
        bpy.ops.wm.save_as_mainfile(filepath=blend)
    finally:
        bpy.app.handlers.save_pre.append(saved_version._on_save)
    code, found, _ = preflight(blend)
    assert code == 1 and not found["ok"], found
    problems = "\n".join(found["problems"])
    assert "saved with LiveCanvas 0.0.1, but this Blender runs LiveCanvas" in problems, problems
    assert "image 'Ref' file not found" in problems and "ref.png" in problems, problems
    assert "frames 1, 5, 9: object 'Broken': vertex" in problems, problems
    by_name = {r["name"]: r for r in found["regions"]}
    assert not by_name["Broken"]["ok"] and by_name["Leaf"]["ok"], by_name
    assert "Traceback" not in json.dumps(found)


def test_preflight_says_when_a_region_was_saved_in_edit_mode():
    directory = harness.tmp_dir()
    good_shot(directory)
    make_active(bpy.data.objects["Leaf"])
    bpy.ops.object.mode_set(mode="EDIT")
    blend = os.path.join(directory, "edit.blend")
    bpy.ops.wm.save_as_mainfile(filepath=blend)
    bpy.ops.object.mode_set(mode="OBJECT")
    code, found, _ = preflight(blend)
    assert code == 1
    assert any("'Leaf' is in Edit Mode" in p for p in found["problems"]), found["problems"]


def test_preflight_operator_reports_in_the_ui():
    directory = harness.tmp_dir()
    good_shot(directory)
    bpy.context.scene.frame_set(3)
    assert bpy.ops.livecanvas.preflight(percentage=50) == {"FINISHED"}
    os.remove(os.path.join(directory, "ref.png"))
    message = harness.expect_error("Preflight: object 'Ball' reference", bpy.ops.livecanvas.preflight)
    assert "file not found" in message, message
    assert bpy.context.scene.frame_current == 3, "the preflight must leave the current frame as it was"


def _exr_header(path):
    """The string attributes of an OpenEXR file's header."""
    data = open(path, "rb").read()
    assert data[:4] == b"\x76\x2f\x31\x01", "not an OpenEXR file"
    fields, at = {}, 8
    while data[at] != 0:
        name_end = data.index(b"\0", at)
        type_end = data.index(b"\0", name_end + 1)
        size = int.from_bytes(data[type_end + 1:type_end + 5], "little")
        value = data[type_end + 5:type_end + 5 + size]
        if data[name_end + 1:type_end] == b"string":
            fields[data[at:name_end].decode()] = value.decode()
        at = type_end + 5 + size
    return fields


def _png_text(path):
    """The tEXt chunks of a PNG file."""
    data, fields, at = open(path, "rb").read(), {}, 8
    while at < len(data):
        size = int.from_bytes(data[at:at + 4], "big")
        kind, body = data[at + 4:at + 8], data[at + 8:at + 8 + size]
        if kind == b"tEXt":
            key, _, value = body.partition(b"\0")
            fields[key.decode("latin-1")] = value.decode("latin-1")
        at += 12 + size
    return fields


def test_every_rendered_frame_names_the_build_that_made_it():
    from livecanvas import provenance

    ortho_camera(4.0, size=(40, 30))
    region("Ball", 0.0)
    render = bpy.context.scene.render
    render.use_stamp_date = render.use_stamp_time = render.use_stamp_frame = False  # a user's own choices
    directory = harness.tmp_dir()
    expected = {"LiveCanvas Version": provenance.addon_version(),
                "LiveCanvas Native": f"{provenance.native_build_id()}"}
    for file_format, read in (("PNG", _png_text), ("OPEN_EXR", _exr_header), ("OPEN_EXR_MULTILAYER", _exr_header)):
        try:
            render.image_settings.file_format = file_format
        except TypeError:  # Blender 5.0 made multilayer a media type, not a file format
            continue
        render.filepath = os.path.join(directory, file_format.lower())
        bpy.ops.render.render(write_still=True)
        path = render.filepath + (".png" if file_format == "PNG" else ".exr")
        fields = read(path)
        assert fields.get("LiveCanvas Version") == expected["LiveCanvas Version"], (file_format, fields)
        assert fields.get("LiveCanvas Native", "").endswith("build " + expected["LiveCanvas Native"]), fields


harness.run(globals())

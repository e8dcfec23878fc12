"""The preflight a pipeline runs before it submits a shot to a farm: does the add-on and its
native library load, was the file saved by this version, does every image the shot uses
resolve, and can every region be deformed and drawn at the first, a middle and the last frame.

`report(context)` returns the findings as plain data (printed as JSON by scripts/preflight.py
and by the Preflight operator); `ok` is False when any problem was found. Warnings (a file saved
before versions were recorded, triangles turned inside out) do not fail it.
"""
import dataclasses
import json
import os

import bpy

from .. import native, provenance
from ..core.errors import LiveCanvasError
from ..frame import render as frame_render
from .render import render_snapshot


def report(context, percentage=100):
    """The preflight of context.scene; percentage scales the frames drawn (100: the render's
    own size, as the farm will draw them)."""
    scene = context.scene
    found = {"ok": True, "file": bpy.data.filepath, "scene": scene.name, "blender": bpy.app.version_string,
             "addon": provenance.addon_version(), "saved_with": scene.livecanvas.saved_with,
             "native": None, "frames": [], "images": [], "regions": [], "problems": [], "warnings": []}

    def problem(text):
        found["ok"] = False
        found["problems"].append(text)

    reason = native.problem()
    if reason is not None:
        problem(reason)
        return found
    found["native"] = f"{native.module().__version__} build {provenance.native_build_id()}"
    _check_version(found, problem)
    if scene.render.engine != "LIVECANVAS":
        found["warnings"].append(f"scene '{scene.name}' renders with {scene.render.engine}, not LiveCanvas")
    for entry in _image_checks(scene):
        found["images"].append(entry)
        if entry["problem"]:
            problem(entry["problem"])
    frames = _frames(scene, problem)
    found["frames"] = frames
    regions, per_frame = {}, {}  # per_frame: message -> the frames it came at
    kept_frame = scene.frame_current
    try:
        for frame in frames:
            _check_frame(context, frame, percentage, regions, found,
                         lambda text, frame=frame: per_frame.setdefault(text, []).append(frame))
    finally:
        scene.frame_set(kept_frame)
    for text, at in per_frame.items():
        problem(f"frame{'s' if len(at) > 1 else ''} {', '.join(map(str, at))}: {text}")
    found["regions"] = [{"name": name, **entry} for name, entry in sorted(regions.items())]
    return found


def _check_version(found, problem):
    saved, running = found["saved_with"], found["addon"]
    if not saved:
        found["warnings"].append("the file records no LiveCanvas version (it was last saved without the add-on, "
                                 "or by a version before 0.1.0); save it once with the add-on enabled")
    elif saved != running:
        problem(f"the file was saved with LiveCanvas {saved}, but this Blender runs LiveCanvas {running}: "
                "install the same version on every machine")


def _frames(scene, problem):
    start, end = scene.frame_start, scene.frame_end
    if end < start:
        problem(f"scene '{scene.name}' has a reversed frame range ({start} to {end})")
        return [start]
    return sorted({start, (start + end) // 2, end})


def _image_checks(scene):
    pointers = []
    settings = scene.livecanvas
    if settings.paper_texture == "IMAGE":
        pointers.append((f"scene '{scene.name}' paper", settings.paper_image, "paper_image"))
    for obj in scene.objects:
        if obj.type != "MESH" or not obj.livecanvas.is_region:
            continue
        lc = obj.livecanvas
        for reference in lc.references:
            if reference.kind == "IMAGE":
                pointers.append((f"object '{obj.name}' reference '{reference.name or reference.uv_map}'",
                                 reference.image, "image"))
        if lc.stroke.brush == "IMAGE":
            pointers.append((f"object '{obj.name}' brush", lc.stroke.brush_image, "brush_image"))
    return [_image_check(where, image) for where, image, _ in pointers]


def _image_check(where, image):
    entry = {"used_by": where, "image": image.name if image else None, "path": None, "problem": None}
    if image is None:
        entry["problem"] = f"{where} has no image chosen"
        return entry
    if image.packed_file is not None or image.source in ("GENERATED", "VIEWER"):
        entry["path"] = "packed" if image.packed_file is not None else image.source.lower()
        return entry
    path = bpy.path.abspath(image.filepath, library=image.library)
    entry["path"] = path
    if image.source in ("SEQUENCE", "MOVIE", "TILED"):
        return entry  # the frame draws check these: their file name depends on the frame
    if not os.path.isfile(path):
        entry["problem"] = f"{where}: image '{image.name}' file not found: {path}"
        return entry
    width, height = image.size
    if width * height == 0:
        try:
            len(image.pixels)  # makes Blender read the file
        except RuntimeError:
            pass
        width, height = image.size
    if width * height == 0 or not image.has_data:
        entry["problem"] = f"{where}: image '{image.name}' cannot be read from {path}"
    return entry


def _check_frame(context, frame, percentage, regions, found, problem):
    scene = context.scene
    scene.frame_set(frame)
    depsgraph = context.evaluated_depsgraph_get()
    try:
        snapshot = render_snapshot(depsgraph, strict_references=True, skip_failed=True, percentage=percentage)
    except LiveCanvasError as error:
        problem(str(error))
        return
    for message in snapshot.left_out:
        problem(message)
        name = message.split("'")[1] if message.startswith("object '") else None
        if name:
            regions.setdefault(name, {"ok": True, "frames": []})["ok"] = False
    for obj in snapshot.objects:
        entry = regions.setdefault(obj.name, {"ok": True, "frames": []})
        alone = dataclasses.replace(snapshot, objects=[obj], left_out=[])
        try:
            drawn = frame_render.render_layers(alone)
        except LiveCanvasError as error:
            entry["ok"] = False
            problem(str(error))
            continue
        entry["frames"].append(frame)
        for message in drawn.warnings:
            if message not in found["warnings"]:
                found["warnings"].append(message)
    if all(entry["ok"] for entry in regions.values()) and len(snapshot.objects) > 1:
        try:  # and all together: the composition (Hide Behind, order) of the whole frame
            frame_render.render_layers(snapshot)
        except LiveCanvasError as error:
            problem(str(error))


def as_json(found):
    return json.dumps(found, indent=2, sort_keys=False)

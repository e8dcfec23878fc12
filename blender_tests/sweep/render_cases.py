"""The scene conditions of the bad-input sweep that a render meets on a farm: each case changes
the base shot (common.build_base_scene), is saved, and rendered by `blender -b case.blend -o …
-f 1` in a process of its own.

expect: "renders"          exit status 0 and the frame written;
        "refuses: <words>" exit status 1, a LiveCanvas message containing the words, no frame;
        "either"           one of the two: a condition where both are reasonable.
Never: a crash, a hang, a traceback, an internal error, a frame saved by a failed render."""
import glob
import os
from dataclasses import dataclass, field

import bpy
import numpy as np


@dataclass
class Case:
    name: str
    condition: str
    expect: str
    setup: object = None
    extra: list = field(default_factory=list)   # arguments after -o, before the render
    frames: list = field(default_factory=lambda: ["-f", "1"])
    environment: dict = field(default_factory=dict)
    output: str = "frame_#"

    def arguments(self, folder):
        return ["-o", os.path.join(folder, self.output), "-F", "PNG"] + self.extra + self.frames


def _region(name="Brush"):
    return bpy.data.objects[name]


def _all_regions():
    return [o for o in bpy.data.objects if o.type == "MESH" and o.livecanvas.is_region]


def _delete_handle_objects():
    for handle in _region().livecanvas.handles:
        bpy.data.objects.remove(handle.object)


def _rename_group():
    obj = _region()
    obj.vertex_groups[obj.livecanvas.handles[0].vertex_group].name = "renamed"


def _delete_group():
    obj = _region()
    obj.vertex_groups.remove(obj.vertex_groups[obj.livecanvas.handles[0].vertex_group])


def _modifier(kind):
    def setup():
        for obj in _all_regions():
            modifier = obj.modifiers.new(kind.title(), kind)
            if kind == "DECIMATE":
                modifier.ratio = 0.3
    return setup


def _mesh_points(fn):
    """Replaces every region's rest mesh vertices (and its shape keys) by fn((N, 3) positions)."""
    def setup():
        for obj in _all_regions():
            mesh = obj.data
            co = np.empty(len(mesh.vertices) * 3)
            mesh.vertices.foreach_get("co", co)
            new = np.asarray(fn(co.reshape(-1, 3)), np.float64).ravel()
            mesh.vertices.foreach_set("co", new)
            if mesh.shape_keys:
                for key in mesh.shape_keys.key_blocks:
                    key.data.foreach_set("co", new)
            mesh.update()
    return setup


def _empty_meshes():
    for obj in _all_regions():
        obj.shape_key_clear()
        obj.data.clear_geometry()


def _non_manifold():
    """Every region's mesh with a duplicated face and a bow-tie vertex (edges of three faces)."""
    import bmesh

    for obj in _all_regions():
        obj.shape_key_clear()
        obj.livecanvas.deformer = "NONE"
        bm = bmesh.new()
        bm.from_mesh(obj.data)
        bm.verts.ensure_lookup_table()
        bm.faces.ensure_lookup_table()
        face = bm.faces[0]
        extra = bm.verts.new((5.0, 5.0, 0.0))
        bm.faces.new([face.verts[0], face.verts[1], extra])
        bm.faces.new([face.verts[0], extra, bm.verts.new((5.0, -5.0, 0.0))])
        bm.to_mesh(obj.data)
        bm.free()


def _reference_file(kind):
    def setup():
        folder = os.path.dirname(bpy.data.filepath)
        image = bpy.data.images["Ref"]
        if kind == "missing":
            image.unpack(method="REMOVE") if image.packed_file else None
            image.source = "FILE"
            image.filepath = "//not_there.png"
        elif kind == "corrupt":
            path = os.path.join(folder, "corrupt.png")
            with open(path, "wb") as f:
                f.write(b"\x89PNG\r\n\x1a\n" + b"\x00" * 64)
            image.source = "FILE"
            image.filepath = path
            image.packed_file and image.unpack(method="REMOVE")
        else:
            width, height, depth = {"16bit": (24, 16, "16"), "1x1": (1, 1, "8"), "wide": (10000, 2, "8")}[kind]
            new = bpy.data.images.new(kind, width, height, alpha=True, float_buffer=depth == "16")
            px = np.random.default_rng(3).random((height, width, 4)).astype(np.float32)
            px[:, :, 3] = 1
            new.pixels.foreach_set(px.ravel())
            settings = bpy.context.scene.render.image_settings
            settings.file_format, settings.color_depth = "PNG", depth
            path = os.path.join(folder, f"ref_{kind}.png")
            new.save_render(path)
            loaded = bpy.data.images.load(path)
            for obj in _all_regions():
                for reference in obj.livecanvas.references:
                    reference.image = loaded
    return setup


def _strict_missing():
    _reference_file("missing")()
    bpy.context.scene.livecanvas.strict_references = True


def _camera(kind):
    def setup():
        camera = bpy.context.scene.camera
        if kind == "inside":
            camera.data.type = "PERSP"
            camera.location = (0.0, 0.0, 0.0)
        elif kind == "behind":
            camera.location = (0.0, 0.0, -10.0)
        elif kind == "closeup":
            camera.data.type = "PERSP"
            camera.location = (_region().location.x, 0.0, 0.05)
    return setup


def _resolution(width, height):
    def setup():
        render = bpy.context.scene.render
        render.resolution_x, render.resolution_y, render.resolution_percentage = width, height, 100
    return setup


def _linked_region():
    """The base's regions moved into a library file and linked back (not appended)."""
    folder = os.path.dirname(bpy.data.filepath)
    library = os.path.join(folder, "library.blend")
    bpy.ops.wm.save_as_mainfile(filepath=library, copy=True)
    for obj in list(bpy.data.objects):
        if obj.type != "CAMERA":
            bpy.data.objects.remove(obj)
    with bpy.data.libraries.load(library, link=True) as (source, target):
        target.objects = [name for name in source.objects if name not in ("Camera",)]
    for obj in target.objects:
        bpy.context.scene.collection.objects.link(obj)


def _edit_mode():
    obj = _region()
    for other in bpy.context.view_layer.objects:
        other.select_set(False)
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj
    bpy.ops.object.mode_set(mode="EDIT")


def _unicode_names():
    obj = _region()
    obj.name = "Ünïcødé 鳥"
    obj.livecanvas.handles[0].object.name = "Hände ✋"
    bpy.data.images["Ref"].name = "Référence 参照"


def _nan_handle():
    handle = _region().livecanvas.handles[1].object
    handle.location.x = float("nan")
    handle.keyframe_insert("location", frame=1)


def _zero_scale(which):
    def setup():
        target = _region() if which == "region" else _region().livecanvas.handles[1].object
        target.scale = (0.0, 0.0, 0.0)
    return setup


def _huge_particles():
    _region().livecanvas.particle_passes[0].count = 50000000


def _paper_missing():
    scene = bpy.context.scene
    scene.livecanvas.paper_texture = "IMAGE"
    image = bpy.data.images.new("Paper", 4, 4)
    image.source = "FILE"
    image.filepath = "//no_paper.png"
    scene.livecanvas.paper_image = image


CASES = [
    Case("base", "the base shot, unchanged", "renders"),
    Case("handle_objects_deleted", "a region's handle objects deleted", "either", _delete_handle_objects),
    Case("vertex_group_renamed", "a handle's vertex group renamed", "either", _rename_group),
    Case("vertex_group_deleted", "a handle's vertex group deleted", "either", _delete_group),
    Case("subdivision_modifier", "a Subdivision modifier on every region (changes the vertex count)",
         "refuses: vertex count", _modifier("SUBSURF")),
    Case("decimate_modifier", "a Decimate modifier on every region", "refuses: vertex count", _modifier("DECIMATE")),
    Case("empty_meshes", "every region's mesh emptied (no vertices)", "either", _empty_meshes),
    Case("zero_area_meshes", "every region's vertices moved onto one point", "either",
         _mesh_points(lambda p: np.zeros_like(p))),
    Case("nan_vertex", "a NaN vertex in every region", "refuses: vertex",
         _mesh_points(lambda p: np.where(np.arange(len(p))[:, None] == 3, np.nan, p))),
    Case("huge_coordinates", "every region's vertices scaled by 1e20", "either", _mesh_points(lambda p: p * 1e20)),
    Case("non_manifold", "a bow-tie vertex and an edge of three faces in every region", "either", _non_manifold),
    Case("reference_missing", "the reference image's file is missing", "renders", _reference_file("missing")),
    Case("reference_missing_strict", "the reference file missing, Strict References on", "refuses: Strict References",
         _strict_missing),
    Case("reference_corrupt", "the reference image's file is corrupt", "renders", _reference_file("corrupt")),
    Case("reference_16bit", "a 16-bit PNG reference", "renders", _reference_file("16bit")),
    Case("reference_1x1", "a 1 x 1 reference", "renders", _reference_file("1x1")),
    Case("reference_10000_wide", "a 10000 x 2 reference", "renders", _reference_file("wide")),
    Case("paper_missing", "the paper image's file is missing", "renders", _paper_missing),
    Case("camera_inside", "a perspective camera inside the drawing's plane", "either", _camera("inside")),
    Case("camera_behind", "the camera behind the drawing, looking away", "renders", _camera("behind")),
    Case("camera_closeup", "a perspective camera 0.05 units from a region", "renders", _camera("closeup")),
    Case("resolution_1x1", "a 1 x 1 render", "renders", _resolution(1, 1)),
    Case("resolution_16k", "a 16384 x 16384 render with LIVECANVAS_MEMORY_LIMIT_GB=4", "refuses: memory",
         _resolution(16384, 16384), environment={"LIVECANVAS_MEMORY_LIMIT_GB": "4"}),
    Case("reversed_range", "-s 5 -e 1 -a (a reversed frame range)", "either", frames=["-s", "5", "-e", "1", "-a"]),
    Case("linked_library", "the regions linked from a library file", "renders", _linked_region),
    Case("edit_mode", "a region left in Edit Mode when saved", "refuses: Edit Mode", _edit_mode),
    Case("unicode_names", "non-ASCII object, handle, image and output names", "renders", _unicode_names,
         output="фрейм_鳥_#"),
    Case("nan_handle", "a handle keyed at NaN", "refuses: not finite", _nan_handle),
    Case("region_zero_scale", "a region scaled to zero", "renders", _zero_scale("region")),
    Case("handle_zero_scale", "a handle scaled to zero", "either", _zero_scale("handle")),
    Case("particles_50_million", "a particle pass of 50,000,000", "refuses: memory", _huge_particles),
    Case("one_thread", "-t 1", "renders", extra=["-t", "1"]),
]

BY_NAME = {case.name: case for case in CASES}
assert len(BY_NAME) == len(CASES), "case names must be unique"


def frames_written(folder):
    return sorted(os.path.basename(p) for p in glob.glob(os.path.join(folder, "*.png")))


def problems(case, code, output, folder):
    """(problems, outcome words) of one render case, seen from the test."""
    if code is None:
        return [f"{case.name}: {output}"], "setup failed"
    frames = [f for f in frames_written(folder) if not f.startswith(("ref_", "corrupt"))]
    errors = [line.strip() for line in output.splitlines() if line.startswith("Error:")]
    warnings = [line.strip() for line in output.splitlines()
                if "LiveCanvas:" in line and "frame memory:" not in line
                and not line.startswith(("Error:", "Fra:"))]  # Fra: is the render's progress line
    message = (errors or warnings or [""])[0]
    if code == "timeout" or not isinstance(code, int) or code < 0:
        return [f"{case.name}: the render process crashed or hung ({code}): {output[-1500:]}"], f"crashed ({code})"
    if "Traceback" in output:
        return [f"{case.name}: a traceback was printed: {output[output.index('Traceback'):][:1500]}"], "traceback"
    if "internal error" in output:
        return [f"{case.name}: an internal error: {message}"], "internal error"
    found = []
    if code == 0:
        outcome = f"renders ({len(frames)} frames)" + (f"; warns: {message}" if message else "")
        if case.expect.startswith("refuses"):
            found.append(f"{case.name}: expected a refusal, it rendered")
        if not frames and case.name != "reversed_range":
            found.append(f"{case.name}: exit status 0 but no frame was written")
    else:
        outcome = f"refuses: {message}" if message else f"exit status {code}"
        if case.expect == "renders":
            found.append(f"{case.name}: expected a frame, got status {code}: {message or output[-800:]}")
        if not errors:
            found.append(f"{case.name}: status {code} without an error message: {output[-800:]}")
        if frames:
            found.append(f"{case.name}: the render failed but wrote {frames}")
        words = case.expect.split(":", 1)[1].strip() if case.expect.startswith("refuses:") else ""
        if words and words not in message:
            found.append(f"{case.name}: the message {message!r} does not say {words!r}")
    return found, outcome

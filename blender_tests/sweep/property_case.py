"""One property of the bad-input sweep, in its own Blender process:

    blender -b --factory-startup --python property_case.py -- BASE.blend PATH OUT.json

PATH names a LiveCanvas property as docs/scripting.md does ("Object.livecanvas.stroke.size",
"Object.livecanvas.handles[0].vertex_group", "Scene.livecanvas.paper_scale"). Each bad value
of its type is set on every region (or the scene) of a fresh copy of the base shot; what Blender
did with it (rejected, clamped, stored) and how F12 and the viewport then draw the frame go to
OUT.json."""
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bpy  # noqa: E402
import common  # noqa: E402

FLOATS = (math.nan, math.inf, -math.inf, -1e30, -1.0, 0.0, 1e-30, 1e30)
INTS = (-2 ** 31, -1, 0, 1, 2 ** 31 - 1)
STRINGS = ("", "Ünïcødé ✓ 鳥", "x" * 10000, "nonexistent")


def owners(path):
    """The structs holding the property, and its name: every region's for Object paths."""
    head, rest = path.split(".livecanvas.", 1)
    roots = {"Object": [o.livecanvas for o in common.regions()],
             "Scene": [bpy.context.scene.livecanvas],
             "ViewLayer": [bpy.context.view_layer.livecanvas]}[head]
    *steps, name = rest.split(".")
    structs = roots
    for step in steps:
        match = re.fullmatch(r"(\w+)\[(\d+)\]", step)
        if match:
            structs = [getattr(s, match.group(1))[int(match.group(2))] for s in structs
                       if len(getattr(s, match.group(1))) > int(match.group(2))]
        else:
            structs = [getattr(s, step) for s in structs]
    return structs, name


def bad_values(prop, struct):
    kind = prop.type
    if kind == "FLOAT":
        length = prop.array_length
        return [(repr(v), (v,) * length if length else v) for v in FLOATS]
    if kind == "INT":
        length = prop.array_length
        return [(repr(v), (v,) * length if length else v) for v in INTS]
    if kind == "BOOLEAN":
        return [("True", True), ("False", False)]
    if kind == "ENUM":
        return [(repr(item.identifier), item.identifier) for item in prop.enum_items] + [("'NOT_AN_ITEM'", "NOT_AN_ITEM")]
    if kind == "STRING":
        return [(repr(v) if len(v) < 20 else f"'x' * {len(v)}", v) for v in STRINGS]
    if kind == "POINTER":
        if prop.fixed_type.identifier == "Image":
            tiny = bpy.data.images.new("Tiny", 1, 1)
            missing = bpy.data.images.new("Missing", 4, 4)
            missing.source = "FILE"
            missing.filepath = "//does/not/exist.png"
            return [("None", None), ("a 1 x 1 image", tiny), ("an image whose file is missing", missing)]
        if prop.fixed_type.identifier == "Object":
            return [("None", None), ("the camera", bpy.context.scene.camera), ("the region itself", None)]
    if kind == "COLLECTION":
        return [("cleared", "clear"), ("one more item", "add")]
    return []


def apply(structs, name, prop, label, value):
    """Sets the value on every struct; returns what Blender did with it."""
    try:
        for struct in structs:
            if prop.type == "COLLECTION":
                items = getattr(struct, name)
                items.clear() if value == "clear" else items.add()
            elif prop.type == "POINTER" and label == "the region itself":
                setattr(struct, name, struct.id_data)
            else:
                setattr(struct, name, value)
    except (TypeError, ValueError, OverflowError, AttributeError, RuntimeError) as error:
        return f"rejected ({type(error).__name__}: {str(error).splitlines()[0][:120]})"
    if prop.type in ("FLOAT", "INT") and not prop.array_length:
        stored = getattr(structs[0], name)
        same = stored == value or (isinstance(value, float) and math.isnan(value) and math.isnan(stored))
        return "stored" if same else f"clamped to {stored!r}"
    return "stored"


def _copy(value):
    return tuple(value) if hasattr(value, "__len__") and not isinstance(value, str) else value


def main():
    base, path, out = common.argv()[:3]
    common.enable_addon()
    bpy.ops.wm.open_mainfile(filepath=base)
    work = os.path.dirname(out)
    results = []
    structs, name = owners(path)
    if not structs:
        common.write(out, {"case": path, "values": [], "note": "no struct holds it in the base shot"})
        return
    prop = structs[0].bl_rna.properties[name]
    if prop.is_readonly:
        common.write(out, {"case": path, "values": [], "note": "read-only"})
        return
    count = len(bad_values(prop, structs[0]))
    scalar = prop.type not in ("COLLECTION", "POINTER")
    for number in range(count):
        if number and not scalar:
            bpy.ops.wm.open_mainfile(filepath=base)  # a fresh copy of the base shot
        structs, name = owners(path)
        prop = structs[0].bl_rna.properties[name]
        label, value = bad_values(prop, structs[0])[number]
        kept = [_copy(getattr(struct, name)) for struct in structs] if scalar else None
        entry = {"value": label, "set": apply(structs, name, prop, label, value)}
        entry.update(common.frame_outcome(os.path.join(work, f"{number}.exr")))
        results.append(entry)
        if scalar:  # back to the base value: the other regions keep their particles and plans
            for struct, value in zip(structs, kept):
                setattr(struct, name, value)
    common.write(out, {"case": path, "type": prop.type, "values": results})


main()

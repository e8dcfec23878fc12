"""A FrameSnapshot saved to one .npz file and read back: the arrays as they are, everything else
as JSON. A saved snapshot renders the same bytes as the frame it was read from, without
Blender (a bug report can carry one; tests render from them)."""
import json

import numpy as np

from .snapshot import Deformation, FrameSnapshot, ImageData, ObjectSnapshot, RestMesh, Settings

FORMAT = 1


def _tuples(value):
    """JSON lists back into the tuples a deformer signature is made of."""
    return tuple(_tuples(v) for v in value) if isinstance(value, list) else value


def save(snapshot, path):
    arrays = {"view": snapshot.view, "projection": snapshot.projection}
    objects = []
    for n, obj in enumerate(snapshot.objects):
        prefix = f"object{n}."
        arrays[prefix + "model"], arrays[prefix + "points"] = obj.model, obj.points
        arrays[prefix + "triangles"] = obj.triangles
        entry = {"name": obj.name, "item_name": obj.item_name, "pass_index": obj.pass_index, "frame": obj.frame,
                 "settings": obj.settings.to_dict(), "rest": None, "deformation": None}
        if obj.rest is not None:
            arrays[prefix + "rest.positions"] = obj.rest.positions
            arrays[prefix + "rest.triangles"] = obj.rest.triangles
            arrays[prefix + "rest.triangle_loops"] = obj.rest.triangle_loops
            for i, (name, uv) in enumerate(obj.rest.uv_maps.items()):
                arrays[prefix + f"rest.uv{i}"] = uv
            entry["rest"] = {"mesh_name": obj.rest.mesh_name, "uv_maps": list(obj.rest.uv_maps)}
        if obj.deformation is not None:
            d = obj.deformation
            arrays[prefix + "affines"] = d.affines
            for i, members in enumerate(d.handle_sets):
                arrays[prefix + f"handle{i}"] = members
            entry["deformation"] = {"identity": d.identity, "signature": d.signature,
                                    "handles": len(d.handle_sets)}
        objects.append(entry)
    images = {}
    for i, (name, image) in enumerate(snapshot.images.items()):
        if image is None:
            images[name] = None
            continue
        arrays[f"image{i}"] = image.pixels
        images[name] = {"array": f"image{i}", "content": image.content, "colorspace": image.colorspace}
    header = {"format": FORMAT, "frame": snapshot.frame, "width": snapshot.width, "height": snapshot.height,
              "samples": snapshot.samples, "threads": snapshot.threads,
              "strict_references": snapshot.strict_references,
              "paper": snapshot.paper.to_dict() if snapshot.paper is not None else None,
              "objects": objects, "images": images}
    arrays["header"] = np.frombuffer(json.dumps(header).encode("utf-8"), np.uint8)
    with open(path, "wb") as f:
        np.savez_compressed(f, **arrays)


def load(path):
    with np.load(path, allow_pickle=False) as data:
        arrays = {name: data[name] for name in data.files}
    header = json.loads(arrays.pop("header").tobytes().decode("utf-8"))
    if header.get("format") != FORMAT:
        raise ValueError(f"{path}: a LiveCanvas snapshot of format {header.get('format')}; this reads {FORMAT}")
    objects = []
    for n, entry in enumerate(header["objects"]):
        prefix = f"object{n}."
        rest = None
        if entry["rest"] is not None:
            uv_maps = {name: arrays[prefix + f"rest.uv{i}"] for i, name in enumerate(entry["rest"]["uv_maps"])}
            rest = RestMesh(entry["rest"]["mesh_name"], arrays[prefix + "rest.positions"],
                            arrays[prefix + "rest.triangles"], arrays[prefix + "rest.triangle_loops"], uv_maps)
        deformation = None
        if entry["deformation"] is not None:
            d = entry["deformation"]
            deformation = Deformation(d["identity"], _tuples(d["signature"]),
                                      [arrays[prefix + f"handle{i}"] for i in range(d["handles"])],
                                      arrays[prefix + "affines"])
        objects.append(ObjectSnapshot(entry["name"], entry["item_name"], entry["pass_index"],
                                      Settings.from_dict(entry["settings"]), arrays[prefix + "model"],
                                      arrays[prefix + "points"], arrays[prefix + "triangles"], rest, deformation,
                                      entry.get("frame")))
    images = {name: (ImageData(name, arrays[i["array"]], i["content"], i["colorspace"]) if i is not None else None)
              for name, i in header["images"].items()}
    paper = Settings.from_dict(header["paper"]) if header["paper"] is not None else None
    return FrameSnapshot(header["frame"], header["width"], header["height"], arrays["view"], arrays["projection"],
                         header["samples"], header["threads"], header["strict_references"], paper, objects, images)

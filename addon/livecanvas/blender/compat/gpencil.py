"""Grease Pencil behind one adapter: the v2 API (Blender 3.4 – 4.2, object type 'GPENCIL') and
the v3 API (Blender 4.3+, object type 'GREASEPENCIL', strokes stored as curve attributes)."""
import numpy as np

GPENCIL_TYPES = {"GPENCIL", "GREASEPENCIL"}


def layer_name(layer):
    return layer.info if hasattr(layer, "info") else layer.name  # v2 calls the name "info"


def active_layer_name(obj):
    """The name of the active layer of a Grease Pencil object, or "" when it has none."""
    layer = obj.data.layers.active
    return layer_name(layer) if layer is not None else ""


def stroke_points(obj, layer=""):
    """Each stroke of the current frame as an (N, 3) float64 array of local points, in drawing
    order: of the visible layers, or of the layer named `layer` (shown or not)."""
    strokes = []
    for each in obj.data.layers:
        if layer:
            if layer_name(each) != layer:
                continue
        elif getattr(each, "hide", False):
            continue
        strokes.extend(_v2_strokes(each) if obj.type == "GPENCIL" else _v3_strokes(each))
    return strokes


def _v2_strokes(layer):
    frame = layer.active_frame
    if frame is None:
        return []
    strokes = []
    for stroke in frame.strokes:
        co = np.empty(len(stroke.points) * 3, dtype=np.float64)
        stroke.points.foreach_get("co", co)
        strokes.append(co.reshape(-1, 3))
    return strokes


def _v3_strokes(layer):
    """A v3 drawing keeps every point's position in one attribute; curve_offsets (one more than
    the stroke count) split it into strokes."""
    frame = layer.current_frame()
    drawing = frame.drawing if frame is not None else None
    if drawing is None or len(drawing.strokes) == 0:
        return []
    position = drawing.attributes["position"]
    co = np.empty(len(position.data) * 3, dtype=np.float32)
    position.data.foreach_get("vector", co)
    co = co.reshape(-1, 3).astype(np.float64)
    offsets = np.empty(len(drawing.curve_offsets), dtype=np.int32)
    drawing.curve_offsets.foreach_get("value", offsets)
    return [co[start:end] for start, end in zip(offsets[:-1], offsets[1:])]

"""Grease Pencil behind one adapter: the v2 API (Blender 3.4 – 4.2, object type 'GPENCIL') and
the v3 API (Blender 4.3+, object type 'GREASEPENCIL')."""
import numpy as np

GPENCIL_TYPES = {"GPENCIL", "GREASEPENCIL"}


def stroke_points(obj):
    """Each stroke of the layers' current frames as an (N, 3) float64 array of local points."""
    data = obj.data
    strokes = []
    for layer in data.layers:
        if getattr(layer, "hide", False):
            continue
        if obj.type == "GPENCIL":  # v2
            frame = layer.active_frame
            if frame is None:
                continue
            for stroke in frame.strokes:
                co = np.empty(len(stroke.points) * 3, dtype=np.float64)
                stroke.points.foreach_get("co", co)
                strokes.append(co.reshape(-1, 3))
        else:  # v3: drawings hold strokes whose points have `position`
            frame = layer.current_frame()
            if frame is None or frame.drawing is None:
                continue
            for stroke in frame.drawing.strokes:
                strokes.append(np.array([tuple(p.position) for p in stroke.points], dtype=np.float64))
    return strokes

"""Render-result access behind one helper: Blender 4.x's `foreach_set` on a pass's pixels takes
a flat array of w*h*channels floats, where 3.x took (w*h, channels) rows."""
import numpy as np

_flat_rows = None  # unknown until the first write; then the form this Blender takes


def set_pass_pixels(render_pass, data):
    """Writes (H, W, channels) float32 pixels, row 0 at the bottom, into a RenderPass."""
    global _flat_rows
    data = np.ascontiguousarray(data, dtype=np.float32)
    rows = data.reshape(-1, data.shape[2])
    if _flat_rows is None:
        try:
            render_pass.rect.foreach_set(rows.ravel())
        except TypeError:  # 3.x: one row of channels per pixel
            render_pass.rect.foreach_set(rows)
            _flat_rows = False
        else:
            _flat_rows = True
    else:
        render_pass.rect.foreach_set(rows.ravel() if _flat_rows else rows)

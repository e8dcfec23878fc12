"""A regular grid mesh over an image (thesis: "mesh grid from the background reference")."""
import numpy as np

from .errors import LiveCanvasError


def grid_mesh(width, height, columns, rows):
    """Vertices ((columns+1)*(rows+1), 2) spanning [0, width] x [0, height], and
    counter-clockwise triangles (2*columns*rows, 3), two per cell."""
    if columns < 1 or rows < 1:
        raise LiveCanvasError("a grid needs at least 1 column and 1 row")
    if columns * rows > 4_000_000:
        raise LiveCanvasError(f"a {columns} x {rows} grid is too large (limit 4,000,000 cells)")
    if not (width > 0 and height > 0):
        raise LiveCanvasError("grid width and height must be positive")
    xs = np.linspace(0.0, width, columns + 1)
    ys = np.linspace(0.0, height, rows + 1)
    gx, gy = np.meshgrid(xs, ys)
    vertices = np.stack([gx.ravel(), gy.ravel()], axis=1)
    c, r = np.meshgrid(np.arange(columns), np.arange(rows))
    v00 = (r * (columns + 1) + c).ravel()
    v10, v01, v11 = v00 + 1, v00 + columns + 1, v00 + columns + 2
    triangles = np.concatenate([np.stack([v00, v10, v11], 1), np.stack([v00, v11, v01], 1)])
    return vertices, triangles.astype(np.int32)


def grid_rows_for(columns, width_px, height_px):
    """Rows that keep grid cells square for an image of the given pixel size."""
    return max(1, int(round(columns * height_px / width_px)))

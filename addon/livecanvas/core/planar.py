"""Getting 2D loops out of 3D data: flatness checks and transforms between object spaces."""
import numpy as np

from .errors import LiveCanvasError


def transform_points(points, matrix):
    """Applies a 4x4 affine matrix to (N, 3) points."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    m = np.asarray(matrix, dtype=np.float64).reshape(4, 4)
    return points @ m[:3, :3].T + m[:3, 3]


def flat_xy(points, what, tolerance=1e-5):
    """The XY columns of (N, 3) local points, after checking they lie in one plane z = const.

    Raises LiveCanvasError naming `what` when the points are not flat: LiveCanvas regions are
    drawn in their object's local XY plane.
    """
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    if points.shape[0] == 0:
        return points[:, :2]
    extent = float(np.ptp(points[:, :2], axis=0).max()) if points.shape[0] > 1 else 0.0
    spread = float(np.ptp(points[:, 2]))
    if spread > tolerance * max(extent, 1.0):
        raise LiveCanvasError(
            f"{what} is not flat in its local XY plane (z varies by {spread:.4g}); "
            "LiveCanvas regions are 2D")
    return np.ascontiguousarray(points[:, :2])


def matrix_array(matrix):
    """A 4x4 matrix (mathutils.Matrix or nested rows) as a float64 numpy array, row by row."""
    return np.array([list(row) for row in matrix], dtype=np.float64)

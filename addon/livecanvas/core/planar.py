"""Getting 2D loops out of 3D data: flatness checks and transforms between object spaces."""
import numpy as np

from .errors import LiveCanvasError


def transform_points(points, matrix):
    """Applies a 4x4 affine matrix to (N, 3) points."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    m = np.asarray(matrix, dtype=np.float64).reshape(4, 4)
    return points @ m[:3, :3].T + m[:3, 3]


def planar_loops(loops, what, tolerance=1e-5):
    """2D loops and the plane they lie in, from (N, 3) loops in an object's local space.

    Returns (loops2d, frame): loops2d are (N, 2) float64 coordinates in the plane, and frame the
    4x4 matrix from plane coordinates (x, y, 0) to the object's local space. Outlines drawn in
    the local XY plane keep it (frame = identity, z dropped); any other plane gets its own
    frame: x along the object's X axis (its Y where X is across the plane), y upwards (towards
    +Z where the plane has a slope), the normal facing the viewer that sees x to the right and
    y up. Raises LiveCanvasError naming `what` and the deviation when the points do not lie in
    one plane (within `tolerance` of their extent).
    """
    loops = [np.asarray(loop, dtype=np.float64).reshape(-1, 3) for loop in loops]
    points = np.concatenate(loops) if loops else np.zeros((0, 3))
    if len(points) == 0:
        return [loop[:, :2] for loop in loops], np.eye(4)
    extent = float(np.ptp(points, axis=0).max()) if len(points) > 1 else 0.0
    limit = tolerance * max(extent, 1.0)
    # Non-finite points are left for the region validation to name, point by point.
    if not np.isfinite(points).all() or float(np.ptp(points[:, 2])) <= limit:
        return [np.ascontiguousarray(loop[:, :2]) for loop in loops], np.eye(4)
    centre = points.mean(axis=0)
    _, _, axes = np.linalg.svd(points - centre, full_matrices=False)
    normal = axes[2] / np.linalg.norm(axes[2])
    deviation = float(np.abs((points - centre) @ normal).max())
    if deviation > limit:
        raise LiveCanvasError(
            f"{what} is not flat: its points are up to {deviation:.4g} from their best-fit plane "
            f"(at most {limit:.2g} allowed); LiveCanvas regions are 2D")
    along = np.array([1.0, 0.0, 0.0]) if abs(normal[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = along - (along @ normal) * normal
    x /= np.linalg.norm(x)
    y = np.cross(normal, x)
    if y[2] < -1e-12:  # upwards: flip the normal (and so y)
        normal, y = -normal, -y
    frame = np.eye(4)
    frame[:3, 0], frame[:3, 1], frame[:3, 2], frame[:3, 3] = x, y, normal, centre
    return [np.ascontiguousarray(np.stack([(loop - centre) @ x, (loop - centre) @ y], axis=1)) for loop in loops], \
        frame


def matrix_array(matrix):
    """A 4x4 matrix (mathutils.Matrix or nested rows) as a float64 numpy array, row by row."""
    return np.array([list(row) for row in matrix], dtype=np.float64)

"""Handle transforms as 2D affine maps in a region's local XY plane."""
import numpy as np

from .errors import LiveCanvasError


def plane_is_collapsed(matrix):
    """Whether a 4x4 object matrix squashes its local XY plane to a line or a point (scaled to
    zero in x or y): such a region covers no pixels."""
    m = np.asarray(matrix, float)
    x, y = m[:3, 0], m[:3, 1]
    return not np.linalg.norm(np.cross(x, y)) > 1e-12 * max(1.0, np.dot(x, x) + np.dot(y, y))


def planar_inverse(matrix, what):
    """The inverse of a 4x4 matrix whose local XY plane is what matters: a zero Z scale (a flat
    2D object, often on purpose) is replaced by the plane's normal before inverting.
    LiveCanvasError naming `what` when the XY plane itself is collapsed."""
    m = np.array(matrix, float)
    if not np.all(np.isfinite(m)):
        raise LiveCanvasError(f"{what} has a transform that is not finite (NaN or infinite)")
    if plane_is_collapsed(m):
        raise LiveCanvasError(f"{what} is scaled to zero in its X or Y")
    x, y, z = m[:3, 0], m[:3, 1], m[:3, 2]
    normal = np.cross(x, y)
    if abs(np.dot(z, normal)) <= 1e-12 * np.linalg.norm(normal) * max(np.linalg.norm(z), 1.0):
        m[:3, 2] = normal / np.sqrt(np.linalg.norm(normal))
    return np.linalg.inv(m)


def local_affine(object_matrix, handle_matrix, rest_local):
    """The 2x3 affine map, in the region object's local XY, that takes a handle from its rest
    pose to its current pose.

    object_matrix: 4x4 world matrix of the region object now.
    handle_matrix: 4x4 world matrix of the handle object now.
    rest_local:    4x4 matrix of the handle relative to the region object when it was bound
                   (object_matrix⁻¹ · handle_matrix at bind time).
    The map is T = (object⁻¹ · handle) · rest_local⁻¹, so moving the region object and its
    handles together deforms nothing.
    """
    current_local = planar_inverse(object_matrix, "the region") @ np.asarray(handle_matrix, float)
    t = current_local @ planar_inverse(rest_local, "the handle's bind pose (it was bound while scaled to zero: "
                                                   "scale it back and press Re-bind)")
    return np.array([[t[0, 0], t[0, 1], t[0, 3]], [t[1, 0], t[1, 1], t[1, 3]]])


def stack_affines(affines):
    """(H, 2, 3) float64 array for livecanvas_native.Deformer.solve_transforms."""
    return np.ascontiguousarray(np.asarray(affines, dtype=np.float64).reshape(-1, 2, 3))

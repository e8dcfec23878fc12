"""Handle transforms as 2D affine maps in a region's local XY plane."""
import numpy as np

from .errors import LiveCanvasError


def _cross(a, b):
    # Three floats each: numpy's cross on 3-vectors costs ten times the arithmetic, and a drag
    # does this for every handle of every frame.
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def plane_is_collapsed(matrix):
    """Whether a 4x4 object matrix squashes its local XY plane to a line or a point (scaled to
    zero in x or y): such a region covers no pixels."""
    m = np.asarray(matrix, float)
    x, y = m[:3, 0].tolist(), m[:3, 1].tolist()
    normal = _cross(x, y)
    return not _dot(normal, normal) ** 0.5 > 1e-12 * max(1.0, _dot(x, x) + _dot(y, y))


def planar_inverse(matrix, what):
    """The inverse of a 4x4 matrix whose local XY plane is what matters: a zero Z scale (a flat
    2D object, often on purpose) is replaced by the plane's normal before inverting.
    LiveCanvasError naming `what` when the XY plane itself is collapsed."""
    m = np.array(matrix, float)
    if not np.all(np.isfinite(m)):
        raise LiveCanvasError(f"{what} has a transform that is not finite (NaN or infinite)")
    if plane_is_collapsed(m):
        raise LiveCanvasError(f"{what} is scaled to zero in its X or Y")
    x, y, z = m[:3, 0].tolist(), m[:3, 1].tolist(), m[:3, 2].tolist()
    normal = _cross(x, y)
    length = _dot(normal, normal) ** 0.5
    if abs(_dot(z, normal)) <= 1e-12 * length * max(_dot(z, z) ** 0.5, 1.0):
        m[:3, 2] = np.array(normal) / np.sqrt(length)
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
    return local_affines(object_matrix, [(handle_matrix, rest_local)])[0]


REST_POSE = "the handle's bind pose (it was bound while scaled to zero: scale it back and press Re-bind)"


def local_affines(object_matrix, handles, rest_inverse=None):
    """local_affine for every (handle_matrix, rest_local) pair of handles, the region inverted
    once: a (H, 2, 3) array. rest_inverse(rest_local) may stand in for
    planar_inverse(rest_local, REST_POSE) (a caller keeping the inverses of bind poses)."""
    object_inverse = planar_inverse(object_matrix, "the region")
    out = np.empty((len(handles), 2, 3))
    for i, (handle_matrix, rest_local) in enumerate(handles):
        rest = rest_inverse(rest_local) if rest_inverse is not None else planar_inverse(rest_local, REST_POSE)
        t = object_inverse @ np.asarray(handle_matrix, float) @ rest
        out[i] = t[:2, (0, 1, 3)]
    return out


def stack_affines(affines):
    """(H, 2, 3) float64 array for livecanvas_native.Deformer.solve_transforms."""
    return np.ascontiguousarray(np.asarray(affines, dtype=np.float64).reshape(-1, 2, 3))

"""Handle transforms as 2D affine maps in a region's local XY plane."""
import numpy as np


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
    current_local = np.linalg.inv(np.asarray(object_matrix, float)) @ np.asarray(handle_matrix, float)
    t = current_local @ np.linalg.inv(np.asarray(rest_local, float))
    return np.array([[t[0, 0], t[0, 1], t[0, 3]], [t[1, 0], t[1, 1], t[1, 3]]])


def stack_affines(affines):
    """(H, 2, 3) float64 array for livecanvas_native.Deformer.solve_transforms."""
    return np.ascontiguousarray(np.asarray(affines, dtype=np.float64).reshape(-1, 2, 3))

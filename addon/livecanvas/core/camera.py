"""Projection of object-space points into render pixels through the scene camera.

Matrices come from Blender (object.matrix_world, camera.matrix_world inverted, and
camera.calc_matrix_camera) as 4x4 nested sequences; the maths is plain numpy.
"""
import numpy as np


def project_to_pixels(points, model, view, projection, width, height):
    """Projects (N, 3) object-space points.

    Returns (pixels, depth, in_front):
      pixels   (N, 2) float64, x right and y up, pixel (i, j) covering [i, i+1] x [j, j+1]
               (row 0 at the bottom, as in Blender's render result)
      depth    (N,) distance in front of the camera along its view axis
      in_front (N,) bool, True where the point is in front of the camera
    """
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    m = np.asarray(model, dtype=np.float64).reshape(4, 4)
    v = np.asarray(view, dtype=np.float64).reshape(4, 4)
    p = np.asarray(projection, dtype=np.float64).reshape(4, 4)
    homogeneous = np.hstack([points, np.ones((points.shape[0], 1))])
    eye = homogeneous @ (v @ m).T
    clip = eye @ p.T
    w = clip[:, 3]
    in_front = w > 1e-9
    safe_w = np.where(in_front, w, 1.0)
    pixels = np.empty((points.shape[0], 2))
    pixels[:, 0] = (clip[:, 0] / safe_w + 1.0) * 0.5 * width
    pixels[:, 1] = (clip[:, 1] / safe_w + 1.0) * 0.5 * height
    return pixels, -eye[:, 2], in_front


def render_size(resolution_x, resolution_y, percentage):
    """Render size in pixels, as Blender computes it from resolution and percentage."""
    scale = percentage / 100.0
    return max(1, int(resolution_x * scale)), max(1, int(resolution_y * scale))

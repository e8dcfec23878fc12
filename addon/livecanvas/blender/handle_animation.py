"""Where an object's keyed animation puts it at another frame, without changing the scene's frame
(onion skinning, holds): its world matrix from its F-curves and its parents', composed in single
precision in the order Blender's own object evaluation uses, so that the result is the matrix
Blender itself gives at that frame, to the bit (tested on 3.4, 4.2, 4.5 and 5.0), except under an
axis-angle rotation, which agrees to float rounding.

Covered: keyed (or fixed) location, rotation in every rotation mode, scale, their deltas, and
object parenting. Not covered (`uncovered` names it): drivers and constraints on the transform,
NLA strips, parenting to bones, vertices or curves; such an object is evaluated from its keys
alone.
"""
import numpy as np
from mathutils import Euler, Matrix, Quaternion

from ..core.errors import LiveCanvasError
from ..core.handle_math import local_affine, stack_affines
from .compat.fcurves import animated_fcurves

F32 = np.float32
_ROTATIONS = {"QUATERNION": ("rotation_quaternion", 4), "AXIS_ANGLE": ("rotation_axis_angle", 4)}


def uncovered(obj):
    """None when obj's matrix at any frame follows from its keys and its parents', else the
    first reason it does not, as a phrase ("a constraint on 'Hand'")."""
    while obj is not None:
        if obj.constraints and any(c.enabled for c in obj.constraints):
            return f"a constraint on '{obj.name}'"
        data = obj.animation_data
        if data is not None:
            if any(d.data_path.startswith(("location", "rotation", "scale", "delta_")) for d in data.drivers):
                return f"a driver on '{obj.name}'"
            if any(track.strips for track in data.nla_tracks if not track.mute):
                return f"NLA strips on '{obj.name}'"
        if obj.parent is not None and obj.parent_type != "OBJECT":
            return f"'{obj.name}' parented to a {obj.parent_type.lower()}"
        obj = obj.parent
    return None


def _values(curves, obj, path, size, frame):
    """The property at frame: each channel from its F-curve where it has one, else as it is."""
    values = [float(v) for v in getattr(obj, path)]
    for i in range(size):
        fcurve = curves.get((path, i))
        if fcurve is not None:
            values[i] = fcurve.evaluate(frame)
    return values


def _columns(matrix):
    """mathutils 3x3 or 4x4 → float32 array of its columns (Blender's memory layout)."""
    n = len(matrix)
    return np.array([[matrix[row][col] for row in range(n)] for col in range(n)], F32)


def _rotation(obj, curves, frame, delta):
    path, size = _ROTATIONS.get(obj.rotation_mode, ("rotation_euler", 3))
    if delta and path == "rotation_axis_angle":
        return Matrix.Identity(3)  # Python cannot set a delta axis-angle: it stays none
    values = _values(curves, obj, ("delta_" if delta else "") + path, size, frame)
    if path == "rotation_quaternion":
        return Quaternion(values).normalized().to_matrix()
    if path == "rotation_axis_angle":
        return Matrix.Rotation(values[0], 3, values[1:])
    return Euler(values, obj.rotation_mode).to_matrix()


def _multiply(a, b):
    """a·b of column-major float32 4x4 matrices, summed as Blender's SSE path sums."""
    out = np.empty((4, 4), F32)
    for i in range(4):
        out[i] = (b[i][0] * a[0] + b[i][1] * a[1]) + (b[i][2] * a[2] + b[i][3] * a[3])
    return out


def _multiply3(a, b):
    """a·b of column-major float32 3x3 matrices, in the order of Blender's mul_m3_m3m3."""
    out = np.empty((3, 3), F32)
    for i in range(3):
        out[i] = b[i][0] * a[0] + b[i][1] * a[1] + b[i][2] * a[2]
    return out


def _basis(obj, frame):
    """The object's own matrix (matrix_basis) at frame, column-major float32."""
    curves = {(c.data_path, c.array_index): c for c in animated_fcurves(obj)}
    location = np.array(_values(curves, obj, "location", 3, frame), F32) + \
        np.array(_values(curves, obj, "delta_location", 3, frame), F32)
    scale = np.array(_values(curves, obj, "scale", 3, frame), F32) * \
        np.array(_values(curves, obj, "delta_scale", 3, frame), F32)
    rotation = _multiply3(_columns(_rotation(obj, curves, frame, delta=True)),
                          _columns(_rotation(obj, curves, frame, delta=False)))
    out = np.zeros((4, 4), F32)
    for col in range(3):
        out[col, :3] = rotation[col] * scale[col]
    out[3, :3] = location
    out[3, 3] = 1.0
    return out


def _world(obj, frame):
    basis = _basis(obj, frame)
    if obj.parent is None:
        return basis
    parent = _multiply(_world(obj.parent, frame), _columns(obj.matrix_parent_inverse))
    return _multiply(parent, basis)


def matrix_world_at(obj, frame):
    """(4, 4) float64 world matrix of obj at frame, row by row (as core.planar.matrix_array
    gives Blender's own matrix_world)."""
    return _world(obj, float(frame)).T.astype(np.float64)


def handle_affines_at(region, frame):
    """(H, 2, 3) handle maps of the region at frame, from the keys (handle_animation.py)."""
    region_matrix = matrix_world_at(region, frame)
    affines = []
    for i, handle in enumerate(region.livecanvas.handles):
        if handle.object is None or not handle.object.users_scene:
            raise LiveCanvasError(f"handle {i} ('{handle.vertex_group}') has lost its handle object; re-bind or remove it")
        rest = np.array([list(row) for row in handle.rest_matrix], np.float64)
        affines.append(local_affine(region_matrix, matrix_world_at(handle.object, frame), rest))
    return stack_affines(affines)

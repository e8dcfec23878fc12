import math

import numpy as np
import pytest

from core.errors import LiveCanvasError
from core.handle_math import local_affine
from core.timing import PRESETS, bezier_handles, evaluate


def trs(angle=0.0, t=(0, 0, 0), s=1.0):
    c, n = math.cos(angle), math.sin(angle)
    m = np.eye(4)
    m[:2, :2] = [[c * s, -n * s], [n * s, c * s]]
    m[:3, 3] = t
    return m


def test_handle_moved_in_world_gives_local_affine():
    obj = trs(0.5, (3, 1, 0))
    rest_handle = obj @ trs(0, (1, 0, 0))       # one unit along the object's local x
    rest_local = np.linalg.inv(obj) @ rest_handle
    moved = obj @ trs(math.pi / 2, (1, 0, 0))   # turned 90° about itself, in local space
    a = local_affine(obj, moved, rest_local)
    # Rotation by 90° about the handle's rest position (1, 0): (1, 0) stays, (2, 0) → (1, 1).
    assert np.allclose(a @ [1, 0, 1], [1, 0])
    assert np.allclose(a @ [2, 0, 1], [1, 1])


def test_moving_object_and_handles_together_deforms_nothing():
    obj0, handle0 = trs(0.2, (1, 2, 0)), trs(0.3, (2, 2, 0))
    rest_local = np.linalg.inv(obj0) @ handle0
    parent_move = trs(1.0, (5, -1, 0), 2.0)
    a = local_affine(parent_move @ obj0, parent_move @ handle0, rest_local)
    assert np.allclose(a, [[1, 0, 0], [0, 1, 0]])


def test_a_region_flattened_in_z_still_maps_its_handles():
    # Scaling a 2D region's Z to 0 (it is flat anyway) must not make its transform "singular".
    obj = trs(0.4, (1, 2, 0))
    flat = obj @ np.diag([1.0, 1.0, 0.0, 1.0])
    rest_local = np.linalg.inv(obj) @ (obj @ trs(0, (1, 0, 0)))
    moved = obj @ trs(0.7, (1.5, 0.2, 0))
    assert np.allclose(local_affine(flat, moved, rest_local), local_affine(obj, moved, rest_local))


def test_a_region_or_bind_pose_scaled_to_zero_is_said_in_words():
    obj, handle = trs(0.2, (1, 2, 0)), trs(0.3, (2, 2, 0))
    rest_local = np.linalg.inv(obj) @ handle
    with pytest.raises(LiveCanvasError, match="the region is scaled to zero in its X or Y"):
        local_affine(obj @ np.diag([0.0, 1.0, 1.0, 1.0]), handle, rest_local)
    with pytest.raises(LiveCanvasError, match="bound while scaled to zero: scale it back and press Re-bind"):
        local_affine(obj, handle, np.zeros((4, 4)))
    with pytest.raises(LiveCanvasError, match="not finite"):
        local_affine(obj * np.nan, handle, rest_local)
    # A handle scaled to zero is a fine map: its patch collapses to its centre.
    a = local_affine(obj, obj @ trs(0, (1, 0, 0)) @ np.diag([0.0, 0.0, 0.0, 1.0]), np.linalg.inv(obj) @ (obj @ trs(0, (1, 0, 0))))
    assert np.allclose(a @ [5, 3, 1], [1, 0])


def test_timing_presets_and_bezier_handles():
    assert evaluate(0, 0, 1, 1, 0.25) == pytest.approx(0.25, abs=1e-9)  # linear
    x1, y1, x2, y2 = PRESETS["EASE_IN"]
    assert evaluate(x1, y1, x2, y2, 0.25) < 0.1
    x1, y1, x2, y2 = PRESETS["EASE_OUT"]
    assert evaluate(x1, y1, x2, y2, 0.25) > 0.5
    x1, y1, x2, y2 = PRESETS["EASE_IN_OUT"]
    assert evaluate(x1, y1, x2, y2, 0.5) == pytest.approx(0.5, abs=1e-4)  # vertical tangent there
    right, left = bezier_handles(1, 0, 25, 10, 1, 0, 0, 1)
    assert right == (25, 0) and left == (1, 10)
    with pytest.raises(LiveCanvasError, match="within"):
        bezier_handles(0, 0, 1, 1, 1.5, 0, 0, 1)


def test_onion_frames_and_fading():
    from core.onion import ghost_frames, ghost_opacity

    assert ghost_frames(10, "FRAMES", 2, 1, step=3) == [(7, True, 1), (4, True, 2), (13, False, 1)]
    keys = [1.0, 5.0, 10.0, 20.0, 30.0]
    assert ghost_frames(10, "KEYFRAMES", 1, 2, keys=keys) == [(5.0, True, 1), (20.0, False, 1), (30.0, False, 2)]
    assert ghost_frames(1, "KEYFRAMES", 3, 0, keys=keys) == []
    assert ghost_opacity(0.6, 1, 3, True) == 0.6 and abs(ghost_opacity(0.6, 3, 3, True) - 0.2) < 1e-12
    assert ghost_opacity(0.6, 3, 3, False) == 0.6

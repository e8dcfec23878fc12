"""The collection to write a shape key's coordinates through.

Blender 4.1+ has ShapeKey.points, a plain array that foreach_set fills in one copy; before it,
only ShapeKey.data, which foreach_set fills point by point (0.46 ms for 10k points in 3.4, 0.7 ms
in 5.0, against 0.004 ms through points).
"""


def shape_key_points(key):
    """key.points where Blender has it, else key.data: both take foreach_set("co", …)."""
    points = getattr(key, "points", None)
    return points if points is not None else key.data

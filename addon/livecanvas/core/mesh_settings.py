"""Operator settings for region meshing, checked and turned into native arguments."""
from .errors import LiveCanvasError

METHODS = ("DENSITY", "BUDGET")
MAX_VERTICES = 2_000_000


def mesh_arguments(method, density, vertex_budget, lloyd_iterations, seed):
    """Keyword arguments for livecanvas_native.mesh_region, or LiveCanvasError."""
    if method not in METHODS:
        raise LiveCanvasError(f"unknown meshing method '{method}' (use DENSITY or BUDGET)")
    if lloyd_iterations < 0:
        raise LiveCanvasError("Lloyd iterations must not be negative")
    if seed < 0:
        raise LiveCanvasError("seed must not be negative")
    if method == "BUDGET":
        if vertex_budget < 3:
            raise LiveCanvasError(f"vertex budget {vertex_budget} is too small; a mesh needs at least 3 vertices")
        if vertex_budget > MAX_VERTICES:
            raise LiveCanvasError(f"vertex budget {vertex_budget:,} is over the limit of {MAX_VERTICES:,}")
        return dict(vertex_budget=int(vertex_budget), lloyd_iterations=int(lloyd_iterations), seed=int(seed))
    if not density > 0:
        raise LiveCanvasError("density must be a positive number of vertices per unit area")
    return dict(density=float(density), lloyd_iterations=int(lloyd_iterations), seed=int(seed))

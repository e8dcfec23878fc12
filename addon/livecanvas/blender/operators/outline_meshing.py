"""From a source object's outline to a region mesh: the steps Mesh from Region, Draw Region and
Re-mesh from Source share (read the loops, put them in their plane, fill a lasso, mesh)."""
import numpy as np
from mathutils import Matrix

from ...core.errors import LiveCanvasError
from ...core.planar import planar_loops, transform_points
from ..compat.gpencil import GPENCIL_TYPES
from .mesh_settings_props import mesh_region, remember_mesh_settings
from .region_object import add_region_object, build_mesh
from .region_sources import filled_loops, region_loops, source_loops, source_name


def mesh_outline(op, source, layer="", stroke=-1):
    """(result of native mesh_region, frame): the source's outline meshed with the operator's
    settings, and the 4x4 matrix from the mesh's plane to the source's local space."""
    loops, frame = region_loops(source, layer, stroke)
    return _mesh(op, source, loops), frame


def remesh_outline(op, region):
    """The region's source read again, in the region's own plane (its stored source frame), so
    that the new mesh lies where the old one did even after the region object was moved.
    LiveCanvasError when the edited outline has left that plane."""
    s = region.livecanvas
    source = s.source
    to_source = np.array(s.source_frame, dtype=np.float64).reshape(4, 4)
    to_region = np.linalg.inv(to_source)
    loops = [transform_points(loop, to_region) for loop in source_loops(source, s.source_layer, s.source_stroke)]
    flat, frame = planar_loops(loops, source_name(source))
    if not np.allclose(frame, np.eye(4)):
        depth = max(float(np.abs(loop[:, 2]).max()) for loop in loops)
        raise LiveCanvasError(f"the edited outline of {source_name(source)} has left the plane '{region.name}' was "
                              f"drawn in (up to {depth:.4g} from it); draw in that plane, or make a new region "
                              "with Mesh from Region")
    return _mesh(op, source, flat)


def _mesh(op, source, loops):
    if getattr(op, "fill_crossings", False):
        loops = filled_loops(loops, f"the outline of {source_name(source)}", hand_drawn=source.type in GPENCIL_TYPES)
    arguments = op.mesh_arguments()
    return mesh_region(loops, arguments)


def add_outline_region(context, op, name, source, result, frame, layer="", stroke=-1):
    """The new region object of a meshed outline: in the plane the outline was drawn in, with
    the operator's meshing settings and its link to the source kept for Re-mesh from Source."""
    mesh = build_mesh(name, result["vertices"], result["triangles"])
    region = add_region_object(context, name, mesh, source.matrix_world @ Matrix(frame.tolist()))
    remember_mesh_settings(region, op)
    link_source(region, source, frame, layer, stroke)
    return region


def link_source(region, source, frame, layer="", stroke=-1):
    """Remembers where the region came from, for Re-mesh from Source."""
    s = region.livecanvas
    s.source, s.source_layer, s.source_stroke = source, layer, stroke
    s.source_frame = np.asarray(frame, dtype=np.float64).ravel().tolist()

"""Meshing properties shared by every operator that generates a region mesh."""
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty

from ... import native
from ...core import memory_budget
from ...core.mesh_settings import mesh_arguments


def mesh_region(loops, arguments):
    """livecanvas_native.mesh_region of the loops, once the mesh is known to fit in memory:
    the one way every meshing operator meshes."""
    memory_budget.check_mesh(loops, arguments)
    return native.module().mesh_region(loops, **arguments)


class MeshSettingsProperties:
    method: EnumProperty(
        name="Method", default="DENSITY",
        items=[("DENSITY", "Density", "Vertices per unit area of the region"),
               ("BUDGET", "Vertex Budget", "A total number of vertices")],
        description="How the number of mesh vertices is chosen")
    density: FloatProperty(
        name="Density", default=100.0, min=1e-6, soft_max=10000.0,
        description="Vertices per unit area of the region (in its local units): higher makes a finer mesh")
    vertex_budget: IntProperty(
        name="Vertex Budget", default=1000, min=0, soft_max=200000,
        description="Total vertices of the mesh, boundary included")
    lloyd_iterations: IntProperty(
        name="Lloyd Iterations", default=30, min=0, soft_max=200,
        description="Relaxation steps that spread the vertices evenly (0 = random points)")
    seed: IntProperty(
        name="Seed", default=0, min=0,
        description="Random seed: the same region, settings and seed give the same mesh")
    boundary: EnumProperty(
        name="Boundary", default="EXACT",
        items=[("EXACT", "Exact", "Keep every outline point and split long edges: the mesh has the region's exact shape"),
               ("UNIFORM", "Uniform", "Space boundary points evenly between corners: better triangles for finely "
                                      "sampled outlines at low density, curves slightly cut")],
        description="How the outline is resampled to the mesh's edge length")
    repair: BoolProperty(
        name="Repair", default=False,
        description="Drop duplicate consecutive points and degenerate loops instead of refusing them")

    def mesh_arguments(self):
        return dict(mesh_arguments(self.method, self.density, self.vertex_budget, self.lloyd_iterations, self.seed),
                    repair=self.repair, boundary=self.boundary)

    def draw_mesh_settings(self, layout):
        layout.prop(self, "method")
        layout.prop(self, "density" if self.method == "DENSITY" else "vertex_budget")
        layout.prop(self, "lloyd_iterations")
        layout.prop(self, "seed")
        layout.prop(self, "boundary")
        layout.prop(self, "repair")


class OutlineProperties:
    """For meshing operators whose outlines are drawn by hand (curves, Grease Pencil)."""
    fill_crossings: BoolProperty(
        name="Fill Crossings", default=True,
        description="A lasso that crosses itself becomes the area it encloses (each loop fills what it winds "
                    "around; a loop inside another is a hole). Off: crossing, touching or doubled-back outlines "
                    "are refused, with the place named")

    def draw_outline_settings(self, layout):
        layout.prop(self, "fill_crossings")


_REMEMBERED = (("density", "density"), ("seed", "seed"), ("method", "mesh_method"),
               ("vertex_budget", "mesh_vertex_budget"), ("lloyd_iterations", "mesh_lloyd_iterations"),
               ("boundary", "mesh_boundary"), ("fill_crossings", "mesh_fill_crossings"))


def remember_mesh_settings(obj, op):
    """Keeps the meshing operator's settings on the region, for Re-mesh from Source."""
    for prop, stored in _REMEMBERED:
        if hasattr(op, prop):
            setattr(obj.livecanvas, stored, getattr(op, prop))


def recall_mesh_settings(op, obj):
    """The reverse of remember_mesh_settings, for the settings the caller did not give: the
    operator starts from the region's own settings."""
    for prop, stored in _REMEMBERED:
        if not op.properties.is_property_set(prop):
            setattr(op, prop, getattr(obj.livecanvas, stored))


def mesh_report(result):
    return (f"{len(result['vertices'])} vertices, {len(result['triangles'])} triangles, "
            f"min angle {result['min_angle_degrees']:.1f}°, area {result['mesh_area']:.4g}")

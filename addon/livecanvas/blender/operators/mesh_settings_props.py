"""Meshing properties shared by every operator that generates a region mesh."""
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty

from ...core.mesh_settings import mesh_arguments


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
        description="Drop duplicate consecutive points and degenerate loops instead of refusing them "
                    "(crossing boundaries are always refused)")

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


def mesh_report(result):
    return (f"{len(result['vertices'])} vertices, {len(result['triangles'])} triangles, "
            f"min angle {result['min_angle_degrees']:.1f}°, area {result['mesh_area']:.4g}")

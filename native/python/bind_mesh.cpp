#include "bind.h"
#include "converters.h"

#include "livecanvas/filled_region.h"
#include "livecanvas/mesh_region.h"
#include "livecanvas/oriented_region.h"
#include "livecanvas/region_boolean.h"
#include "livecanvas/trace_alpha_contours.h"
#include "livecanvas/validate_region.h"

#include <cmath>

namespace livecanvas::python {

void bind_mesh(py::module_& m) {
  m.def("validate_region", [](const py::sequence& loops) {
        const Region r = to_region(loops);
        py::gil_scoped_release release;
        validate_region(r);
      }, py::arg("loops"), "Raises ValueError describing the first problem of a region.");

  m.def("region_area", [](const py::sequence& loops) {
        const Region r = to_region(loops);
        py::gil_scoped_release release;
        validate_region(r);
        return region_area(r);
      }, py::arg("loops"), "Area enclosed by a valid region (nested loops are holes).");

  m.def("mesh_region",
        [](const py::sequence& loops, double density, std::int64_t vertex_budget, int lloyd_iterations,
           std::uint64_t seed, double edge_length, bool repair, const std::string& boundary) {
          const Region r = to_region(loops);
          MeshRegionSettings s;
          s.density = density;
          s.vertex_budget = vertex_budget;
          s.lloyd_iterations = lloyd_iterations;
          s.seed = seed;
          s.edge_length = edge_length;
          s.repair = repair;
          s.boundary = enum_from_name<BoundaryMode>(boundary, "boundary",
                                                    {{"EXACT", BoundaryMode::Exact}, {"UNIFORM", BoundaryMode::Uniform}});
          RegionMesh mesh;
          {
            py::gil_scoped_release release;
            mesh = mesh_region(r, s);
          }
          py::dict out;
          out["vertices"] = py::cast(mesh.vertices);
          out["triangles"] = py::cast(mesh.triangles);
          out["boundary_vertex_count"] = mesh.boundary_vertex_count;
          out["region_area"] = mesh.region_area;
          out["mesh_area"] = mesh.mesh_area;
          out["min_angle_degrees"] = mesh.min_angle_degrees;
          out["lloyd_energy"] = mesh.lloyd_energy;
          out["lloyd_iterations_run"] = mesh.lloyd_iterations_run;
          return out;
        },
        py::arg("loops"), py::arg("density") = 0.0, py::arg("vertex_budget") = 0,
        py::arg("lloyd_iterations") = 30, py::arg("seed") = 0, py::arg("edge_length") = 0.0,
        py::arg("repair") = false, py::arg("boundary") = "EXACT",
        "Thesis Algorithm 4: a triangle mesh of the region. Returns a dict with vertices (V, 2), "
        "triangles (F, 3), boundary_vertex_count, region_area, mesh_area, min_angle_degrees, "
        "lloyd_energy, lloyd_iterations_run.");

  m.def("region_boolean",
        [](const py::sequence& a, const py::sequence& b, const std::string& operation) {
          const Region ra = to_region(a), rb = to_region(b);
          const BooleanOperation op = enum_from_name<BooleanOperation>(operation, "operation",
                                                                       {{"UNION", BooleanOperation::Union},
                                                                        {"INTERSECTION", BooleanOperation::Intersection},
                                                                        {"DIFFERENCE", BooleanOperation::Difference}});
          Region out;
          {
            py::gil_scoped_release release;
            out = region_boolean(ra, rb, op);
          }
          return to_list(out);
        },
        py::arg("a"), py::arg("b"), py::arg("operation"),
        "UNION, INTERSECTION or DIFFERENCE of two regions, exactly; returns the result's loops.");

  m.def("filled_region",
        [](const py::sequence& loops, const std::string& rule, double tolerance) {
          const Region r = to_region(loops);
          const FillRule fill = enum_from_name<FillRule>(rule, "rule",
                                                         {{"NONZERO", FillRule::NonZero}, {"EVEN_ODD", FillRule::EvenOdd}});
          Region out;
          {
            py::gil_scoped_release release;
            out = filled_region(r, fill, tolerance);
          }
          return to_list(out);
        },
        py::arg("loops"), py::arg("rule") = "NONZERO", py::arg("tolerance") = 0.0,
        "The area any loops enclose (crossing themselves or each other, touching, doubling back) under the "
        "NONZERO or EVEN_ODD fill rule, as a valid region: simple loops, outer counter-clockwise, holes clockwise; "
        "a point where the area pinches is split, each side moved into its own side by at most 1e-6 of the extent. "
        "tolerance > 0 simplifies the result within that distance (unless that makes it invalid).");

  m.def("trace_alpha_contours",
        [](py::array_t<float, py::array::c_style | py::array::forcecast> alpha, float threshold, double tolerance,
           double min_area) {
          if (alpha.ndim() != 2) throw std::invalid_argument("alpha must be a 2D array (H, W)");
          if (!(min_area >= 0.0)) throw std::invalid_argument("min_area must be >= 0");
          const AlphaImage image = Eigen::Map<const AlphaImage>(alpha.data(), alpha.shape(0), alpha.shape(1));
          Region kept;
          {
            py::gil_scoped_release release;
            for (const Loop& loop : trace_alpha_contours(image, threshold)) {
              Loop simple = simplify_loop(loop, tolerance);
              if (simple.rows() >= 3 && std::abs(signed_area(simple)) > min_area) kept.push_back(std::move(simple));
            }
          }
          return to_list(kept);
        },
        py::arg("alpha"), py::arg("threshold") = 0.5f, py::arg("tolerance") = 0.5, py::arg("min_area") = 4.0,
        "Outline loops (pixel units) of the pixels with alpha >= threshold, simplified by "
        "Douglas-Peucker within tolerance px; loops enclosing min_area px² or less are dropped.");
}

}  // namespace livecanvas::python

#include "bind.h"
#include "converters.h"

#include "livecanvas/deformer.h"
#include "livecanvas/inverted_triangles.h"

#include <memory>

namespace livecanvas::python {

namespace {

HandleSets to_handles(const py::sequence& handles) {
  HandleSets out;
  for (std::size_t h = 0; h < handles.size(); ++h) {
    auto a = py::array_t<int, py::array::c_style | py::array::forcecast>::ensure(handles[h]);
    if (!a || a.ndim() != 1) throw std::invalid_argument("handle " + std::to_string(h) + " must be a 1D array of vertex indices");
    out.emplace_back(a.data(), a.data() + a.shape(0));
  }
  return out;
}

}  // namespace

void bind_deform(py::module_& m) {
  py::class_<DeformerData, std::shared_ptr<DeformerData>>(m, "Deformer",
      "One of the thesis's mesh deformers (ARAP, TPS, FEATURE), precomputed for a rest mesh and a set of handles.")
      .def(py::init([](const std::string& kind, const Points2& vertices, const Tris& triangles, const py::sequence& handles,
                       double tps_regularization, double feature_a, double feature_b, double feature_p,
                       bool feature_uniform_scale, const std::vector<std::pair<int, int>>& feature_lines,
                       bool fold_free, int fold_free_iterations, double fold_free_min_area) {
             const DeformerKind k = enum_from_name<DeformerKind>(
                 kind, "deformer", {{"ARAP", DeformerKind::Arap}, {"TPS", DeformerKind::Tps}, {"FEATURE", DeformerKind::Feature}});
             const HandleSets h = to_handles(handles);
             DeformerSettings s;
             s.tps_regularization = tps_regularization;
             s.feature.a = feature_a;
             s.feature.b = feature_b;
             s.feature.p = feature_p;
             s.feature.uniform_scale = feature_uniform_scale;
             s.feature_lines = feature_lines;
             s.arap.fold_free = fold_free;
             s.arap.max_iterations = fold_free_iterations;
             s.arap.min_area_ratio = fold_free_min_area;
             auto data = std::make_shared<DeformerData>();
             py::gil_scoped_release release;
             deformer_precompute(k, vertices, triangles, h, s, *data);
             return data;
           }),
           py::arg("kind"), py::arg("vertices"), py::arg("triangles"), py::arg("handles"),
           py::arg("tps_regularization") = 0.0, py::arg("feature_a") = 0.05, py::arg("feature_b") = 2.0,
           py::arg("feature_p") = 0.5, py::arg("feature_uniform_scale") = false,
           py::arg("feature_lines") = std::vector<std::pair<int, int>>{}, py::arg("fold_free") = false,
           py::arg("fold_free_iterations") = 200, py::arg("fold_free_min_area") = 0.25)
      .def("solve", [](const DeformerData& d, const Points2& targets) {
             Points2 U;
             {
               py::gil_scoped_release release;
               deformer_solve(d, targets, U);
             }
             return U;
           }, py::arg("targets"), "Deformed (V, 2) vertices from (C, 2) targets of the handle vertices, handle by handle.")
      .def("solve_transforms", [](const DeformerData& d, py::array_t<double, py::array::c_style | py::array::forcecast> t,
                                  py::object out, bool count_inverted) -> py::object {
             if (t.ndim() != 3 || t.shape(1) != 2 || t.shape(2) != 3) throw std::invalid_argument("transforms must have shape (H, 2, 3)");
             const HandleTransforms T = Eigen::Map<const HandleTransforms>(t.data(), 2 * t.shape(0), 3);
             if (count_inverted && out.is_none()) throw std::invalid_argument("count_inverted needs out=");
             if (out.is_none()) {
               Points2 U;
               {
                 py::gil_scoped_release release;
                 deformer_solve_transforms(d, T, U);
               }
               return py::cast(std::move(U));
             }
             // The per-frame path: x and y straight into the caller's float32 (V, 3) positions,
             // ready for foreach_set, with no fresh arrays (see SolveScratch in arap.cpp).
             auto a = py::array_t<float, py::array::c_style>::ensure(out);  // a copy unless out fits as it is
             if (!a || a.ptr() != out.ptr() || a.ndim() != 2 || a.shape(1) != 3 ||
                 a.shape(0) != d.rest.rows() || !a.writeable())
               throw std::invalid_argument("out must be a writable C-contiguous float32 array of shape (" +
                                           std::to_string(d.rest.rows()) + ", 3)");
             float* dst = a.mutable_data();
             int inverted = 0;
             {
               py::gil_scoped_release release;
               thread_local Points2 U;
               deformer_solve_transforms(d, T, U);
               // With the count, U takes back the float32 positions as written (what the shape
               // key holds), which it is made on.
               for (Eigen::Index i = 0; i < U.rows(); ++i) {
                 dst[3 * i] = static_cast<float>(U(i, 0));
                 dst[3 * i + 1] = static_cast<float>(U(i, 1));
                 if (count_inverted) U(i, 0) = dst[3 * i], U(i, 1) = dst[3 * i + 1];
               }
               if (count_inverted) inverted = count_inverted_triangles(d.rest_areas, U, d.triangles);
             }
             if (count_inverted) return py::make_tuple(out, inverted);
             return out;
           }, py::arg("transforms"), py::arg("out") = py::none(), py::arg("count_inverted") = false,
           "Deformed vertices from each handle's 2x3 affine map rest → now, shape (H, 2, 3): a new (V, 2) float64 "
           "array, or with out= x and y written into a float32 (V, 3) array (z left alone), which is returned. "
           "With out= and count_inverted=True, (out, n): n the triangles given at construction that those float32 "
           "positions turn inside out or collapse (as count_inverted_triangles counts them).")
      .def_property_readonly("vertex_count", [](const DeformerData& d) { return d.rest.rows(); })
      .def_property_readonly("handle_count", [](const DeformerData& d) { return d.layout.first.size() - 1; })
      .def_property_readonly("constrained", [](const DeformerData& d) { return d.layout.constrained; })
      .def_property_readonly("skipped_degenerate", [](const DeformerData& d) { return d.arap.skipped_degenerate; })
      .def_property_readonly("feature_lines", [](const DeformerData& d) { return d.feature_pairs; })
      .def_property_readonly("fold_free", [](const DeformerData& d) { return d.arap.settings.fold_free; });

  m.def("count_inverted_triangles", [](const Points2& rest, const Points2& deformed, const Tris& triangles, double min_fraction) {
          py::gil_scoped_release release;
          return count_inverted_triangles(rest, deformed, triangles, min_fraction);
        }, py::arg("rest"), py::arg("deformed"), py::arg("triangles"), py::arg("min_fraction") = 0.0,
        "How many triangles (F, 3) have a deformed signed area at most min_fraction of their rest one: with 0, "
        "those turned inside out or collapsed (rest and deformed are (V, 2)).");
  m.def("smallest_area_ratio", [](const Points2& rest, const Points2& deformed, const Tris& triangles) {
          py::gil_scoped_release release;
          return smallest_area_ratio(rest, deformed, triangles);
        }, py::arg("rest"), py::arg("deformed"), py::arg("triangles"),
        "The smallest deformed / rest signed-area ratio over the triangles: negative when one is inside out.");
}

}  // namespace livecanvas::python

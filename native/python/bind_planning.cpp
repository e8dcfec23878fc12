#include "bind.h"
#include "converters.h"

#include "livecanvas/bilinear_samples.h"
#include "livecanvas/mosaic_tiles.h"
#include "livecanvas/painterly_strokes.h"
#include "livecanvas/smooth_strokes.h"
#include "livecanvas/weighted_voronoi_stipples.h"

namespace livecanvas::python {

namespace {

// A reference image (H, W, 4) and its optional (H, W) mask, as the planners take them.
struct Reference {
  const float* rgba;
  int width, height;
  const float* mask;
  Image mask_array;  // keeps mask alive
};

Reference reference_of(const Image& reference, const py::object& mask) {
  check_image(reference, "the reference");
  Reference r;
  r.rgba = reference.data();
  r.width = static_cast<int>(reference.shape(1));
  r.height = static_cast<int>(reference.shape(0));
  r.mask = optional_mask(mask, reference, r.mask_array);
  return r;
}

}  // namespace

void bind_planning(py::module_& m) {
  m.def("bilinear_samples",
        [](const Image& image, const Points2& uv, int threads) {
          check_image(image, "the image");
          if (image.shape(0) > kMaxBilinearSide || image.shape(1) > kMaxBilinearSide)
            throw std::invalid_argument("bilinear samples: image size must be in [1, 1048576] per side, got " +
                                        std::to_string(image.shape(1)) + " by " + std::to_string(image.shape(0)));
          Samples4 out;
          {
            py::gil_scoped_release release;
            out = bilinear_samples(image.data(), static_cast<int>(image.shape(1)), static_cast<int>(image.shape(0)), uv,
                                   threads);
          }
          return out;
        },
        py::arg("image"), py::arg("uv"), py::arg("threads") = 0,
        "Bilinear samples (N, 4) float32 of an image (H, W, 4), row 0 at the bottom, at texture coordinates "
        "uv (N, 2): (0, 0) its bottom-left corner, (1, 1) its top-right, the edge pixels extended beyond; "
        "the bits of core/references.py sample_image_bilinear, on threads (0 = all cores).");
  m.def("weighted_voronoi_stipples",
        [](py::array_t<float, py::array::c_style | py::array::forcecast> density, int count, int iterations,
           std::uint64_t seed) {
          if (density.ndim() != 2) throw std::invalid_argument("density must be a 2D float32 array (H, W)");
          StippleSettings s;
          s.iterations = iterations;
          s.seed = seed;
          StippleResult r;
          {
            py::gil_scoped_release release;
            r = weighted_voronoi_stipples(density.data(), static_cast<int>(density.shape(1)),
                                          static_cast<int>(density.shape(0)), count, s);
          }
          py::dict d;
          d["points"] = py::cast(std::move(r.points));
          d["mass"] = py::cast(std::move(r.mass));
          d["energy"] = py::cast(r.energy);
          d["iterations_run"] = r.iterations_run;
          return d;
        },
        py::arg("density"), py::arg("count"), py::arg("iterations") = 30, py::arg("seed") = 1,
        "Weighted Voronoi stippling (Secord 2002) of a darkness image (H, W), row 0 at the bottom: "
        "{'points': (N, 2) px, 'mass': (N,), 'energy': [per iteration], 'iterations_run'}.");
  m.def("painterly_strokes",
        [](const Image& reference, const py::object& mask, const std::vector<double>& brush_radii, double threshold,
           double blur_factor, double grid_factor, int min_length, int max_length, double curvature_filter,
           std::uint64_t seed, int threads) {
          const Reference ref = reference_of(reference, mask);
          PainterlySettings s;
          s.brush_radii = brush_radii;
          s.threshold = threshold;
          s.blur_factor = blur_factor;
          s.grid_factor = grid_factor;
          s.min_length = min_length;
          s.max_length = max_length;
          s.curvature_filter = curvature_filter;
          s.seed = seed;
          s.threads = threads;
          PainterlyStrokes r;
          {
            py::gil_scoped_release release;
            r = painterly_strokes(ref.rgba, ref.width, ref.height, ref.mask, s);
          }
          py::dict d;
          d["points"] = py::cast(std::move(r.points));
          d["first"] = py::cast(r.first);
          d["radius"] = py::cast(std::move(r.radius));
          d["colors"] = py::cast(std::move(r.colors));
          d["layer"] = py::cast(r.layer);
          return d;
        },
        py::arg("reference"), py::arg("mask") = py::none(), py::arg("brush_radii") = std::vector<double>{8, 4, 2},
        py::arg("threshold") = 0.1, py::arg("blur_factor") = 1.0, py::arg("grid_factor") = 1.0,
        py::arg("min_length") = 4, py::arg("max_length") = 16, py::arg("curvature_filter") = 1.0, py::arg("seed") = 1,
        py::arg("threads") = 0,
        "Hertzmann 1998 curved-stroke planning on a reference (H, W, 4) (straight linear RGBA, row 0 at the bottom): "
        "{'points', 'first', 'radius', 'colors', 'layer'}, px; the same plan on any number of threads (0 = all cores).");
  m.def("smooth_stroke", [](const Points2& controls, int samples) { return smooth_stroke(controls, samples); },
        py::arg("controls"), py::arg("samples_per_segment"), "Catmull–Rom resampling through a stroke's control points.");
  m.def("smooth_strokes",
        // Eigen::Ref: float64 C-ordered arrays (what the styles pass) are read in place, others copied.
        [](const Eigen::Ref<const Points2>& points, const Eigen::Ref<const Eigen::VectorXd>& widths,
           const py::object& first_in, int samples, int threads) {
          const std::vector<int> first = to_offsets(first_in, "first");
          SmoothedStrokes r;
          {
            py::gil_scoped_release release;
            r = smooth_strokes(points, widths, first, samples, threads);
          }
          return py::make_tuple(std::move(r.points), std::move(r.widths),
                                py::array_t<int>(static_cast<py::ssize_t>(r.first.size()), r.first.data()));
        },
        py::arg("points"), py::arg("widths"), py::arg("first"), py::arg("samples_per_segment"), py::arg("threads") = 0,
        "Catmull-Rom curves through many strokes' control points, ends clamped, widths linear: "
        "(points (Q, 2), widths (Q,), first (S + 1,) int32), as core/strokes.py smooth_strokes; threads 0 = all "
        "cores (within a ThreadLimit), the same curves on any count.");
  m.def("mosaic_tiles",
        [](const Image& reference, const py::object& mask, double tile_size, int iterations, double edge_threshold,
           std::uint64_t seed, int threads) {
          const Reference ref = reference_of(reference, mask);
          MosaicSettings s;
          s.tile_size = tile_size;
          s.iterations = iterations;
          s.edge_threshold = edge_threshold;
          s.seed = seed;
          s.threads = threads;
          MosaicTiles r;
          {
            py::gil_scoped_release release;
            r = mosaic_tiles(ref.rgba, ref.width, ref.height, ref.mask, s);
          }
          py::dict d;
          d["centers"] = py::cast(std::move(r.centers));
          d["angles"] = py::cast(std::move(r.angles));
          d["colors"] = py::cast(std::move(r.colors));
          d["energy"] = py::cast(r.energy);
          return d;
        },
        py::arg("reference"), py::arg("mask") = py::none(), py::arg("tile_size") = 8.0, py::arg("iterations") = 20,
        py::arg("edge_threshold") = 0.1, py::arg("seed") = 1, py::arg("threads") = 0,
        "Hausner 2001 mosaic tiles on a reference (H, W, 4): {'centers' (N, 2) px, 'angles' (N,), 'colors', 'energy'}; "
        "the same tiles on any number of threads (0 = all cores).");
}

}  // namespace livecanvas::python

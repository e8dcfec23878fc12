#include "bind.h"
#include "converters.h"

#include "livecanvas/intelligent_scissors.h"

#include <memory>
#include <mutex>
#include <string>

namespace livecanvas::python {

namespace {

// A grey image from (H, W) or (H, W, C): colour is reduced to its Rec. 709 luminance
// (0.2126 R + 0.7152 G + 0.0722 B), the weights for Blender's linear RGB; alpha, the last of
// 2 or 4 channels, is ignored. One grey value per pixel keeps the features 4 bytes per pixel
// whatever the channels, and luminance is what a person sees as an edge. Any numeric dtype
// (uint8 too) is converted to float32 first, so values keep their own scale (0 … 255 works as
// well as 0 … 1: the features only depend on ratios).
ScissorsGrey grey_of(const py::array& image) {
  auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(image);
  if (!a) throw std::invalid_argument("the scissors image must be a numeric array (H, W) or (H, W, C)");
  const std::string shape = a.ndim() == 3 ? "(" + std::to_string(a.shape(0)) + ", " + std::to_string(a.shape(1)) +
                                                ", " + std::to_string(a.shape(2)) + ")"
                                          : std::to_string(a.ndim()) + " dimension(s)";
  if (a.ndim() != 2 && !(a.ndim() == 3 && a.shape(2) >= 1 && a.shape(2) <= 4)) {
    throw std::invalid_argument("the scissors image must be an array (H, W) or (H, W, C) with C of 1 to 4, not " +
                                shape);
  }
  const Eigen::Index h = a.shape(0), w = a.shape(1), channels = a.ndim() == 3 ? a.shape(2) : 1;
  ScissorsGrey grey(h, w);
  const float* in = a.data();
  float* out = grey.data();
  {
    py::gil_scoped_release release;
    const Eigen::Index n = h * w;
    if (channels <= 2) {
      for (Eigen::Index k = 0; k < n; ++k) out[k] = in[k * channels];
    } else {
      for (Eigen::Index k = 0; k < n; ++k) {
        const float* p = in + k * channels;
        out[k] = 0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2];
      }
    }
  }
  return grey;
}

// The live search with a lock: the GIL is released while it runs, and two Python threads
// extending one search at once would otherwise race on its arrays.
struct LiveSearch {
  std::shared_ptr<ScissorsImage> image;  // keeps the features alive
  std::unique_ptr<ScissorsSearch> search;
  std::mutex mutex;
};

Eigen::RowVector2d point_of(const py::object& p, const char* what) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(p);
  if (!a || a.size() != 2 || a.ndim() != 1) throw std::invalid_argument(std::string(what) + " must be a point (x, y)");
  return Eigen::RowVector2d(a.data()[0], a.data()[1]);
}

Points2 seeds_of(const py::object& seeds) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(seeds);
  if (!a || a.ndim() != 2 || a.shape(1) != 2) throw std::invalid_argument("seeds must be an array (S, 2) of points (x, y)");
  return Eigen::Map<const Points2>(a.data(), a.shape(0), 2);
}

}  // namespace

void bind_scissors(py::module_& m) {
  using ImagePtr = std::shared_ptr<ScissorsImage>;  // never changed after construction
  {
    const ScissorsSettings line = scissors_line_settings();
    m.attr("SCISSORS_LINE_WEIGHTS") = py::make_tuple(line.zero_crossing_weight, line.direction_weight,
                                                    line.magnitude_weight, line.darkness_weight);
  }
  py::class_<ScissorsImage, std::shared_ptr<ScissorsImage>>(
      m, "ScissorsImage",
      "Intelligent scissors (Mortensen–Barrett) features of one image, shared by all seeds. Points are (x, y) in "
      "pixels, x = column, y = row from the BOTTOM (row 0 of the array is the bottom row, as Blender stores "
      "pixels); pixel (c, r) covers [c, c+1] × [r, r+1] and paths run through pixel centres (c + 0.5, r + 0.5).")
      .def(py::init([](const py::array& image, const std::vector<double>& weights, double min_edge_gradient) {
             if (weights.size() != 3 && weights.size() != 4)
               throw std::invalid_argument("weights must be (zero_crossing, direction, magnitude[, darkness])");
             ScissorsSettings s;
             s.zero_crossing_weight = weights[0];
             s.direction_weight = weights[1];
             s.magnitude_weight = weights[2];
             s.darkness_weight = weights.size() == 4 ? weights[3] : 0.0;
             s.min_edge_gradient = min_edge_gradient;
             ScissorsGrey grey = grey_of(image);
             py::gil_scoped_release release;
             return std::make_shared<ScissorsImage>(scissors_precompute(grey, s));
           }),
           py::arg("image"), py::arg("weights") = std::vector<double>{0.43, 0.43, 0.14},
           py::arg("min_edge_gradient") = 0.05,
           "From a grey (H, W) or colour (H, W, C) image, row 0 at the bottom (colour: its Rec. 709 luminance; "
           "alpha ignored). weights = (zero_crossing, direction, magnitude[, darkness]), >= 0, not all 0 "
           "(SCISSORS_LINE_WEIGHTS traces dark lines along their middle); a Laplacian "
           "zero-crossing counts where the gradient is at least min_edge_gradient × the largest.")
      .def_readonly("width", &ScissorsImage::width)
      .def_readonly("height", &ScissorsImage::height)
      .def("link_cost", [](const ScissorsImage& s, int x, int y, int dx, int dy) {
             if (x < 0 || y < 0 || x >= s.width || y >= s.height || x + dx < 0 || y + dy < 0 || x + dx >= s.width ||
                 y + dy >= s.height)
               throw std::invalid_argument("the link leaves the image");
             return s.link_cost(x, y, dx, dy);
           },
           py::arg("x"), py::arg("y"), py::arg("dx"), py::arg("dy"),
           "The quantised cost (0 … 256) of the link from pixel (x, y) to its neighbour (x + dx, y + dy).");

  py::class_<ScissorsMap>(m, "ScissorsMap", "Cheapest paths from one seed to every pixel.")
      .def_readonly("width", &ScissorsMap::width)
      .def_readonly("height", &ScissorsMap::height)
      .def_property_readonly("cost", [](const ScissorsMap& map) { return map.cost; },
                             "(H, W) uint32: the cost of the cheapest path from the seed, row 0 at the bottom (a copy).")
      .def("path_to",
           [](const ScissorsMap& map, const py::object& target) { return scissors_path(map, point_of(target, "target")); },
           py::arg("target"), "(P, 2) float64 pixel centres from the seed to target (x, y).");
  m.def("scissors_map",
        [](const ImagePtr& image, const py::object& seed) {
          const Eigen::RowVector2d s = point_of(seed, "seed");
          py::gil_scoped_release release;
          return scissors_map(*image, s);
        },
        py::arg("scissors_image").none(false), py::arg("seed"),
        "The whole-image ScissorsMap from seed (x, y), pixels, y up from the bottom row.");

  py::class_<LiveSearch>(m, "ScissorsSearch",
                         "The live tool's search from one seed: path_to extends it only until the target is settled "
                         "and keeps its state for the next call.")
      .def(py::init([](const ImagePtr& image, const py::object& seed) {
             auto live = std::make_unique<LiveSearch>();
             live->image = image;
             const Eigen::RowVector2d s = point_of(seed, "seed");
             py::gil_scoped_release release;
             live->search = std::make_unique<ScissorsSearch>(*image, s);
             return live;
           }),
           py::arg("scissors_image").none(false), py::arg("seed"), "seed (x, y) in pixels, y up from the bottom row.")
      .def("path_to",
           [](LiveSearch& live, const py::object& target) {
             const Eigen::RowVector2d t = point_of(target, "target");
             Points2 path;
             {
               py::gil_scoped_release release;
               std::lock_guard<std::mutex> lock(live.mutex);
               path = live.search->path_to(t);
             }
             return path;
           },
           py::arg("target"),
           "(P, 2) float64 pixel centres (c + 0.5, r + 0.5) from the seed to target (x, y), each an 8-neighbour of "
           "the last; extends the search as needed.")
      .def("is_settled",
           [](LiveSearch& live, const py::object& target) {
             std::lock_guard<std::mutex> lock(live.mutex);
             return live.search->is_settled(point_of(target, "target"));
           },
           py::arg("target"))
      .def_property_readonly("settled_count", [](LiveSearch& live) {
        std::lock_guard<std::mutex> lock(live.mutex);
        return live.search->settled_count();
      });

  m.def("scissors_loop",
        [](const ImagePtr& image, const py::object& seeds) {
          const Points2 s = seeds_of(seeds);
          py::gil_scoped_release release;
          return scissors_loop(*image, s);
        },
        py::arg("scissors_image").none(false), py::arg("seeds"),
        "The closed boundary seed 0 → seed 1 → … → seed 0 along the cheapest paths: (P, 2) float64 pixel centres, "
        "the first point not repeated at the end. seeds (S, 2) (x, y) in pixels, y up from the bottom row; needs "
        "at least 2 seeds in different pixels (use 3 or more for an outline).");
}

}  // namespace livecanvas::python

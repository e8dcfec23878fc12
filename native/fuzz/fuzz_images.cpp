// Everything that reads a picture: alpha tracing (Mesh from Image), the intelligent scissors,
// the mosaic and painterly planners (with the box blur of the latter's wide brushes and the
// smoothing its strokes get every frame) and the weighted Voronoi stipples, on small images of
// arbitrary pixels (NaN, negative and huge values included) with arbitrary settings.
#include "fuzz_input.h"
#include "livecanvas/box_gaussian_blur.h"
#include "livecanvas/intelligent_scissors.h"
#include "livecanvas/mosaic_tiles.h"
#include "livecanvas/painterly_strokes.h"
#include "livecanvas/smooth_strokes.h"
#include "livecanvas/trace_alpha_contours.h"
#include "livecanvas/weighted_voronoi_stipples.h"

#include <vector>

using namespace livecanvas;

namespace {

float pixel(fuzz::Input& in) { return in.byte() < 240 ? in.unit() : static_cast<float>(in.number(4.0)); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Input in(data, size);
  const int what = in.range(0, 4);
  const int w = in.range(0, 40), h = in.range(0, 40);
  std::vector<float> rgba(static_cast<std::size_t>(w) * h * 4), grey(static_cast<std::size_t>(w) * h);
  for (auto& v : grey) v = pixel(in);
  for (std::size_t i = 0; i < grey.size(); ++i)
    for (int k = 0; k < 4; ++k) rgba[4 * i + k] = k == 3 ? (in.flag() ? 1.0f : pixel(in)) : grey[i];
  std::vector<float> mask;
  if (in.flag()) {
    mask.resize(grey.size());
    for (auto& m : mask) m = pixel(in);
  }
  const float* mask_ptr = mask.empty() ? nullptr : mask.data();
  switch (what) {
    case 0: {
      const AlphaImage alpha = Eigen::Map<const AlphaImage>(grey.data(), h, w);
      fuzz::expect_clean([&] {
        const Region r = trace_alpha_contours(alpha, static_cast<float>(in.number(1.0)));
        for (const Loop& loop : r) simplify_loop(loop, in.number(2.0));
      });
      break;
    }
    case 1: {
      ScissorsSettings s = in.flag() ? scissors_line_settings() : ScissorsSettings{};
      if (in.flag()) s.min_edge_gradient = in.number(1.0);
      const ScissorsGrey g = Eigen::Map<const ScissorsGrey>(grey.data(), h, w);
      fuzz::expect_clean([&] {
        const ScissorsImage image = scissors_precompute(g, s);
        const Eigen::RowVector2d seed(in.number(24.0) + 20, in.number(24.0) + 20);
        ScissorsSearch search(image, seed);
        for (int k = in.range(0, 3); k > 0; --k) search.path_to(Eigen::RowVector2d(in.number(24.0) + 20, in.number(24.0) + 20));
        const ScissorsMap map = scissors_map(image, seed);
        scissors_path(map, Eigen::RowVector2d(in.number(24.0) + 20, in.number(24.0) + 20));
        scissors_loop(image, in.points(in.range(0, 5), 24.0).array() + 20.0);
      });
      break;
    }
    case 2: {
      MosaicSettings s;
      s.tile_size = in.number(8.0);
      s.iterations = in.range(-1, 5);
      s.edge_threshold = in.number(1.0);
      s.seed = in.byte();
      s.threads = in.range(-1, 3);
      fuzz::expect_clean([&] { mosaic_tiles(rgba.empty() ? nullptr : rgba.data(), w, h, mask_ptr, s); });
      fuzz::expect_clean([&] { mosaic_edge_pixels(rgba.empty() ? nullptr : rgba.data(), w, h, mask_ptr, in.number(1.0)); });
      break;
    }
    case 3: {
      PainterlySettings s;
      s.brush_radii.clear();
      for (int k = in.range(0, 4); k > 0; --k) s.brush_radii.push_back(in.number(8.0));
      s.threshold = in.number(1.0);
      s.blur_factor = in.number(2.0);
      s.grid_factor = in.number(2.0);
      s.min_length = in.range(-1, 6);
      s.max_length = in.range(-1, 12);
      s.curvature_filter = in.number(1.0);
      s.threads = in.range(-1, 3);
      fuzz::expect_clean([&] {
        const PainterlyStrokes p = painterly_strokes(rgba.empty() ? nullptr : rgba.data(), w, h, mask_ptr, s);
        (void)p;
      });
      fuzz::expect_clean([&] { smooth_stroke(in.points(in.range(0, 8)), in.range(-1, 6)); });
      // Many strokes at once, on -1 to 3 threads: offsets, widths and samples of any kind.
      fuzz::expect_clean([&] {
        const Points2 points = in.points(in.range(0, 24));
        Eigen::VectorXd widths(in.flag() ? points.rows() : in.range(0, 24));
        for (Eigen::Index i = 0; i < widths.size(); ++i) widths(i) = in.number(8.0);
        std::vector<int> first{in.flag() ? 0 : in.range(-1, 2)};
        for (int k = in.range(0, 6); k > 0; --k) first.push_back(first.back() + in.range(-1, 6));
        if (in.flag()) first.push_back(static_cast<int>(points.rows()));
        const SmoothedStrokes s = smooth_strokes(points, widths, first, in.range(-1, 4), in.range(-1, 3));
        (void)s;
      });
      // The blur of the wide brushes on its own, at any σ, with 0 to 4 of the 4 channels read.
      fuzz::expect_clean([&] {
        std::vector<float> pixels = rgba;
        box_gaussian_blur(pixels.empty() ? nullptr : pixels.data(), w, h, in.range(0, 4), in.number(64.0),
                          in.range(-1, 3));
      });
      break;
    }
    default: {
      StippleSettings s;
      s.iterations = in.range(-1, 6);
      s.seed = in.byte();
      s.stop_when_moved_below = in.flag() ? in.number(1.0) : 0.0;
      fuzz::expect_clean([&] { weighted_voronoi_stipples(grey.empty() ? nullptr : grey.data(), w, h, in.range(-1, 200), s); });
      fuzz::expect_clean([&] {
        relax_weighted_voronoi(grey.empty() ? nullptr : grey.data(), w, h, in.points(in.range(0, 30), 30.0), s);
      });
      break;
    }
  }
  return 0;
}

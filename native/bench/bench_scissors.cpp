// Intelligent scissors (thesis §4.2), the two costs a user feels:
//   BM_scissors_map_4k      from a 3840 by 2160 grey image to the whole cheapest-path map from
//                           one seed: the features (scissors_precompute) and Dijkstra over every
//                           pixel (scissors_map), as OpenCV's IntelligentScissorsMB applyImage +
//                           buildMap do; scripts/bench_scissors.py times that peer on the same
//                           kind of image.
//   BM_scissors_live_1080p  one mouse move of the live tool on a 1920 by 1080 image whose
//                           features are ready: a fresh ScissorsSearch extended to a cursor about
//                           300 px from the seed, and the path back. The target is <= 16 ms (a
//                           60 Hz frame).
// Both images are light, noisy backgrounds with dark antialiased discs and boxes, the same on
// every run.
#include "livecanvas/deterministic_random.h"
#include "livecanvas/intelligent_scissors.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>

using namespace livecanvas;

namespace {

ScissorsGrey shapes_image(int w, int h) {
  ScissorsGrey g(h, w);
  DeterministicRandom random(2024);
  for (Eigen::Index k = 0; k < g.size(); ++k) g.data()[k] = static_cast<float>(0.75 + random.uniform(-0.05, 0.05));
  // Shapes sized relative to the image: discs (cx, cy, r) and boxes (x0, y0, x1, y1).
  const double discs[3][3] = {{0.3, 0.5, 0.2}, {0.7, 0.35, 0.12}, {0.75, 0.75, 0.08}};
  const double boxes[2][4] = {{0.05, 0.05, 0.2, 0.3}, {0.5, 0.6, 0.62, 0.9}};
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const double x = c + 0.5, y = r + 0.5;
      double cover = 0.0;  // the antialiased coverage: clamp(signed distance inside + 0.5)
      for (const auto& d : discs) cover = std::max(cover, d[2] * h + 0.5 - std::hypot(x - d[0] * w, y - d[1] * h));
      for (const auto& b : boxes) {
        const double inside = std::min(std::min(x - b[0] * w, b[2] * w - x), std::min(y - b[1] * h, b[3] * h - y));
        cover = std::max(cover, inside + 0.5);
      }
      g(r, c) -= static_cast<float>(0.5 * std::clamp(cover, 0.0, 1.0));
    }
  return g;
}

}  // namespace

static void BM_scissors_map_4k(benchmark::State& state) {
  static const ScissorsGrey grey = shapes_image(3840, 2160);
  const Eigen::RowVector2d seed(0.3 * 3840 + 0.2 * 2160, 0.5 * 2160);  // on the big disc's edge
  for (auto _ : state) {
    const ScissorsImage image = scissors_precompute(grey);
    const ScissorsMap map = scissors_map(image, seed);
    benchmark::DoNotOptimize(map.cost.data());
  }
  state.counters["bytes_per_pixel"] = 4 + 5;  // the features, then the map
}
BENCHMARK(BM_scissors_map_4k)->Unit(benchmark::kMillisecond);

static void BM_scissors_live_1080p(benchmark::State& state) {
  static const ScissorsGrey grey = shapes_image(1920, 1080);
  static const ScissorsImage image = scissors_precompute(grey);
  // A seed on the big disc's edge (radius 216 px) and a cursor 300 px away along it.
  const double cx = 0.3 * 1920, cy = 0.5 * 1080, r = 0.2 * 1080;
  const double t = 2.0 * std::asin(300.0 / (2.0 * r));
  const Eigen::RowVector2d seed(cx + r, cy), cursor(cx + r * std::cos(t), cy + r * std::sin(t));
  std::int64_t settled = 0, points = 0;
  for (auto _ : state) {
    ScissorsSearch search(image, seed);
    const Points2 path = search.path_to(cursor);
    benchmark::DoNotOptimize(path.data());
    settled = search.settled_count();
    points = path.rows();
  }
  state.counters["settled_pixels"] = static_cast<double>(settled);
  state.counters["path_points"] = static_cast<double>(points);
}
BENCHMARK(BM_scissors_live_1080p)->Unit(benchmark::kMillisecond);

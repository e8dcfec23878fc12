// stipple_lloyd_1mpx_20k: one weighted Voronoi stippling Lloyd iteration (the Delaunay
// triangulation of the stipples, kept from the last iteration and flipped back to Delaunay;
// the exact row-span integration of every cell; the move to the centroids) on a 1000 by 1000
// density with 20k stipples, as StippleRelaxation::step and relax_weighted_voronoi run it.
// scripts/run_bench.py reads BM_stipple_lloyd_1mpx_20k's real_time in ms; the target is
// >= 40 iterations per second on the 2-core VM (<= 25 ms). BM_stipple_cells_1mpx_20k is the
// same diagram built from scratch (weighted_voronoi_cells: checks the density, sorts, builds
// the triangulation anew), for comparison.
#include "livecanvas/weighted_voronoi_stipples.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

using namespace livecanvas;

namespace {

constexpr int kSize = 1000, kStipples = 20000;

// A smooth picture: a left-to-right gradient and three radial blobs.
const std::vector<float>& smooth_density() {
  static const std::vector<float> d = [] {
    std::vector<float> out(static_cast<std::size_t>(kSize) * kSize);
    const double blobs[3][3] = {{0.3, 0.6, 0.015}, {0.7, 0.3, 0.03}, {0.55, 0.8, 0.005}};  // centre, size
    for (int j = 0; j < kSize; ++j) {
      for (int i = 0; i < kSize; ++i) {
        const double x = (i + 0.5) / kSize, y = (j + 0.5) / kSize;
        double v = 0.05 + 0.3 * x;
        for (const auto& b : blobs) v += std::exp(-((x - b[0]) * (x - b[0]) + (y - b[1]) * (y - b[1])) / b[2]);
        out[static_cast<std::size_t>(j) * kSize + i] = static_cast<float>(v);
      }
    }
    return out;
  }();
  return d;
}

// Sampled stipples after a few iterations, as a relaxation in progress looks.
const Points2& prepared_points() {
  static const Points2 p = [] {
    StippleSettings s;
    s.iterations = 3;
    return weighted_voronoi_stipples(smooth_density().data(), kSize, kSize, kStipples, s).points;
  }();
  return p;
}

}  // namespace

static void BM_stipple_lloyd_1mpx_20k(benchmark::State& state) {
  StippleRelaxation relaxation(smooth_density().data(), kSize, kSize, prepared_points());
  relaxation.step();  // the first step builds the triangulation; the loop times the later ones
  double moved = 0.0;
  for (auto _ : state) {
    moved = relaxation.step();
    benchmark::DoNotOptimize(moved);
  }
  state.counters["iterations_per_second"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["max_move_px"] = moved;
}
BENCHMARK(BM_stipple_lloyd_1mpx_20k)->Unit(benchmark::kMillisecond);

static void BM_stipple_cells_1mpx_20k(benchmark::State& state) {
  Points2 points = prepared_points();
  for (auto _ : state) {
    StippleCells cells = weighted_voronoi_cells(smooth_density().data(), kSize, kSize, points);
    points = std::move(cells.centroids);
    benchmark::DoNotOptimize(points.data());
  }
  state.counters["iterations_per_second"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_stipple_cells_1mpx_20k)->Unit(benchmark::kMillisecond);

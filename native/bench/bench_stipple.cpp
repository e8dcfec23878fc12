// stipple_lloyd_1mpx_20k: one weighted Voronoi stippling Lloyd iteration (Delaunay
// triangulation of the stipples, exact row-span integration of every cell, the move to the
// centroids) on a 1000 by 1000 density with 20k stipples. scripts/run_bench.py reads
// BM_stipple_lloyd_1mpx_20k's real_time in ms; the target is >= 40 iterations per second on
// the 2-core VM, i.e. <= 25 ms.
#include "livecanvas/weighted_voronoi_stipples.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

using namespace livecanvas;

namespace {

// A smooth picture: a left-to-right gradient and three radial blobs.
std::vector<float> smooth_density(int w, int h) {
  std::vector<float> d(static_cast<std::size_t>(w) * h);
  const double blobs[3][3] = {{0.3, 0.6, 0.015}, {0.7, 0.3, 0.03}, {0.55, 0.8, 0.005}};  // centre, size
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const double x = (i + 0.5) / w, y = (j + 0.5) / h;
      double v = 0.05 + 0.3 * x;
      for (const auto& b : blobs) v += std::exp(-((x - b[0]) * (x - b[0]) + (y - b[1]) * (y - b[1])) / b[2]);
      d[static_cast<std::size_t>(j) * w + i] = static_cast<float>(v);
    }
  }
  return d;
}

}  // namespace

static void BM_stipple_lloyd_1mpx_20k(benchmark::State& state) {
  const int w = 1000, h = 1000;
  const std::vector<float> d = smooth_density(w, h);
  // Prepared outside the timing: sampled stipples after a few iterations, as a relaxation
  // in progress looks.
  StippleSettings s;
  s.iterations = 3;
  StipplePoints points = weighted_voronoi_stipples(d.data(), w, h, 20000, s).points;
  double energy = 0.0;
  for (auto _ : state) {
    StippleCells cells = weighted_voronoi_cells(d.data(), w, h, points);
    points = std::move(cells.centroids);  // the move: the next iteration starts from here
    energy = cells.energy;
    benchmark::DoNotOptimize(points.data());
  }
  state.counters["iterations_per_second"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                               benchmark::Counter::kIsRate);
  state.counters["energy"] = energy;
}
BENCHMARK(BM_stipple_lloyd_1mpx_20k)->Unit(benchmark::kMillisecond);

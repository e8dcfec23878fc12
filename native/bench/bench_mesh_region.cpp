// Native timings of region meshing (the Blender-side bench compares against
// mathutils.geometry.delaunay_2d_cdt in one Blender process; see scripts/bench_blender.py).
#include "livecanvas/mesh_region.h"

#include <benchmark/benchmark.h>
#include <cmath>

using namespace livecanvas;

namespace {
Loop disc(int n) {
  Loop l(n, 2);
  for (int i = 0; i < n; ++i) l.row(i) << 100 * std::cos(2 * M_PI * i / n), 100 * std::sin(2 * M_PI * i / n);
  return l;
}
}  // namespace

static void BM_mesh_region(benchmark::State& state) {
  MeshRegionSettings s;
  s.vertex_budget = state.range(0);
  s.lloyd_iterations = static_cast<int>(state.range(1));
  const Region r = {disc(256)};
  double angle = 0.0;
  for (auto _ : state) {
    RegionMesh m = mesh_region(r, s);
    angle = m.min_angle_degrees;
    benchmark::DoNotOptimize(m.vertices.data());
  }
  state.counters["min_angle_deg"] = angle;
}
BENCHMARK(BM_mesh_region)->Args({10000, 0})->Args({10000, 10})->Args({10000, 30})->Args({10000, 100})->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();

// Native per-frame and precompute cost of the three deformers on a 10 x 2 bar (the Blender-side
// bench compares the whole frame, Blender included, with the Laplacian Deform modifier).
#include "livecanvas/deformer.h"
#include "livecanvas/mesh_region.h"

#include <benchmark/benchmark.h>

using namespace livecanvas;

namespace {

struct Setup {
  Points2 V;
  Triangles3 F;
  HandleSets handles{2};
  HandleTransforms T;
};

const Setup& bar(int vertices) {
  static std::map<int, Setup> cache;
  auto it = cache.find(vertices);
  if (it != cache.end()) return it->second;
  MeshRegionSettings s;
  s.vertex_budget = vertices;
  s.lloyd_iterations = 10;
  Loop rect(4, 2);
  rect << 0, 0, 10, 0, 10, 2, 0, 2;
  const RegionMesh m = mesh_region({rect}, s);
  Setup out{m.vertices, m.triangles};
  for (Eigen::Index i = 0; i < out.V.rows(); ++i) {
    if (out.V(i, 0) < 0.25) out.handles[0].push_back(static_cast<int>(i));
    if (out.V(i, 0) > 9.75) out.handles[1].push_back(static_cast<int>(i));
  }
  out.T.resize(4, 3);
  out.T << 1, 0, 0, 0, 1, 0, 1, 0, 0.5, 0, 1, 0.2;
  return cache.emplace(vertices, out).first->second;
}

void precompute(benchmark::State& state, DeformerKind kind) {
  const Setup& s = bar(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    DeformerData d;
    deformer_precompute(kind, s.V, s.F, s.handles, {}, d);
    benchmark::DoNotOptimize(d.rest.data());
  }
}

void solve(benchmark::State& state, DeformerKind kind) {
  const Setup& s = bar(static_cast<int>(state.range(0)));
  DeformerData d;
  deformer_precompute(kind, s.V, s.F, s.handles, {}, d);
  Points2 U;
  for (auto _ : state) {
    deformer_solve_transforms(d, s.T, U);
    benchmark::DoNotOptimize(U.data());
  }
}

}  // namespace

static void BM_arap_precompute(benchmark::State& s) { precompute(s, DeformerKind::Arap); }
static void BM_arap_solve(benchmark::State& s) { solve(s, DeformerKind::Arap); }
static void BM_tps_solve(benchmark::State& s) { solve(s, DeformerKind::Tps); }
static void BM_feature_solve(benchmark::State& s) { solve(s, DeformerKind::Feature); }
BENCHMARK(BM_arap_precompute)->Arg(10000)->Arg(40000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_arap_solve)->Arg(10000)->Arg(40000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_tps_solve)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_feature_solve)->Arg(10000)->Unit(benchmark::kMillisecond);

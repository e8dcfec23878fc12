// Native per-frame and precompute cost of the three deformers on a 10 x 2 bar (the Blender-side
// bench compares the whole frame, Blender included, with the Laplacian Deform modifier).
#include "livecanvas/deformer.h"
#include "livecanvas/inverted_triangles.h"
#include "livecanvas/mesh_region.h"

#include <benchmark/benchmark.h>
#include <cmath>
#include <map>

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

// The fold test's blob (tests/test_arap_fold_free.cpp) at a bench size, its three patches of
// radius 0.25 and the bent-joint end pose: two-step ARAP turns triangles over here, so the
// fold-free repair does its full work.
const Setup& bent_blob(int vertices) {
  static std::map<int, Setup> cache;
  auto it = cache.find(vertices);
  if (it != cache.end()) return it->second;
  Loop loop(64, 2);
  for (int i = 0; i < 64; ++i) {
    const double t = 2 * M_PI * i / 64, r = 1.0 + 0.08 * std::sin(3 * t) + 0.04 * std::cos(7 * t);
    loop.row(i) << 1.3 * r * std::cos(t), r * std::sin(t);
  }
  MeshRegionSettings s;
  s.vertex_budget = vertices;
  s.lloyd_iterations = 10;
  s.seed = 1;
  const RegionMesh m = mesh_region({loop}, s);
  Setup out{m.vertices, m.triangles, HandleSets(3)};
  const double centre[3][2] = {{-0.8, 0.0}, {0.8, 0.0}, {0.0, 0.0}};
  for (Eigen::Index i = 0; i < out.V.rows(); ++i)
    for (int h = 0; h < 3; ++h)
      if (std::hypot(out.V(i, 0) - centre[h][0], out.V(i, 1) - centre[h][1]) < 0.25) out.handles[h].push_back(static_cast<int>(i));
  const double a = 29.0 * M_PI / 180.0, c = std::cos(a), n = std::sin(a);
  const double lx = 0.8, ly = 0.5, dx = lx - centre[2][0], dy = ly - centre[2][1], d = std::hypot(dx, dy);
  out.T.resize(6, 3);
  out.T << 1, 0, 0, 0, 1, 0,  //
      c, -n, lx - c * 0.8, n, c, ly - n * 0.8,  //
      1, 0, 0.3 * dx / d, 0, 1, 0.3 * dy / d;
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

void solve(benchmark::State& state, DeformerKind kind, bool fold_free = false, bool bent = false) {
  const Setup& s = bent ? bent_blob(static_cast<int>(state.range(0))) : bar(static_cast<int>(state.range(0)));
  DeformerSettings settings;
  settings.arap.fold_free = fold_free;
  DeformerData d;
  deformer_precompute(kind, s.V, s.F, s.handles, settings, d);
  Points2 U;
  for (auto _ : state) {
    deformer_solve_transforms(d, s.T, U);
    benchmark::DoNotOptimize(U.data());
  }
  state.counters["inverted"] = count_inverted_triangles(s.V, U, s.F);
}

}  // namespace

static void BM_arap_precompute(benchmark::State& s) { precompute(s, DeformerKind::Arap); }
static void BM_arap_solve(benchmark::State& s) { solve(s, DeformerKind::Arap); }
// The bar's pose does not fold: fold-free costs the check that nothing needs repair.
static void BM_arap_fold_free_solve(benchmark::State& s) { solve(s, DeformerKind::Arap, true); }
// The bent blob folds: the two-step frame against the repaired one.
static void BM_arap_bent_solve(benchmark::State& s) { solve(s, DeformerKind::Arap, false, true); }
static void BM_arap_fold_free_bent_solve(benchmark::State& s) { solve(s, DeformerKind::Arap, true, true); }
static void BM_tps_precompute(benchmark::State& s) { precompute(s, DeformerKind::Tps); }
static void BM_tps_solve(benchmark::State& s) { solve(s, DeformerKind::Tps); }
static void BM_feature_solve(benchmark::State& s) { solve(s, DeformerKind::Feature); }
BENCHMARK(BM_arap_precompute)->Arg(10000)->Arg(40000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_arap_solve)->Arg(10000)->Arg(40000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_arap_fold_free_solve)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_arap_bent_solve)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_arap_fold_free_bent_solve)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_tps_precompute)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_tps_solve)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_feature_solve)->Arg(10000)->Unit(benchmark::kMillisecond);

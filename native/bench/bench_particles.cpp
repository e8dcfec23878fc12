// particle_map_1m: mapping 1M particles to a deformed 10k-vertex mesh, against a memcpy of the
// same arrays (the particles' triangle indices and barycentric coordinates, and the output
// positions' worth of bytes): mapping cannot beat reading its input, so the ratio says how
// close to that floor it is. scripts/run_bench.py reads both times.
#include "livecanvas/mesh_region.h"
#include "livecanvas/particles.h"

#include <benchmark/benchmark.h>

#include <cstring>
#include <vector>

using namespace livecanvas;

namespace {

struct MapSetup {
  RegionMesh mesh;
  Points2 deformed;
  Particles particles;
};

const MapSetup& setup() {
  static const MapSetup s = [] {
    MapSetup out;
    MeshRegionSettings m;
    m.vertex_budget = 10000;
    m.lloyd_iterations = 0;
    Loop rect(4, 2);
    rect << 0, 0, 10, 0, 10, 2, 0, 2;
    out.mesh = mesh_region({rect}, m);
    out.deformed = out.mesh.vertices * 1.1;
    out.particles = uniform_particles(out.mesh.vertices, out.mesh.triangles, 1'000'000, 1);
    return out;
  }();
  return s;
}

}  // namespace

static void BM_particle_map_1m(benchmark::State& state) {
  const MapSetup& s = setup();
  Points2 positions(s.particles.size(), 2);
  for (auto _ : state) {
    map_particles(s.deformed, s.mesh.triangles, s.particles, positions);
    benchmark::DoNotOptimize(positions.data());
  }
}

static void BM_particle_map_1m_memcpy(benchmark::State& state) {
  const MapSetup& s = setup();
  const std::size_t n = static_cast<std::size_t>(s.particles.size());
  std::vector<int> tri(n);
  std::vector<double> bary(3 * n), out(2 * n);
  for (auto _ : state) {
    std::memcpy(tri.data(), s.particles.triangle.data(), n * sizeof(int));
    std::memcpy(bary.data(), s.particles.barycentric.data(), 3 * n * sizeof(double));
    std::memcpy(out.data(), s.particles.barycentric.data(), 2 * n * sizeof(double));  // the output's bytes
    benchmark::DoNotOptimize(tri.data());
    benchmark::DoNotOptimize(bary.data());
    benchmark::DoNotOptimize(out.data());
  }
}

BENCHMARK(BM_particle_map_1m)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_particle_map_1m_memcpy)->Unit(benchmark::kMillisecond);

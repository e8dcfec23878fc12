// FACES: a 2000-vertex mesh filling a 1920 x 1080 frame, every triangle flat-filled with its own
// colour at 16 samples a pixel (the add-on's default Antialiasing), ours (all threads and one)
// against Cairo filling the same triangles, antialiased, one by one. scripts/run_bench.py reads
// the real_time of these names.
#include "livecanvas/composite_faces.h"
#include "livecanvas/deterministic_random.h"
#include "livecanvas/mesh_region.h"

#include <benchmark/benchmark.h>
#include <cairo.h>

#include "cairo_clear.h"

#include <algorithm>
#include <thread>
#include <vector>

using namespace livecanvas;

namespace {

constexpr int kW = 1920, kH = 1080;

struct FacesScene {
  Points2 pixels;
  Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor> triangles;
  Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor> colors;  // premultiplied, opaque
};

const FacesScene& faces_scene() {
  static const FacesScene s = [] {
    MeshRegionSettings settings;
    settings.vertex_budget = 2000;
    settings.seed = 1;
    Loop rect(4, 2);
    rect << 0, 0, 16, 0, 16, 9, 0, 9;
    const RegionMesh m = mesh_region({rect}, settings);
    FacesScene out{m.vertices * (kW / 16.0), m.triangles, {}};
    out.colors.resize(m.triangles.rows(), 4);
    DeterministicRandom rng(7);
    for (Eigen::Index t = 0; t < out.colors.rows(); ++t)
      out.colors.row(t) << static_cast<float>(rng.uniform()), static_cast<float>(rng.uniform()),
          static_cast<float>(rng.uniform()), 1.0f;
    return out;
  }();
  return s;
}

void faces_ours(benchmark::State& state, int threads) {
  const FacesScene& s = faces_scene();
  std::vector<float> pixels(static_cast<std::size_t>(kW) * kH * 4);
  Frame frame{kW, kH, pixels.data()};
  for (auto _ : state) {
    state.PauseTiming();
    std::fill(pixels.begin(), pixels.end(), 0.0f);
    state.ResumeTiming();
    composite_faces(s.pixels, s.triangles, s.colors, 4, frame, threads);
    benchmark::DoNotOptimize(pixels.data());
  }
  state.counters["triangles"] = static_cast<double>(s.triangles.rows());
  state.counters["threads"] = threads > 0 ? threads : static_cast<double>(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace

static void BM_faces_1080p_ours(benchmark::State& state) { faces_ours(state, 0); }
static void BM_faces_1080p_ours_1thread(benchmark::State& state) { faces_ours(state, 1); }

// The peer: Cairo (ARGB32, its default antialiasing: exact area coverage) filling each triangle
// in turn, as a vector renderer draws a mesh's faces; the frame cleared untimed, as ours is.
static void BM_faces_1080p_cairo(benchmark::State& state) {
  const FacesScene& s = faces_scene();
  cairo_surface_t* target = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, kW, kH);
  cairo_t* cr = cairo_create(target);
  for (auto _ : state) {
    state.PauseTiming();
    clear_cairo_target(cr, target);
    state.ResumeTiming();
    for (Eigen::Index t = 0; t < s.triangles.rows(); ++t) {
      cairo_set_source_rgba(cr, s.colors(t, 0), s.colors(t, 1), s.colors(t, 2), s.colors(t, 3));
      cairo_move_to(cr, s.pixels(s.triangles(t, 0), 0), kH - s.pixels(s.triangles(t, 0), 1));
      cairo_line_to(cr, s.pixels(s.triangles(t, 1), 0), kH - s.pixels(s.triangles(t, 1), 1));
      cairo_line_to(cr, s.pixels(s.triangles(t, 2), 0), kH - s.pixels(s.triangles(t, 2), 1));
      cairo_close_path(cr);
      cairo_fill(cr);
    }
    cairo_surface_flush(target);
    benchmark::DoNotOptimize(cairo_image_surface_get_data(target));
  }
  cairo_destroy(cr);
  cairo_surface_destroy(target);
}

BENCHMARK(BM_faces_1080p_ours)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_faces_1080p_ours_1thread)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_faces_1080p_cairo)->Unit(benchmark::kMillisecond);

// painterly_strokes_1080p: drawing the strokes of a three-layer PAINTERLY frame (what a frame
// of the PAINTERLY style spends most of its time on once the strokes are planned): Hertzmann
// strokes planned on a 960 x 540 picture with brushes of radius 15, 7.2 and 3.6 px, carried
// to a 1920 x 1080 frame (x2), smoothed with 2 samples per control segment as the style does,
// drawn by draw_strokes on 2 threads. The picture is the one scripts/bench_blender.py paints
// for painterly_1080p, so the two see strokes alike. Reported, no peer.
#include "livecanvas/draw_strokes.h"
#include "livecanvas/mosaic_tiles.h"
#include "livecanvas/painterly_strokes.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

using namespace livecanvas;

namespace {

constexpr int kPlanW = 960, kPlanH = 540, kScale = 2;

// The picture both benchmarks plan on, w x h RGBA: smooth colour waves, opaque.
std::vector<float> painted_picture(int w, int h) {
  std::vector<float> picture(static_cast<std::size_t>(w) * h * 4);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const double x = (i + 0.5) / w, y = (j + 0.5) / h;
      float* p = picture.data() + (static_cast<std::size_t>(j) * w + i) * 4;
      p[0] = static_cast<float>(0.5 + 0.4 * std::sin(9 * x + 3 * y));
      p[1] = static_cast<float>(0.5 + 0.4 * std::sin(5 * y - 4 * x * x));
      p[2] = static_cast<float>(0.45 + 0.3 * x);
      p[3] = 1.0f;
    }
  }
  return picture;
}

const Strokes& frame_strokes() {
  static const Strokes strokes = [] {
    const std::vector<float> picture = painted_picture(kPlanW, kPlanH);
    PainterlySettings settings;
    settings.brush_radii = {15.0, 7.2, 3.6};
    const PainterlyStrokes planned = painterly_strokes(picture.data(), kPlanW, kPlanH, nullptr, settings);
    Strokes out;
    std::vector<Eigen::RowVector2d> points;
    std::vector<double> widths;
    out.first.push_back(0);
    out.colors.resize(static_cast<Eigen::Index>(planned.first.size()) - 1, 4);
    for (std::size_t k = 0; k + 1 < planned.first.size(); ++k) {
      const int p0 = planned.first[k], p1 = planned.first[k + 1];
      const Points2 smooth = smooth_stroke(planned.points.middleRows(p0, p1 - p0) * kScale, 2);
      for (Eigen::Index i = 0; i < smooth.rows(); ++i) {
        points.push_back(smooth.row(i));
        widths.push_back(2.0 * planned.radius(static_cast<Eigen::Index>(k)) * kScale);
      }
      out.first.push_back(static_cast<int>(points.size()));
      const float a = planned.colors(static_cast<Eigen::Index>(k), 3);
      for (int c = 0; c < 3; ++c) out.colors(static_cast<Eigen::Index>(k), c) = planned.colors(static_cast<Eigen::Index>(k), c) * a;
      out.colors(static_cast<Eigen::Index>(k), 3) = a;
    }
    out.points.resize(static_cast<Eigen::Index>(points.size()), 2);
    out.widths.resize(static_cast<Eigen::Index>(points.size()));
    for (std::size_t i = 0; i < points.size(); ++i) {
      out.points.row(static_cast<Eigen::Index>(i)) = points[i];
      out.widths(static_cast<Eigen::Index>(i)) = widths[i];
    }
    return out;
  }();
  return strokes;
}

// blank: the frame is taken as transparent (as the style draws its layer), else it is
// cleared and drawn over.
void draw_frame(benchmark::State& state, int threads, bool blank = false) {
  const Strokes& strokes = frame_strokes();
  std::vector<float> pixels(1920u * 1080u * 4u);
  Frame frame{1920, 1080, pixels.data()};
  DrawSettings settings;
  settings.threads = threads;
  for (auto _ : state) {
    if (!blank) std::fill(pixels.begin(), pixels.end(), 0.0f);
    draw_strokes(strokes, settings, frame, blank);
    benchmark::DoNotOptimize(pixels.data());
  }
  state.counters["strokes"] = static_cast<double>(strokes.colors.rows());
  state.counters["points"] = static_cast<double>(strokes.points.rows());
}

}  // namespace

static void BM_painterly_strokes_1080p(benchmark::State& state) { draw_frame(state, 2); }
BENCHMARK(BM_painterly_strokes_1080p)->Unit(benchmark::kMillisecond);

static void BM_painterly_strokes_1080p_1thread(benchmark::State& state) { draw_frame(state, 1); }
BENCHMARK(BM_painterly_strokes_1080p_1thread)->Unit(benchmark::kMillisecond);

// The same strokes on a blank frame, as PAINTERLY draws its layer (draw_strokes clears it).
static void BM_painterly_strokes_1080p_blank(benchmark::State& state) { draw_frame(state, 2, true); }
BENCHMARK(BM_painterly_strokes_1080p_blank)->Unit(benchmark::kMillisecond);

static void BM_painterly_strokes_1080p_blank_1thread(benchmark::State& state) { draw_frame(state, 1, true); }
BENCHMARK(BM_painterly_strokes_1080p_blank_1thread)->Unit(benchmark::kMillisecond);

// painterly_plan_960: planning (not drawing) the strokes that painterly_strokes_1080p draws: the
// 960 x 540 picture, brushes of radius 15, 7.2 and 3.6 px (blurs by the sampled kernel), on all
// cores and on one thread (the same plan either way). Reported, no peer.
static void plan_960(benchmark::State& state, int threads) {
  const std::vector<float> picture = painted_picture(kPlanW, kPlanH);
  PainterlySettings settings;
  settings.brush_radii = {15.0, 7.2, 3.6};
  settings.threads = threads;
  for (auto _ : state) {
    const PainterlyStrokes planned = painterly_strokes(picture.data(), kPlanW, kPlanH, nullptr, settings);
    benchmark::DoNotOptimize(planned.points.data());
    state.counters["strokes"] = static_cast<double>(planned.radius.size());
  }
}

static void BM_painterly_plan_960(benchmark::State& state) { plan_960(state, 0); }
BENCHMARK(BM_painterly_plan_960)->Unit(benchmark::kMillisecond);

static void BM_painterly_plan_960_1thread(benchmark::State& state) { plan_960(state, 1); }
BENCHMARK(BM_painterly_plan_960_1thread)->Unit(benchmark::kMillisecond);

// painterly_plan_2048: planning (not drawing) the strokes of a 2048 x 2048 picture with brushes
// of radius 245, 123 and 61 px: the default brushes (0.12, 0.06, 0.03 rest units) on a
// two-unit region at the Plan Resolution of 2048, which PAINTERLY does again whenever one of
// its settings changes. Its blurs have σ above the sampled kernel's limit and run the box
// cascade (box_gaussian_blur.h). Reported, no peer.
static void BM_painterly_plan_2048(benchmark::State& state) {
  constexpr int n = 2048;
  const std::vector<float> picture = painted_picture(n, n);
  PainterlySettings settings;
  settings.brush_radii = {245.0, 123.0, 61.0};
  for (auto _ : state) {
    const PainterlyStrokes planned = painterly_strokes(picture.data(), n, n, nullptr, settings);
    benchmark::DoNotOptimize(planned.points.data());
    state.counters["strokes"] = static_cast<double>(planned.radius.size());
  }
}
BENCHMARK(BM_painterly_plan_2048)->Unit(benchmark::kMillisecond)->Iterations(3);

// mosaic_tiles_2048: MOSAIC's plan of a 2048 x 2048 reference with hard-edged bands and a disc,
// 12-px tiles, 20 relaxation steps (what a MOSAIC layer does again whenever its reference or
// tile settings change), on all cores and on one thread (the same tiles). Reported, no peer.
static void mosaic_2048(benchmark::State& state, int threads) {
  constexpr int n = 2048;
  std::vector<float> picture(static_cast<std::size_t>(n) * n * 4);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double x = static_cast<double>(i) / n, y = static_cast<double>(j) / n;
      float* p = picture.data() + (static_cast<std::size_t>(j) * n + i) * 4;
      p[0] = std::sin(17 * x) + std::cos(13 * y) > 0.3 ? 1.0f : 0.0f;
      p[1] = (x - 0.5) * (x - 0.5) + (y - 0.5) * (y - 0.5) < 0.1 ? 1.0f : 0.0f;
      p[2] = 0.3f;
      p[3] = 1.0f;
    }
  }
  MosaicSettings settings;
  settings.tile_size = 12.0;
  settings.iterations = 20;
  settings.threads = threads;
  for (auto _ : state) {
    const MosaicTiles tiles = mosaic_tiles(picture.data(), n, n, nullptr, settings);
    benchmark::DoNotOptimize(tiles.centers.data());
    state.counters["tiles"] = static_cast<double>(tiles.centers.rows());
  }
}
static void BM_mosaic_tiles_2048(benchmark::State& state) { mosaic_2048(state, 0); }
BENCHMARK(BM_mosaic_tiles_2048)->Unit(benchmark::kMillisecond)->Iterations(2);
static void BM_mosaic_tiles_2048_1thread(benchmark::State& state) { mosaic_2048(state, 1); }
BENCHMARK(BM_mosaic_tiles_2048_1thread)->Unit(benchmark::kMillisecond)->Iterations(2);

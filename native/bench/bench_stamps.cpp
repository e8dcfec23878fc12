// Stamps: 100k textured brush dabs into a 1080p frame, ours (all threads and one) against
// Cairo drawing the same dabs; and full-frame "over" compositing of a 4K float frame against
// a memcpy of one such frame. scripts/run_bench.py reads the real_time of these names.
#include "livecanvas/composite_over.h"
#include "livecanvas/deterministic_random.h"
#include "livecanvas/draw_stamps.h"
#include "livecanvas/load_texture.h"

#include <benchmark/benchmark.h>
#include <cairo.h>

#include "cairo_clear.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <thread>
#include <vector>

using namespace livecanvas;

namespace {

constexpr int kW = 1920, kH = 1080, kBrush = 64, kStamps = 100'000;
constexpr double kPi = 3.14159265358979323846;

struct StampScene {
  Texture brush;  // premultiplied white: rgb = alpha, so the tint alone gives the colour
  std::vector<MipTexture> textures;
  Points2 centers;
  Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> axes;
  Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor> colors;
  Eigen::VectorXi index;
};

const StampScene& stamp_scene() {
  static const StampScene s = [] {
    StampScene out;
    // DeterministicRandom: std::mt19937_64 with our own bits → double, the same everywhere.
    DeterministicRandom rng(20240611);
    // A soft round brush with some noise, transparent beyond radius 30 (so its border is).
    std::vector<float> px(kBrush * kBrush * 4);
    for (int y = 0; y < kBrush; ++y)
      for (int x = 0; x < kBrush; ++x) {
        const double dx = x + 0.5 - kBrush / 2.0, dy = y + 0.5 - kBrush / 2.0;
        const double r = std::sqrt(dx * dx + dy * dy) / 30.0;
        const double edge = std::clamp(1.0 - r, 0.0, 1.0) * 2.0;  // 1 inside r = 0.5
        const double soft = std::min(1.0, edge) * std::min(1.0, edge) * (3.0 - 2.0 * std::min(1.0, edge));
        const float a = static_cast<float>(soft * (0.7 + 0.3 * rng.uniform()));
        for (int c = 0; c < 4; ++c) px[(y * kBrush + x) * 4 + c] = a;
      }
    out.brush = texture_from_pixels(px.data(), kBrush, kBrush, true);
    out.textures.push_back(build_mipmaps(out.brush));
    out.centers.resize(kStamps, 2);
    out.axes.resize(kStamps, 4);
    out.colors.resize(kStamps, 4);
    out.index = Eigen::VectorXi::Zero(kStamps);
    for (int i = 0; i < kStamps; ++i) {
      out.centers.row(i) << rng.uniform() * kW, rng.uniform() * kH;
      const double size = 6.0 + 24.0 * rng.uniform(), angle = 2.0 * kPi * rng.uniform();
      const double ux = size * std::cos(angle), uy = size * std::sin(angle);
      out.axes.row(i) << ux, uy, -uy, ux;
      const float alpha = static_cast<float>(0.2 + 0.8 * rng.uniform());
      for (int c = 0; c < 3; ++c) out.colors(i, c) = alpha * static_cast<float>(rng.uniform());
      out.colors(i, 3) = alpha;
    }
    return out;
  }();
  return s;
}

double mean_alpha(const std::vector<float>& px) {
  double sum = 0.0;
  for (std::size_t k = 3; k < px.size(); k += 4) sum += px[k];
  return sum / static_cast<double>(px.size() / 4);
}

// How a frame is cleared between draws. Untimed (paused): only drawing counts, as on Cairo's
// side. Timed: a pass of its own over the frame first, as before draw_stamps had `blank`. Blank:
// draw_stamps clears each tile as it draws it, as the add-on's frames do.
enum class Clear { Untimed, Timed, Blank };

void stamps_ours(benchmark::State& state, int threads, Clear clear = Clear::Untimed) {
  const StampScene& s = stamp_scene();
  std::vector<float> px(static_cast<std::size_t>(kW) * kH * 4);
  Frame frame{kW, kH, px.data()};
  DrawSettings settings;
  settings.threads = threads;
  for (auto _ : state) {
    if (clear == Clear::Untimed) state.PauseTiming();
    if (clear != Clear::Blank) std::fill(px.begin(), px.end(), 0.0f);
    if (clear == Clear::Untimed) state.ResumeTiming();
    draw_stamps(s.centers, s.axes, s.colors, s.index, s.textures, settings, frame, clear == Clear::Blank);
    benchmark::DoNotOptimize(px.data());
    benchmark::ClobberMemory();
  }
  state.counters["threads"] = threads > 0 ? threads : static_cast<double>(std::max(1u, std::thread::hardware_concurrency()));
  state.counters["mean_alpha"] = mean_alpha(px);  // to compare with Cairo's: the same picture
  state.SetItemsProcessed(state.iterations() * kStamps);
}

}  // namespace

static void BM_stamps_1080p_100k_ours(benchmark::State& state) { stamps_ours(state, 0); }
static void BM_stamps_1080p_100k_ours_fill_then_draw(benchmark::State& state) { stamps_ours(state, 0, Clear::Timed); }
static void BM_stamps_1080p_100k_ours_blank(benchmark::State& state) { stamps_ours(state, 0, Clear::Blank); }
static void BM_stamps_1080p_100k_ours_1thread(benchmark::State& state) { stamps_ours(state, 1); }
// The loop a CPU without AVX-512 runs (most desktop CPUs): the same picture, for the record.
static void BM_stamps_1080p_100k_ours_avx2(benchmark::State& state) {
  const auto before = draw_detail::limit_stamp_loop(draw_detail::StampLoop::Avx2);
  stamps_ours(state, 0);
  draw_detail::limit_stamp_loop(before);
}

// The same stamps with Cairo (single-threaded, as Cairo is). Its target is ARGB32:
// premultiplied 8 bits per channel, so it moves a quarter of our bytes per pixel and rounds
// every dab to 1/255 (faint dabs band and pile up rounding error); ours is float. The brush is
// an ARGB32 surface (rows flipped: Cairo's row 0 is the top) used as a mask, bilinear, under
// the stamp's own matrix, with the colour as the source, so colour × brush alpha is composited
// as in ours. Cairo has no mipmaps: BILINEAR minified aliases where ours filters.
static void BM_stamps_1080p_100k_cairo(benchmark::State& state) {
  const StampScene& s = stamp_scene();
  cairo_surface_t* brush = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, kBrush, kBrush);
  {
    cairo_surface_flush(brush);
    unsigned char* data = cairo_image_surface_get_data(brush);
    const int stride = cairo_image_surface_get_stride(brush);
    for (int y = 0; y < kBrush; ++y)
      for (int x = 0; x < kBrush; ++x) {
        const float a = s.brush.rgba[((kBrush - 1 - y) * kBrush + x) * 4 + 3];
        const std::uint32_t v = static_cast<std::uint32_t>(std::lround(a * 255.0f));
        const std::uint32_t argb = (v << 24) | (v << 16) | (v << 8) | v;
        std::memcpy(data + y * stride + x * 4, &argb, 4);
      }
    cairo_surface_mark_dirty(brush);
  }
  cairo_pattern_t* mask = cairo_pattern_create_for_surface(brush);
  cairo_pattern_set_filter(mask, CAIRO_FILTER_BILINEAR);
  cairo_surface_t* target = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, kW, kH);
  cairo_t* cr = cairo_create(target);
  for (auto _ : state) {
    state.PauseTiming();
    clear_cairo_target(cr, target);
    state.ResumeTiming();
    for (int i = 0; i < kStamps; ++i) {
      // Brush pixel (px, py) from its top → centre + (px/64 − ½)·u + ((64 − py)/64 − ½)·v in
      // our y-up pixels, then y → 1080 − y for Cairo's y-down device space.
      const double ux = s.axes(i, 0), uy = s.axes(i, 1), vx = s.axes(i, 2), vy = s.axes(i, 3);
      const double cx = s.centers(i, 0), cy = s.centers(i, 1);
      cairo_matrix_t m;
      cairo_matrix_init(&m, ux / kBrush, -uy / kBrush, -vx / kBrush, vy / kBrush, cx - 0.5 * ux + 0.5 * vx,
                        kH - cy + 0.5 * uy - 0.5 * vy);
      cairo_save(cr);
      cairo_transform(cr, &m);
      const double a = s.colors(i, 3);  // Cairo takes straight colour
      cairo_set_source_rgba(cr, s.colors(i, 0) / a, s.colors(i, 1) / a, s.colors(i, 2) / a, a);
      cairo_mask(cr, mask);
      cairo_restore(cr);
    }
    cairo_surface_flush(target);
    benchmark::ClobberMemory();
  }
  {
    const unsigned char* data = cairo_image_surface_get_data(target);
    const int stride = cairo_image_surface_get_stride(target);
    double sum = 0.0;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        std::uint32_t argb;
        std::memcpy(&argb, data + y * stride + x * 4, 4);
        sum += (argb >> 24) / 255.0;
      }
    state.counters["mean_alpha"] = sum / (static_cast<double>(kW) * kH);
  }
  state.counters["threads"] = 1;
  state.SetItemsProcessed(state.iterations() * kStamps);
  cairo_destroy(cr);
  cairo_surface_destroy(target);
  cairo_pattern_destroy(mask);
  cairo_surface_destroy(brush);
}

namespace {

constexpr int kW4 = 3840, kH4 = 2160;
constexpr std::size_t kFrameBytes = static_cast<std::size_t>(kW4) * kH4 * 4 * sizeof(float);

// Two 4K frames of premultiplied colour, touched once so that their pages are mapped.
struct FramePair {
  std::vector<float> dst, src;
  FramePair() : dst(kFrameBytes / sizeof(float)), src(kFrameBytes / sizeof(float)) {
    DeterministicRandom rng(7);
    for (std::size_t p = 0; p < dst.size(); p += 4) {
      const float a = static_cast<float>(rng.uniform()), b = static_cast<float>(rng.uniform());
      for (int c = 0; c < 3; ++c) dst[p + c] = 0.5f * a, src[p + c] = 0.5f * b;
      dst[p + 3] = a;
      src[p + 3] = b;
    }
  }
};

// Bytes counted: ours reads src and dst and writes dst, 3 frames per call; memcpy reads one
// frame and writes one, 2 frames. bytes_per_second is therefore the traffic each really moves,
// and the target is ours ≥ 0.8 × memcpy's bytes_per_second (not its time: ours moves 1.5×).
// It is over wall-clock time (measured here: the library's own rate counters divide by the
// main thread's CPU time, which flatters a multi-threaded call).
void report_bandwidth(benchmark::State& state, std::chrono::steady_clock::duration wall, std::size_t bytes_per_call) {
  const double seconds = std::chrono::duration<double>(wall).count();
  state.counters["bytes_per_second"] =
      seconds > 0.0 ? static_cast<double>(state.iterations()) * static_cast<double>(bytes_per_call) / seconds : 0.0;
}
void composite_ours(benchmark::State& state, int threads) {
  FramePair f;
  Frame dst{kW4, kH4, f.dst.data()};
  const Frame src{kW4, kH4, f.src.data()};
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    // dst converges towards a fixed point and stays normal: the work is the same each time.
    composite_over(dst, src, threads);
    benchmark::DoNotOptimize(f.dst.data());
    benchmark::ClobberMemory();
  }
  report_bandwidth(state, std::chrono::steady_clock::now() - start, 3 * kFrameBytes);
  state.counters["threads"] = threads > 0 ? threads : static_cast<double>(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace

static void BM_composite_4k_ours(benchmark::State& state) { composite_ours(state, 0); }
static void BM_composite_4k_ours_1thread(benchmark::State& state) { composite_ours(state, 1); }

// One thread, as memcpy is.
static void BM_composite_4k_memcpy(benchmark::State& state) {
  FramePair f;
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    std::memcpy(f.dst.data(), f.src.data(), kFrameBytes);
    benchmark::DoNotOptimize(f.dst.data());
    benchmark::ClobberMemory();
  }
  report_bandwidth(state, std::chrono::steady_clock::now() - start, 2 * kFrameBytes);
  state.counters["threads"] = 1;
}

BENCHMARK(BM_stamps_1080p_100k_ours)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_stamps_1080p_100k_ours_fill_then_draw)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_stamps_1080p_100k_ours_blank)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_stamps_1080p_100k_ours_1thread)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_stamps_1080p_100k_ours_avx2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_stamps_1080p_100k_cairo)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_composite_4k_ours)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_composite_4k_ours_1thread)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_composite_4k_memcpy)->Unit(benchmark::kMillisecond);

#include "livecanvas/composite_faces.h"

#include "check_mesh.h"
#include "parallel_tiles.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "no_fused_multiply_add.h"

namespace livecanvas {
namespace {

constexpr double kSub = 256.0;  // fixed-point steps per pixel
// Snapped coordinates stay below 2^24 steps, so edge-function products (< 2^50) are exact
// in double precision. Geometry beyond the guard band is clipped away first.
constexpr double kGuard = 60000.0;

using P2 = Eigen::Vector2d;

// Intersection of segment (a, b) with x = c (axis 0) or y = c (axis 1), computed from the
// endpoints in a canonical order so that two triangles sharing the edge get the same point.
P2 cut(P2 a, P2 b, int axis, double c) {
  if (b(0) < a(0) || (b(0) == a(0) && b(1) < a(1))) std::swap(a, b);
  const double t = (c - a(axis)) / (b(axis) - a(axis));
  P2 p = a + t * (b - a);
  p(axis) = c;
  return p;
}

std::vector<P2> clip(std::vector<P2> poly, double lo_x, double hi_x, double lo_y, double hi_y) {
  const double bound[4] = {lo_x, hi_x, lo_y, hi_y};
  for (int side = 0; side < 4 && !poly.empty(); ++side) {
    const int axis = side / 2;
    const bool keep_above = side % 2 == 0;
    auto in = [&](const P2& p) { return keep_above ? p(axis) >= bound[side] : p(axis) <= bound[side]; };
    std::vector<P2> out;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const P2& a = poly[i];
      const P2& b = poly[(i + 1) % poly.size()];
      if (in(a)) out.push_back(a);
      if (in(a) != in(b)) out.push_back(cut(a, b, axis, bound[side]));
    }
    poly.swap(out);
  }
  return poly;
}

// One triangle ready to cover: snapped to kSub steps, counter-clockwise, with its edge
// functions E_i(x, y) = ex[i]·y − ey[i]·x − e0[i] (exact: every term is an integer below 2^50)
// and its pixel box within the layer.
struct Snapped {
  double ex[3], ey[3], e0[3];
  double ey_inverse[3];  // 1 / ey (0 where ey is 0): for estimates only, settled by exact tests
  bool inclusive[3];  // a sample exactly on edge i counts: the edge is top or left
  int px0, px1, py0, py1;
  const float* color;
};

// The triangle (a, b, c) snapped, or false where it covers no sample of the layer's box.
bool snap_triangle(P2 a, P2 b, P2 c, const float* color, int x0, int y0, int w, int h, Snapped& s) {
  auto snap = [](const P2& p) { return P2(std::nearbyint(p(0) * kSub), std::nearbyint(p(1) * kSub)); };
  a = snap(a);
  b = snap(b);
  c = snap(c);
  const double area = (b(0) - a(0)) * (c(1) - a(1)) - (b(1) - a(1)) * (c(0) - a(0));
  if (area == 0.0) return false;
  if (area < 0.0) std::swap(b, c);
  const P2 v[3] = {a, b, c};
  for (int i = 0; i < 3; ++i) {
    const P2& p = v[i];
    const P2& q = v[(i + 1) % 3];
    s.ex[i] = q(0) - p(0);
    s.ey[i] = q(1) - p(1);
    s.e0[i] = s.ex[i] * p(1) - s.ey[i] * p(0);
    s.ey_inverse[i] = s.ey[i] != 0.0 ? 1.0 / s.ey[i] : 0.0;
    s.inclusive[i] = s.ey[i] < 0.0 || (s.ey[i] == 0.0 && s.ex[i] < 0.0);
  }
  const double minx = std::min({a(0), b(0), c(0)}) / kSub, maxx = std::max({a(0), b(0), c(0)}) / kSub;
  const double miny = std::min({a(1), b(1), c(1)}) / kSub, maxy = std::max({a(1), b(1), c(1)}) / kSub;
  s.px0 = std::max(x0, static_cast<int>(std::floor(minx)));
  s.px1 = std::min(x0 + w - 1, static_cast<int>(std::floor(maxx)));
  s.py0 = std::max(y0, static_cast<int>(std::floor(miny)));
  s.py1 = std::min(y0 + h - 1, static_cast<int>(std::floor(maxy)));
  s.color = color;
  return s.px0 <= s.px1 && s.py0 <= s.py1;
}

// Whether the sample at (x, y), in kSub steps, lies inside edge i's half-plane.
inline bool inside_edge(const Snapped& s, int i, double x, double y) {
  const double e = s.ex[i] * y - s.ey[i] * x - s.e0[i];
  return e > 0.0 || (e == 0.0 && s.inclusive[i]);
}

// Narrows [lo, hi], sample columns q at x = q·step + step/2 on the sample row at y, to those
// inside edge i. Along a row the edge function is linear in x, so the inside samples are a run
// from one end: its end is estimated in floating point and then settled by exact tests.
void clip_run_to_edge(const Snapped& s, int i, double y, double step, double step_inverse, int& lo, int& hi) {
  const double half = step / 2.0;
  const double ey = s.ey[i];
  if (ey == 0.0) {
    if (!inside_edge(s, i, lo * step + half, y)) hi = lo - 1;
    return;
  }
  // E = 0 at x = (ex·y − e0) / ey.
  const double q_cross = ((s.ex[i] * y - s.e0[i]) * s.ey_inverse[i] - half) * step_inverse;
  const double first = lo, last = hi;
  int q = static_cast<int>(std::clamp(std::floor(q_cross), first - 1.0, last + 1.0));
  if (ey > 0.0) {  // inside to the left of the crossing: the run ends at its last inside q
    while (q >= lo && !inside_edge(s, i, q * step + half, y)) --q;
    while (q + 1 <= hi && inside_edge(s, i, (q + 1) * step + half, y)) ++q;
    hi = std::min(hi, q);
  } else {  // inside to the right: the run starts at its first inside q
    ++q;
    while (q <= hi && !inside_edge(s, i, q * step + half, y)) ++q;
    while (q - 1 >= lo && inside_edge(s, i, (q - 1) * step + half, y)) --q;
    lo = std::max(lo, q);
  }
}

// Adds the triangle's sample coverage, times its colour, into the layer rows [row0, row1]
// (layer-relative pixel rows of the band held in `band`, band_w pixels wide from x0): a sample
// counts where it is inside all three edges, the same samples a test of each would count.
void cover_rows(const Snapped& s, int spa, int x0, int y0, int band_w, int band_row0, int row0, int row1, float* band) {
  const double step = kSub / spa, step_inverse = spa / kSub;
  const float weight = 1.0f / static_cast<float>(spa * spa);
  int lo[8], hi[8];
  for (int py = std::max(s.py0, y0 + row0); py <= std::min(s.py1, y0 + row1); ++py) {
    int run_lo = s.px1 * spa + spa, run_hi = -1;
    for (int sy = 0; sy < spa; ++sy) {
      const double y = py * kSub + (sy + 0.5) * step;
      lo[sy] = s.px0 * spa;
      hi[sy] = s.px1 * spa + spa - 1;
      for (int i = 0; i < 3 && lo[sy] <= hi[sy]; ++i) clip_run_to_edge(s, i, y, step, step_inverse, lo[sy], hi[sy]);
      if (lo[sy] <= hi[sy]) {
        run_lo = std::min(run_lo, lo[sy]);
        run_hi = std::max(run_hi, hi[sy]);
      }
    }
    if (run_hi < run_lo) continue;
    // Pixels whose samples are all inside: every sample row's run covers them.
    int full_lo = run_lo, full_hi = run_hi;
    for (int sy = 0; sy < spa; ++sy) {
      full_lo = std::max(full_lo, lo[sy]);
      full_hi = std::min(full_hi, hi[sy]);
    }
    const int inner0 = (full_lo + spa - 1) / spa, inner1 = (full_hi + 1) / spa - 1;
    float* row = band + static_cast<std::size_t>(py - y0 - band_row0) * band_w * 4;
    auto partial = [&](int px) {
      const int q0 = px * spa, q1 = q0 + spa - 1;
      int count = 0;
      for (int sy = 0; sy < spa; ++sy) count += std::max(0, std::min(hi[sy], q1) - std::max(lo[sy], q0) + 1);
      if (!count) return;
      float* dst = row + static_cast<std::size_t>(px - x0) * 4;
      const float f = count * weight;
      for (int k = 0; k < 4; ++k) dst[k] += f * s.color[k];
    };
    if (inner0 > inner1) {
      for (int px = run_lo / spa; px <= run_hi / spa; ++px) partial(px);
      continue;
    }
    for (int px = run_lo / spa; px < inner0; ++px) partial(px);
    // All spa² samples: count · weight is exactly 1 (a power of two times its inverse).
    const float c0 = s.color[0], c1 = s.color[1], c2 = s.color[2], c3 = s.color[3];
    for (float* dst = row + static_cast<std::size_t>(inner0 - x0) * 4, *end = row + static_cast<std::size_t>(inner1 - x0 + 1) * 4;
         dst < end; dst += 4) {
      dst[0] += c0;
      dst[1] += c1;
      dst[2] += c2;
      dst[3] += c3;
    }
    for (int px = inner1 + 1; px <= run_hi / spa; ++px) partial(px);
  }
}

// The mesh's triangles snapped, in order (a triangle cut by the guard band as the triangles of
// its clipped polygon), on up to `threads` threads: runs of triangles are snapped in parallel
// and joined in order.
std::vector<Snapped> snap_triangles(const Points2& V, const Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>& F,
                                    const Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor>& colors,
                                    const Frame& frame, int x0, int y0, int w, int h, int threads) {
  const double gx0 = -1024.0, gy0 = -1024.0, gx1 = frame.width + 1024.0, gy1 = frame.height + 1024.0;
  static_assert(kGuard > 32768.0 + 1024.0, "guard band must hold the largest frame");
  const std::size_t count = static_cast<std::size_t>(F.rows()), chunk = 4096;
  auto snap_run = [&](std::size_t begin, std::size_t end, std::vector<Snapped>& out) {
    Snapped s;
    for (std::size_t f = begin; f < end; ++f) {
      const P2 a = V.row(F(f, 0)).transpose(), b = V.row(F(f, 1)).transpose(), c = V.row(F(f, 2)).transpose();
      const double minx = std::min({a(0), b(0), c(0)}), maxx = std::max({a(0), b(0), c(0)});
      const double miny = std::min({a(1), b(1), c(1)}), maxy = std::max({a(1), b(1), c(1)});
      if (maxx < 0.0 || maxy < 0.0 || minx > frame.width || miny > frame.height) continue;
      const float* color = &colors(static_cast<Eigen::Index>(f), 0);
      if (minx >= gx0 && maxx <= gx1 && miny >= gy0 && maxy <= gy1) {
        if (snap_triangle(a, b, c, color, x0, y0, w, h, s)) out.push_back(s);
        continue;
      }
      const std::vector<P2> poly = clip({a, b, c}, gx0, gx1, gy0, gy1);
      for (std::size_t k = 1; k + 1 < poly.size(); ++k)
        if (snap_triangle(poly[0], poly[k], poly[k + 1], color, x0, y0, w, h, s)) out.push_back(s);
    }
  };
  return draw_detail::joined(draw_detail::parallel_lists<Snapped>(count, chunk, threads, snap_run));
}

constexpr int kBandRows = 16;  // a band of a 1920-px layer is 480 KB: it stays in cache

}  // namespace

void composite_faces(const Points2& V,
                     const Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>& F,
                     const Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor>& colors,
                     int spa, Frame& frame, int threads) {
  if (spa != 1 && spa != 2 && spa != 4 && spa != 8) throw std::invalid_argument("samples per axis must be 1, 2, 4 or 8");
  if (frame.width <= 0 || frame.height <= 0 || !frame.rgba) throw std::invalid_argument("the frame has no pixels");
  if (frame.width > 32768 || frame.height > 32768) throw std::invalid_argument("frames larger than 32768 px per side are not supported");
  if (colors.rows() != F.rows()) throw std::invalid_argument("need one colour per triangle");
  mesh_detail::check_mesh(V, F, "composite faces");
  for (Eigen::Index i = 0; i < colors.size(); ++i)
    if (!std::isfinite(colors.data()[i])) throw std::invalid_argument("triangle " + std::to_string(i / 4) + " has a non-finite colour");
  DrawSettings settings;
  settings.threads = threads;
  const int thread_count = draw_detail::thread_count(settings);
  if (F.rows() == 0) return;

  // The layer spans the mesh's bounding box within the frame.
  const Eigen::RowVector2d lo = V.colwise().minCoeff(), hi = V.colwise().maxCoeff();
  // Clamped to the frame as doubles, then converted: a mesh far off the frame must not overflow.
  const int x0 = static_cast<int>(std::clamp(std::floor(lo(0)), 0.0, double(frame.width)));
  const int y0 = static_cast<int>(std::clamp(std::floor(lo(1)), 0.0, double(frame.height)));
  const int x1 = static_cast<int>(std::clamp(std::floor(hi(0)), -1.0, frame.width - 1.0));
  const int y1 = static_cast<int>(std::clamp(std::floor(hi(1)), -1.0, frame.height - 1.0));
  if (x1 < x0 || y1 < y0) return;
  const int w = x1 - x0 + 1, h = y1 - y0 + 1;

  const std::vector<Snapped> snapped = snap_triangles(V, F, colors, frame, x0, y0, w, h, thread_count);
  // The layer is done in bands of rows, each by one thread: a pixel adds up its triangles in
  // mesh order whatever the thread count, and its band is composited while still in cache.
  const int bands = (h + kBandRows - 1) / kBandRows;
  const draw_detail::TileBins bins = draw_detail::bin_by_tile(bands, snapped.size(), thread_count, [&](std::size_t k, auto&& add) {
    for (int b = (snapped[k].py0 - y0) / kBandRows; b <= (snapped[k].py1 - y0) / kBandRows; ++b) add(b);
  });
  draw_detail::run_tiles(bins, thread_count, [&](int b) {
    const int row0 = b * kBandRows, row1 = std::min(h, row0 + kBandRows) - 1;
    std::vector<float> band(static_cast<std::size_t>(row1 - row0 + 1) * w * 4, 0.0f);
    for (std::size_t e = bins.first[b]; e < bins.first[b + 1]; ++e)
      cover_rows(snapped[bins.items[e]], spa, x0, y0, w, row0, row0, row1, band.data());
    // "Over": frame = layer + frame · (1 − layer alpha). Folded meshes may cover a sample
    // twice; their layer alpha is normalised back to at most 1.
    for (int y = row0; y <= row1; ++y) {
      for (int x = 0; x < w; ++x) {
        float* src = &band[(static_cast<std::size_t>(y - row0) * w + x) * 4];
        if (src[3] == 0.0f) continue;
        if (src[3] > 1.0f) {
          const float s = 1.0f / src[3];
          for (int k = 0; k < 4; ++k) src[k] *= s;
        }
        float* dst = &frame.rgba[(static_cast<std::size_t>(y + y0) * frame.width + (x + x0)) * 4];
        const float keep = 1.0f - src[3];
        for (int k = 0; k < 4; ++k) dst[k] = src[k] + dst[k] * keep;
      }
    }
  });
}

}  // namespace livecanvas

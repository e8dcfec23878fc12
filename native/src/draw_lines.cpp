#include "livecanvas/draw_lines.h"

#include "clip_segment.h"
#include "parallel_tiles.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace livecanvas {
namespace {

constexpr double kSub = 256.0;  // endpoints are snapped to 1/kSub px
// Segments are clipped to the frame grown by kGuard on every side before snapping, so that
// local coordinates stay small enough (< 2^23 px) to be exact with 8 fractional bits. The
// guard exceeds half the largest width, so a clipped end never shows in the frame.
constexpr double kGuard = 2097152.0;  // 2^21 px
static_assert(kGuard > kMaxDrawRadius, "the guard band must hide clipped butt ends");
// Spans are widened by this much so that rounding never drops a pixel with coverage; the
// extra pixels get coverage 0 and are skipped.
constexpr double kSpanMargin = 1e-6;

// A visible line in its own pixel frame: local coordinates are relative to pixel (ox, oy) and
// exact (multiples of 1/kSub), so everything computed from them is the same for the line
// moved by whole pixels.
struct Line {
  std::int64_t ox, oy;
  double ax, ay;    // start, local (in [0, 1)²)
  double ux, uy;    // unit direction a → b; the normal is (−uy, ux)
  double len;       // segment length
  double hw;        // half width
  double h;         // half the length of a pixel square's projection on u (and on the normal)
  double pa, pb;    // max and min of |ux|, |uy|
  double inv_pa, inv_ramp;  // 1 / pa, 1 / (2 pa pb) (0 when pb = 0)
  double quad[4][2];  // rectangle corners, local, in order around it
  int x0, x1, y0, y1;  // pixels its bounding box touches, clipped to the frame (inclusive)
  float color[4];
};


// The quad's non-horizontal edges, for spans: a horizontal edge's ends belong to its
// neighbours, which are not horizontal.
struct Edges {
  int count = 0;
  double y_lo[4], y_hi[4], x_at_lo[4], slope[4];  // x = x_at_lo + (y − y_lo) · slope
  explicit Edges(const double (&q)[4][2]) {
    for (int k = 0; k < 4; ++k) {
      const double* p = q[k];
      const double* r = q[(k + 1) % 4];
      if (p[1] == r[1]) continue;
      const double* lo = p[1] < r[1] ? p : r;
      const double* hi = p[1] < r[1] ? r : p;
      y_lo[count] = lo[1];
      y_hi[count] = hi[1];
      x_at_lo[count] = lo[0];
      slope[count] = (hi[0] - lo[0]) / (hi[1] - lo[1]);
      ++count;
    }
  }
};

// x-extent of the convex quad's part within ylo <= y <= yhi: the extreme x of each edge over
// the y-range it shares with the band (a linear function is extreme at the ends of a range).
// False when the quad misses the band. Rounding errors (~1e-12 px) are far below the margin
// callers add, so no pixel with coverage is ever left out.
bool span_in_band(const Edges& e, double ylo, double yhi, double& xmin, double& xmax) {
  xmin = std::numeric_limits<double>::infinity();
  xmax = -xmin;
  for (int k = 0; k < e.count; ++k) {
    const double y0 = std::max(ylo, e.y_lo[k]), y1 = std::min(yhi, e.y_hi[k]);
    if (y0 > y1) continue;
    const double xa = e.x_at_lo[k] + (y0 - e.y_lo[k]) * e.slope[k];
    const double xb = e.x_at_lo[k] + (y1 - e.y_lo[k]) * e.slope[k];
    xmin = std::min(xmin, std::min(xa, xb));
    xmax = std::max(xmax, std::max(xa, xb));
  }
  return xmin <= xmax;
}

// Fraction of a pixel square lying at (signed) distance <= t from its centre, measured along
// a unit vector with |components| pa >= pb: the square's projection is the sum of two uniform
// distributions, widths pa and pb, so its density is a trapezoid of support pa + pb.
// inv_pa = 1 / pa, inv_ramp = 1 / (2 pa pb) (unused when pb = 0).
double projected_cdf(double t, double pa, double pb, double inv_pa, double inv_ramp) {
  const double u = t + 0.5 * (pa + pb);  // from the near end of the support
  if (u <= 0.0) return 0.0;
  if (u >= pa + pb) return 1.0;
  if (u < pb) return u * u * inv_ramp;  // pb > 0 here
  if (u <= pa) return (u - 0.5 * pb) * inv_pa;
  const double v = pa + pb - u;  // pb > 0 here too
  return 1.0 - v * v * inv_ramp;
}

// Area of the pixel square (centred at the origin) where c0 + cx·x + cy·y >= 0 for all four
// half-planes: Sutherland–Hodgman, then the shoelace formula. Coordinates relative to the
// pixel keep the products small and the result exact to rounding even far along a line.
// Every plane's (cx, cy) is a unit vector whose |components| sum to 2h, so the square's
// corners reach at most h below c0: a plane with c0 >= h leaves the square whole.
double clipped_square_area(const double (&planes)[4][3], double h) {
  double poly[2][12][2];
  int count = 4;
  const double square[4][2] = {{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}};
  std::copy(&square[0][0], &square[0][0] + 8, &poly[0][0][0]);
  int cur = 0;
  for (const auto& g : planes) {
    if (g[0] >= h) continue;
    const int nxt = 1 - cur;
    double gv[12];
    for (int k = 0; k < count; ++k) gv[k] = g[0] + g[1] * poly[cur][k][0] + g[2] * poly[cur][k][1];
    int out = 0;
    for (int k = 0, m = count - 1; k < count; m = k++) {  // edge m → k
      const double* p = poly[cur][m];
      const double* r = poly[cur][k];
      const double gp = gv[m], gr = gv[k];
      if ((gp >= 0.0) != (gr >= 0.0)) {
        const double f = gp / (gp - gr);
        poly[nxt][out][0] = p[0] + f * (r[0] - p[0]);
        poly[nxt][out][1] = p[1] + f * (r[1] - p[1]);
        ++out;
      }
      if (gr >= 0.0) {
        poly[nxt][out][0] = r[0];
        poly[nxt][out][1] = r[1];
        ++out;
      }
    }
    count = out;  // a convex polygon cut by a line gains at most one vertex: <= 8 here
    cur = nxt;
    if (count < 3) return 0.0;
  }
  double twice = 0.0;
  for (int k = 0, m = count - 1; k < count; m = k++) twice += poly[cur][m][0] * poly[cur][k][1] - poly[cur][k][0] * poly[cur][m][1];
  return 0.5 * std::abs(twice);
}

// Area of line ∩ pixel whose lower-left corner is (X, Y) in the line's local frame.
double coverage(const Line& l, double X, double Y) {
  const double px = X + 0.5 - l.ax, py = Y + 0.5 - l.ay;  // pixel centre relative to a
  const double s = -l.uy * px + l.ux * py;                 // across
  const double t = l.ux * px + l.uy * py;                  // along
  if (std::abs(s) - l.h >= l.hw) return 0.0;
  if (t + l.h <= 0.0 || t - l.h >= l.len) return 0.0;
  // The square lies within the segment's extent: only the two long sides cut it.
  if (t - l.h >= 0.0 && t + l.h <= l.len) {
    if (std::abs(s) + l.h <= l.hw) return 1.0;  // the square is inside the band
    return projected_cdf(l.hw - s, l.pa, l.pb, l.inv_pa, l.inv_ramp) - projected_cdf(-l.hw - s, l.pa, l.pb, l.inv_pa, l.inv_ramp);
  }
  // Near an end: cut the square by all four sides, in coordinates relative to its centre.
  const double planes[4][3] = {
      {l.hw - s, l.uy, -l.ux},  // s' <= hw
      {l.hw + s, -l.uy, l.ux},  // s' >= −hw
      {t, l.ux, l.uy},          // t' >= 0
      {l.len - t, -l.ux, -l.uy},  // t' <= len
  };
  return clipped_square_area(planes, l.h);
}

// Integer pixel range [first, last] (local) of a span, widened against rounding.
void span_pixels(double xmin, double xmax, std::int64_t& first, std::int64_t& last) {
  first = static_cast<std::int64_t>(std::floor(xmin - kSpanMargin));
  last = static_cast<std::int64_t>(std::ceil(xmax + kSpanMargin)) - 1;
}

// Composites the part of line l in rows [ty0, ty1] and columns [tx0, tx1] (inclusive).
void draw_line_in_tile(const Line& l, int tx0, int tx1, int ty0, int ty1, Frame& frame) {
  const int y0 = std::max(l.y0, ty0), y1 = std::min(l.y1, ty1);
  const int cx0 = std::max(l.x0, tx0), cx1 = std::min(l.x1, tx1);
  if (y0 > y1 || cx0 > cx1) return;
  const Edges edges(l.quad);
  for (int j = y0; j <= y1; ++j) {
    const double Y = static_cast<double>(j - l.oy);
    double xmin, xmax;
    if (!span_in_band(edges, Y - kSpanMargin, Y + 1.0 + kSpanMargin, xmin, xmax)) continue;
    std::int64_t first, last;
    span_pixels(xmin, xmax, first, last);
    const int i0 = static_cast<int>(std::max<std::int64_t>(cx0, l.ox + first));
    const int i1 = static_cast<int>(std::min<std::int64_t>(cx1, l.ox + last));
    float* row = frame.rgba + (static_cast<std::size_t>(j) * frame.width) * 4;
    for (int i = i0; i <= i1; ++i) {
      const float c = static_cast<float>(std::min(1.0, coverage(l, static_cast<double>(i - l.ox), Y)));
      if (!(c > 0.0f)) continue;
      draw_detail::over(row + static_cast<std::size_t>(i) * 4, l.color, c);
    }
  }
}

}  // namespace

void draw_lines(const Points2& a, const Points2& b, const Eigen::VectorXd& widths,
                const Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor>& colors,
                const DrawSettings& settings, Frame& frame, bool blank) {
  // Everything is checked before the frame is touched.
  const Eigen::Index n = a.rows();
  if (n > kMaxDrawPrimitives)
    throw std::invalid_argument("too many lines: " + std::to_string(n) + " (at most " + std::to_string(kMaxDrawPrimitives) + ")");
  if (b.rows() != n)
    throw std::invalid_argument("need as many end points as start points: " + std::to_string(b.rows()) + " for " + std::to_string(n));
  if (widths.size() != n)
    throw std::invalid_argument("need one width per line: " + std::to_string(widths.size()) + " widths for " + std::to_string(n) + " lines");
  if (colors.rows() != n)
    throw std::invalid_argument("need one colour per line: " + std::to_string(colors.rows()) + " colours for " + std::to_string(n) + " lines");
  draw_detail::check_frame(frame);
  const int threads = draw_detail::thread_count(settings);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!std::isfinite(a(i, 0)) || !std::isfinite(a(i, 1)) || !std::isfinite(b(i, 0)) || !std::isfinite(b(i, 1)))
      throw std::invalid_argument("line " + std::to_string(i) + " has a non-finite end point");
    if (!std::isfinite(widths(i)) || widths(i) < 0.0 || widths(i) > kMaxDrawRadius)
      throw std::invalid_argument("line " + std::to_string(i) + " has width " + std::to_string(widths(i)) +
                                  "; widths must be finite and in [0, 1e6] px");
    for (int k = 0; k < 4; ++k)
      if (!std::isfinite(colors(i, k))) throw std::invalid_argument("line " + std::to_string(i) + " has a non-finite colour");
  }

  const int w = frame.width, h = frame.height;
  std::vector<Line> lines;
  lines.reserve(static_cast<std::size_t>(std::min<Eigen::Index>(n, 1 << 20)));  // grows past that
  for (Eigen::Index i = 0; i < n; ++i) {
    const double hw = 0.5 * widths(i);
    if (hw == 0.0) continue;
    if (colors(i, 0) == 0.0f && colors(i, 1) == 0.0f && colors(i, 2) == 0.0f && colors(i, 3) == 0.0f) continue;
    double px = a(i, 0), py = a(i, 1), qx = b(i, 0), qy = b(i, 1);
    // The rectangle lies within hw of the segment: cull on the segment's box grown by hw.
    if (std::max(px, qx) + hw <= 0.0 || std::max(py, qy) + hw <= 0.0 || std::min(px, qx) - hw >= w ||
        std::min(py, qy) - hw >= h)
      continue;
    double s0, s1;
    if (!draw_detail::clip_segment(px, py, qx, qy, -kGuard, -kGuard, w + kGuard, h + kGuard, s0, s1)) continue;
    const auto pkx = static_cast<std::int64_t>(std::nearbyint(px * kSub)), pky = static_cast<std::int64_t>(std::nearbyint(py * kSub));
    const auto qkx = static_cast<std::int64_t>(std::nearbyint(qx * kSub)), qky = static_cast<std::int64_t>(std::nearbyint(qy * kSub));
    if (pkx == qkx && pky == qky) continue;  // zero length: butt caps cover nothing
    const std::int64_t sub = static_cast<std::int64_t>(kSub);
    Line l;
    l.ox = draw_detail::floor_div(pkx, sub);
    l.oy = draw_detail::floor_div(pky, sub);
    l.ax = static_cast<double>(pkx - l.ox * sub) / kSub;
    l.ay = static_cast<double>(pky - l.oy * sub) / kSub;
    const double bx = static_cast<double>(qkx - l.ox * sub) / kSub, by = static_cast<double>(qky - l.oy * sub) / kSub;
    const double dx = bx - l.ax, dy = by - l.ay;
    l.len = std::sqrt(dx * dx + dy * dy);
    l.ux = dx / l.len;
    l.uy = dy / l.len;
    l.hw = hw;
    l.pa = std::max(std::abs(l.ux), std::abs(l.uy));
    l.pb = std::min(std::abs(l.ux), std::abs(l.uy));
    l.h = 0.5 * (l.pa + l.pb);
    l.inv_pa = 1.0 / l.pa;
    l.inv_ramp = l.pb > 0.0 ? 1.0 / (2.0 * l.pa * l.pb) : 0.0;
    const double nx = -l.uy * hw, ny = l.ux * hw;
    const double quad[4][2] = {{l.ax + nx, l.ay + ny}, {bx + nx, by + ny}, {bx - nx, by - ny}, {l.ax - nx, l.ay - ny}};
    std::copy(&quad[0][0], &quad[0][0] + 8, &l.quad[0][0]);
    double lo_x = quad[0][0], hi_x = lo_x, lo_y = quad[0][1], hi_y = lo_y;
    for (const auto& c : quad) {
      lo_x = std::min(lo_x, c[0]);
      hi_x = std::max(hi_x, c[0]);
      lo_y = std::min(lo_y, c[1]);
      hi_y = std::max(hi_y, c[1]);
    }
    std::int64_t fx, lx, fy, ly;
    span_pixels(lo_x, hi_x, fx, lx);
    span_pixels(lo_y, hi_y, fy, ly);
    l.x0 = static_cast<int>(std::max<std::int64_t>(0, l.ox + fx));
    l.x1 = static_cast<int>(std::min<std::int64_t>(w - 1, l.ox + lx));
    l.y0 = static_cast<int>(std::max<std::int64_t>(0, l.oy + fy));
    l.y1 = static_cast<int>(std::min<std::int64_t>(h - 1, l.oy + ly));
    if (l.x0 > l.x1 || l.y0 > l.y1) continue;
    for (int k = 0; k < 4; ++k) l.color[k] = colors(i, k);
    lines.push_back(l);
  }
  if (lines.empty()) return draw_detail::nothing_to_draw(frame, blank);

  // Bins in line order. Per band of tile rows only the tiles under the line's span there are
  // listed, so a long diagonal line is not given every tile of its bounding box.
  constexpr int T = draw_detail::kTile;
  const draw_detail::TileGrid grid(w, h, T);
  const draw_detail::TileBins bins = draw_detail::bin_by_tile(grid.count(), lines.size(), threads, [&](std::size_t k, auto&& add) {
    const Line& l = lines[k];
    const Edges edges(l.quad);
    for (int ty = l.y0 / T; ty <= l.y1 / T; ++ty) {
      const int r0 = std::max(l.y0, ty * T), r1 = std::min(l.y1, ty * T + T - 1);
      double xmin, xmax;
      if (!span_in_band(edges, static_cast<double>(r0 - l.oy) - kSpanMargin, static_cast<double>(r1 + 1 - l.oy) + kSpanMargin, xmin, xmax))
        continue;
      std::int64_t first, last;
      span_pixels(xmin, xmax, first, last);
      const std::int64_t c0 = std::max<std::int64_t>(l.x0, l.ox + first), c1 = std::min<std::int64_t>(l.x1, l.ox + last);
      for (std::int64_t tx = c0 / T; tx <= c1 / T && c0 <= c1; ++tx) add(ty * grid.tiles_x + static_cast<int>(tx));
    }
  });

  draw_detail::draw_tiles(frame, grid, bins, threads, blank, [&](int t, int tx0, int tx1, int ty0, int ty1) {
    const std::size_t end = bins.first[t + 1];
    for (std::size_t k = bins.first[t]; k < end; ++k) {
#if defined(__GNUC__)
      // The tile's lines are scattered through the array: ask for later ones early.
      if (k + 4 < end) {
        const char* next = reinterpret_cast<const char*>(&lines[bins.items[k + 4]]);
        for (std::size_t off = 0; off < sizeof(Line); off += 64) __builtin_prefetch(next + off);
      }
#endif
      draw_line_in_tile(lines[bins.items[k]], tx0, tx1, ty0, ty1, frame);
    }
  });
}

}  // namespace livecanvas

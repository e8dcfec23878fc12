#include "livecanvas/draw_dots.h"

#include "parallel_tiles.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace livecanvas {
namespace {

constexpr double kSub = 256.0;  // centres are snapped to 1/kSub px
constexpr double kHalfPi = 1.57079632679489661923;

// A visible dot in its own pixel frame: the centre is pixel (ci, cj) plus (fx, fy) in [0, 1)²,
// both exact, so anything computed from (i − ci) − fx is the same for the dot moved by whole
// pixels.
struct Dot {
  std::int64_t ci, cj;
  double fx, fy, r;
  int x0, x1, y0, y1;  // pixels its bounding box touches, clipped to the frame (inclusive)
  float color[4];
};

// Splits a centre coordinate, snapped to 1/kSub px, into whole pixel and fraction.
void split(double c, std::int64_t& whole, double& frac) {
  const auto k = static_cast<std::int64_t>(std::nearbyint(c * kSub));
  const std::int64_t sub = static_cast<std::int64_t>(kSub);
  whole = k >= 0 ? k / sub : -((-k + sub - 1) / sub);  // floor division
  frac = static_cast<double>(k - whole * sub) / kSub;
}

// A corner line of the pixel grid, x = t relative to the centre, prepared for P below.
struct Corner {
  double t;     // |t| clamped to r
  double q;     // Q(t) = area of disc ∩ {0 ≤ X, 0 ≤ Y ≤ t} = (t·√(r²−t²) + r²·asin(t/r)) / 2
  double sign;  // of the unclamped coordinate
};

Corner corner(double t, double r, double r2) {
  Corner c;
  c.sign = t < 0.0 ? -1.0 : 1.0;
  c.t = std::min(std::abs(t), r);
  c.q = c.t >= r ? 0.5 * r2 * kHalfPi : 0.5 * (c.t * std::sqrt(r2 - c.t * c.t) + r2 * std::asin(c.t / r));
  return c;
}

// P(x, y) = signed area of disc ∩ [0, x] × [0, y] (odd in x and in y, by the disc's
// symmetry), so that area(disc ∩ [x0, x1] × [y0, y1]) = P(x1, y1) − P(x0, y1) − P(x1, y0) +
// P(x0, y0). For x, y >= 0: when (x, y) is inside the disc the rectangle is too, P = x·y;
// otherwise no point of the disc has X > x and Y > y, so the strips X <= x and Y <= y of the
// quarter disc together cover it, and their overlap is P = Q(x) + Q(y) − π r²/4.
inline double corner_area(const Corner& x, const Corner& y, double r2, double quarter) {
  const double a = x.t * x.t + y.t * y.t <= r2 ? x.t * y.t : x.q + y.q - quarter;
  return x.sign * y.sign * a;
}

// Composites the part of dot d inside the tile [tx0, tx1] × [ty0, ty1] (pixels, inclusive).
// Each row splits into pixels fully inside the disc (coverage exactly 1, so opaque dots are
// exactly opaque), boundary pixels (exact area) and pixels outside (skipped). The split and
// the areas are computed from the row's and column's offsets to the centre alone, so every
// pixel gets the same value whichever tile it is drawn in and wherever the dot is.
void draw_dot_in_tile(const Dot& d, int tx0, int tx1, int ty0, int ty1, Frame& frame) {
  const int x0 = std::max(d.x0, tx0), x1 = std::min(d.x1, tx1);
  const int y0 = std::max(d.y0, ty0), y1 = std::min(d.y1, ty1);
  if (x0 > x1 || y0 > y1) return;
  const double r = d.r, r2 = r * r, quarter = 0.5 * r2 * kHalfPi;
  // Corner lines relative to the centre, exact (see Dot).
  Corner cx[draw_detail::kTile + 1], cy[draw_detail::kTile + 1];
  for (int i = x0; i <= x1 + 1; ++i) cx[i - x0] = corner(static_cast<double>(i - d.ci) - d.fx, r, r2);
  for (int j = y0; j <= y1 + 1; ++j) cy[j - y0] = corner(static_cast<double>(j - d.cj) - d.fy, r, r2);
  for (int j = y0; j <= y1; ++j) {
    const double ya = static_cast<double>(j - d.cj) - d.fy, yb = ya + 1.0;
    const double y_near = ya > 0.0 ? ya : (yb < 0.0 ? -yb : 0.0);
    const double y_far = std::max(-ya, yb);
    if (y_near >= r) continue;
    // Local columns X = i − ci touching the disc: nearest x-offset < reach, i.e.
    // X − fx < reach and X + 1 − fx > −reach.
    const double reach = std::sqrt(r2 - y_near * y_near);
    const int b0 = static_cast<int>(std::max<double>(x0, static_cast<double>(d.ci) + std::floor(d.fx - reach)));
    const int b1 = static_cast<int>(std::min<double>(x1, static_cast<double>(d.ci) + std::ceil(d.fx + reach) - 1.0));
    // Columns fully inside: farthest x-offset <= inner, i.e. X >= fx − inner, X + 1 <= fx + inner.
    int i0 = b1 + 1, i1 = b1;  // empty unless the row has an inside part
    if (y_far < r) {
      const double inner = std::sqrt(r2 - y_far * y_far);
      const double lo = std::ceil(d.fx - inner), hi = std::floor(d.fx + inner) - 1.0;
      if (lo <= hi) {
        i0 = static_cast<int>(std::max<double>(b0, static_cast<double>(d.ci) + lo));
        i1 = static_cast<int>(std::min<double>(b1, static_cast<double>(d.ci) + hi));
        if (i0 > i1) i0 = b1 + 1, i1 = b1;
      }
    }
    const Corner& c0 = cy[j - y0];
    const Corner& c1 = cy[j - y0 + 1];
    float* row = frame.rgba + (static_cast<std::size_t>(j) * frame.width) * 4;
    // Boundary pixels [from, to): each corner's P is computed once and handed on to the next
    // pixel of the run (the same value it would get computed afresh).
    auto boundary_run = [&](int from, int to) {
      if (from >= to) return;
      double p0 = corner_area(cx[from - x0], c0, r2, quarter), p1 = corner_area(cx[from - x0], c1, r2, quarter);
      for (int i = from; i < to; ++i) {
        const Corner& e1 = cx[i - x0 + 1];
        const double q0 = corner_area(e1, c0, r2, quarter), q1 = corner_area(e1, c1, r2, quarter);
        const float c = static_cast<float>(std::min(1.0, q1 - p1 - q0 + p0));
        if (c > 0.0f) draw_detail::over(row + static_cast<std::size_t>(i) * 4, d.color, c);
        p0 = q0;
        p1 = q1;
      }
    };
    boundary_run(b0, std::min(i0, b1 + 1));
    for (int i = i0; i <= i1; ++i) draw_detail::over(row + static_cast<std::size_t>(i) * 4, d.color, 1.0f);
    boundary_run(std::max(i0, i1 + 1), b1 + 1);
  }
}

}  // namespace

void draw_dots(const Points2& centers, const Eigen::VectorXd& radii,
               const Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor>& colors,
               const DrawSettings& settings, Frame& frame, bool blank) {
  // Everything is checked before the frame is touched.
  const Eigen::Index n = centers.rows();
  if (n > kMaxDrawPrimitives)
    throw std::invalid_argument("too many dots: " + std::to_string(n) + " (at most " + std::to_string(kMaxDrawPrimitives) + ")");
  if (radii.size() != n)
    throw std::invalid_argument("need one radius per dot: " + std::to_string(radii.size()) + " radii for " + std::to_string(n) + " centres");
  if (colors.rows() != n)
    throw std::invalid_argument("need one colour per dot: " + std::to_string(colors.rows()) + " colours for " + std::to_string(n) + " centres");
  draw_detail::check_frame(frame);
  const int threads = draw_detail::thread_count(settings);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!std::isfinite(centers(i, 0)) || !std::isfinite(centers(i, 1)))
      throw std::invalid_argument("dot " + std::to_string(i) + " has a non-finite centre");
    if (!std::isfinite(radii(i)) || radii(i) < 0.0 || radii(i) > kMaxDrawRadius)
      throw std::invalid_argument("dot " + std::to_string(i) + " has radius " + std::to_string(radii(i)) +
                                  "; radii must be finite and in [0, 1e6] px");
    for (int k = 0; k < 4; ++k)
      if (!std::isfinite(colors(i, k))) throw std::invalid_argument("dot " + std::to_string(i) + " has a non-finite colour");
  }

  // Visible dots, in input order. Culling is on the unsnapped disc; a disc that only touches
  // the frame's edge covers no area in it.
  const int w = frame.width, h = frame.height;
  auto visible = [&](Eigen::Index i) {
    const double x = centers(i, 0), y = centers(i, 1), r = radii(i);
    if (r == 0.0) return false;
    if (colors(i, 0) == 0.0f && colors(i, 1) == 0.0f && colors(i, 2) == 0.0f && colors(i, 3) == 0.0f) return false;
    return !(x + r <= 0.0 || y + r <= 0.0 || x - r >= w || y - r >= h);
  };
  std::size_t count = 0;
  for (Eigen::Index i = 0; i < n; ++i) count += visible(i);
  std::vector<Dot> dots;
  dots.reserve(count);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!visible(i)) continue;
    const double r = radii(i);
    Dot d;
    split(centers(i, 0), d.ci, d.fx);
    split(centers(i, 1), d.cj, d.fy);
    d.r = r;
    // The box in the dot's own frame, then placed (|ci| <= 32768 + 1e6, no overflow).
    const double bx0 = std::floor(d.fx - r), bx1 = std::ceil(d.fx + r) - 1.0;
    const double by0 = std::floor(d.fy - r), by1 = std::ceil(d.fy + r) - 1.0;
    d.x0 = static_cast<int>(std::max<double>(0.0, static_cast<double>(d.ci) + bx0));
    d.x1 = static_cast<int>(std::min<double>(w - 1, static_cast<double>(d.ci) + bx1));
    d.y0 = static_cast<int>(std::max<double>(0.0, static_cast<double>(d.cj) + by0));
    d.y1 = static_cast<int>(std::min<double>(h - 1, static_cast<double>(d.cj) + by1));
    if (d.x0 > d.x1 || d.y0 > d.y1) continue;
    for (int k = 0; k < 4; ++k) d.color[k] = colors(i, k);
    dots.push_back(d);
  }
  if (dots.empty()) return draw_detail::nothing_to_draw(frame, blank);

  // Bins in dot order: each tile composites its dots bottom to top.
  const draw_detail::TileGrid grid(w, h);
  const draw_detail::TileBins bins = draw_detail::bin_by_box(grid, dots.data(), dots.size(), threads);

  draw_detail::draw_tiles(frame, grid, bins, threads, blank, [&](int t, int tx0, int tx1, int ty0, int ty1) {
    const std::size_t end = bins.first[t + 1];
    for (std::size_t k = bins.first[t]; k < end; ++k) {
#if defined(__GNUC__)
      // The tile's dots are scattered through the array: ask for later ones early.
      if (k + 4 < end) __builtin_prefetch(&dots[bins.items[k + 4]]);
#endif
      draw_dot_in_tile(dots[bins.items[k]], tx0, tx1, ty0, ty1, frame);
    }
  });
}

}  // namespace livecanvas

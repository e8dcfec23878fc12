#include "livecanvas/painterly_strokes.h"

#include "livecanvas/deterministic_random.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace livecanvas {
namespace {

constexpr double kMaxBrushRadius = 1e4;  // px; beyond this the input is surely a mistake
constexpr int kMaxSide = 32768;
constexpr int kMaxStrokeLength = 100000;
// A luminance gradient (per px, after Sobel's normalisation) below this counts as vanished:
// flat regions of the blurred reference are exactly flat (the blur of a constant is the same
// constant everywhere), so this only has to sit above float noise.
constexpr double kVanishingGradient = 1e-6;
constexpr float kFar = std::numeric_limits<float>::infinity();  // the unpainted canvas's error

// An image of `channels` floats per pixel, row-major, row 0 at the bottom.
struct Image {
  int w = 0, h = 0, channels = 0;
  std::vector<float> v;
  Image() = default;
  Image(int w_, int h_, int c_) : w(w_), h(h_), channels(c_), v(static_cast<std::size_t>(w_) * h_ * c_, 0.0f) {}
  float* at(int i, int j) { return &v[(static_cast<std::size_t>(j) * w + i) * channels]; }
  const float* at(int i, int j) const { return &v[(static_cast<std::size_t>(j) * w + i) * channels]; }
};

// Normalised Gaussian weights for offsets −r … r. The radius 3σ keeps all but 0.3% of the
// weight; it is capped at the image size, past which clamped edges repeat anyway.
std::vector<float> gaussian_kernel(double sigma, int cap) {
  const int r = static_cast<int>(std::min<double>(std::ceil(3.0 * sigma), cap));
  std::vector<double> w(static_cast<std::size_t>(2 * r + 1));
  double sum = 0.0;
  for (int t = -r; t <= r; ++t) sum += w[t + r] = std::exp(-0.5 * (t * t) / (sigma * sigma));
  std::vector<float> k(w.size());
  for (std::size_t t = 0; t < w.size(); ++t) k[t] = static_cast<float>(w[t] / sum);
  return k;
}

// Separable Gaussian blur of a 4-channel image, edges clamped. Both passes are written as
// sums of whole shifted rows (out += w_t · row shifted by t), in a fixed order of t, which
// the compiler vectorises and which gives the same bits every run.
Image blur(const Image& in, double sigma) {
  if (!(sigma > 0.05)) return in;  // the kernel would be a single tap of weight ~1
  const int w = in.w, h = in.h;
  const std::vector<float> k = gaussian_kernel(sigma, std::max(w, h));
  const int r = static_cast<int>(k.size() / 2);
  Image tmp(w, h, 4), out(w, h, 4);
  std::vector<float> pad(static_cast<std::size_t>(w + 2 * r) * 4);
  for (int j = 0; j < h; ++j) {
    const float* src = in.at(0, j);
    for (int i = -r; i < w + r; ++i) {
      const float* p = src + static_cast<std::size_t>(std::clamp(i, 0, w - 1)) * 4;
      std::copy(p, p + 4, &pad[static_cast<std::size_t>(i + r) * 4]);
    }
    float* dst = tmp.at(0, j);
    const std::size_t n = static_cast<std::size_t>(w) * 4;
    for (int t = 0; t <= 2 * r; ++t) {
      const float wt = k[t];
      const float* s = &pad[static_cast<std::size_t>(t) * 4];
      for (std::size_t m = 0; m < n; ++m) dst[m] += wt * s[m];
    }
  }
  for (int j = 0; j < h; ++j) {
    float* dst = out.at(0, j);
    const std::size_t n = static_cast<std::size_t>(w) * 4;
    for (int t = -r; t <= r; ++t) {
      const float wt = k[t + r];
      const float* s = tmp.at(0, std::clamp(j + t, 0, h - 1));
      for (std::size_t m = 0; m < n; ++m) dst[m] += wt * s[m];
    }
  }
  return out;
}

inline double rgb_distance(const float* a, const float* b) {
  const double dr = a[0] - b[0], dg = a[1] - b[1], db = a[2] - b[2];
  return std::sqrt(dr * dr + dg * dg + db * db);
}

// The canvas painted so far: straight RGB and whether a stroke has covered the pixel (an
// unpainted pixel is "infinitely far" from every colour).
struct Canvas {
  Image rgb;
  std::vector<std::uint8_t> painted;
};

// Pixel range [first, last] whose centres (index + 0.5) lie in [lo, hi], clipped to [0, n).
inline bool centre_range(double lo, double hi, int n, int& first, int& last) {
  first = static_cast<int>(std::max(0.0, std::ceil(lo - 0.5)));
  last = static_cast<int>(std::min(n - 1.0, std::floor(hi - 0.5)));
  return first <= last;
}

// Paints the pixels whose centres lie within r of segment a → b (a point when a = b): an
// opaque, hard-edged capsule, enough to tell the next layer what is already covered.
void fill_capsule(Canvas& c, double ax, double ay, double bx, double by, double r, const float* color) {
  const Image& img = c.rgb;
  int j0, j1;
  if (!centre_range(std::min(ay, by) - r, std::max(ay, by) + r, img.h, j0, j1)) return;
  const double dx = bx - ax, dy = by - ay, len = std::sqrt(dx * dx + dy * dy);
  for (int j = j0; j <= j1; ++j) {
    const double yc = j + 0.5;
    // The row's interval: the end discs and, between them, the band of half width r.
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& e : {std::pair<double, double>{ax, ay}, std::pair<double, double>{bx, by}}) {
      const double ey = yc - e.second;
      if (ey * ey > r * r) continue;
      const double half = std::sqrt(r * r - ey * ey);
      lo = std::min(lo, e.first - half);
      hi = std::max(hi, e.first + half);
    }
    if (len > 0.0) {
      // Points a + t·(b − a) + s·n with t in [0, 1], |s| <= r, n the unit normal: on this
      // row, linear constraints on x.
      const double ux = dx / len, uy = dy / len;
      double xlo = -std::numeric_limits<double>::infinity(), xhi = -xlo;
      auto constrain = [&](double coef, double offset, double lo_v, double hi_v) {
        // lo_v <= coef·x + offset <= hi_v
        if (coef == 0.0) {
          if (offset < lo_v || offset > hi_v) xlo = 1.0, xhi = 0.0;
          return;
        }
        double p = (lo_v - offset) / coef, q = (hi_v - offset) / coef;
        if (p > q) std::swap(p, q);
        xlo = std::max(xlo, p);
        xhi = std::min(xhi, q);
      };
      // along: ux·(x − ax) + uy·(yc − ay) in [0, len]; across: −uy·(x − ax) + ux·(yc − ay) in [−r, r]
      constrain(ux, -ux * ax + uy * (yc - ay), 0.0, len);
      constrain(-uy, uy * ax + ux * (yc - ay), -r, r);
      if (xlo <= xhi) {
        lo = std::min(lo, xlo);
        hi = std::max(hi, xhi);
      }
    }
    int i0, i1;
    if (!(lo <= hi) || !centre_range(lo, hi, img.w, i0, i1)) continue;
    for (int i = i0; i <= i1; ++i) {
      std::copy(color, color + 3, c.rgb.at(i, j));
      c.painted[static_cast<std::size_t>(j) * img.w + i] = 1;
    }
  }
}

struct PlannedStroke {
  std::vector<double> xy;  // control points, x y x y …
  float color[4];
};

void paint_stroke(Canvas& c, const PlannedStroke& s, double r) {
  const std::size_t n = s.xy.size() / 2;
  if (n == 1) {
    fill_capsule(c, s.xy[0], s.xy[1], s.xy[0], s.xy[1], r, s.color);
    return;
  }
  for (std::size_t k = 0; k + 1 < n; ++k) fill_capsule(c, s.xy[2 * k], s.xy[2 * k + 1], s.xy[2 * k + 2], s.xy[2 * k + 3], r, s.color);
}

void check_settings(const PainterlySettings& s) {
  if (s.brush_radii.empty()) throw std::invalid_argument("painterly_strokes: the brush list is empty");
  for (std::size_t i = 0; i < s.brush_radii.size(); ++i) {
    const double r = s.brush_radii[i];
    if (!std::isfinite(r) || r <= 0.0 || r > kMaxBrushRadius)
      throw std::invalid_argument("painterly_strokes: brush radius " + std::to_string(i) + " is " + std::to_string(r) +
                                  "; radii must be finite and in (0, 1e4] px");
    if (i > 0 && !(r < s.brush_radii[i - 1]))
      throw std::invalid_argument("painterly_strokes: brush radii must decrease strictly (largest first), but radius " +
                                  std::to_string(i) + " = " + std::to_string(r) + " follows " + std::to_string(s.brush_radii[i - 1]));
  }
  if (!std::isfinite(s.threshold) || s.threshold < 0.0)
    throw std::invalid_argument("painterly_strokes: threshold must be finite and >= 0, got " + std::to_string(s.threshold));
  if (!std::isfinite(s.blur_factor) || s.blur_factor < 0.0 || s.blur_factor > 100.0)
    throw std::invalid_argument("painterly_strokes: blur_factor must be in [0, 100], got " + std::to_string(s.blur_factor));
  if (!std::isfinite(s.grid_factor) || s.grid_factor <= 0.0 || s.grid_factor > 100.0)
    throw std::invalid_argument("painterly_strokes: grid_factor must be in (0, 100], got " + std::to_string(s.grid_factor));
  if (s.max_length < 1 || s.max_length > kMaxStrokeLength)
    throw std::invalid_argument("painterly_strokes: max_length must be in [1, 100000], got " + std::to_string(s.max_length));
  if (s.min_length < 0 || s.min_length > s.max_length)
    throw std::invalid_argument("painterly_strokes: min_length must be in [0, max_length = " + std::to_string(s.max_length) +
                                "], got " + std::to_string(s.min_length));
  if (!(s.curvature_filter >= 0.0 && s.curvature_filter <= 1.0))
    throw std::invalid_argument("painterly_strokes: curvature_filter must be in [0, 1], got " + std::to_string(s.curvature_filter));
}

// Everything a layer's stroke planning reads.
struct Layer {
  const Image& ref;     // blurred reference, straight RGBA
  const std::vector<float>& lum;
  const Canvas& canvas;  // as before this layer (Hertzmann plans a layer on it, then paints)
  const std::vector<std::uint8_t>& allowed;
  double r;
  const PainterlySettings& s;
};

// Sobel gradient of the luminance at pixel (i, j), edges clamped, normalised to per px.
void sobel(const Layer& L, int i, int j, double& gx, double& gy) {
  const int w = L.ref.w, h = L.ref.h;
  const auto at = [&](int di, int dj) {
    const int x = std::clamp(i + di, 0, w - 1), y = std::clamp(j + dj, 0, h - 1);
    return static_cast<double>(L.lum[static_cast<std::size_t>(y) * w + x]);
  };
  gx = ((at(1, -1) + 2.0 * at(1, 0) + at(1, 1)) - (at(-1, -1) + 2.0 * at(-1, 0) + at(-1, 1))) * 0.125;
  gy = ((at(-1, 1) + 2.0 * at(0, 1) + at(1, 1)) - (at(-1, -1) + 2.0 * at(0, -1) + at(1, -1))) * 0.125;
}

// Hertzmann's makeSplineStroke from the centre of pixel (i0, j0).
PlannedStroke make_stroke(const Layer& L, int i0, int j0) {
  const int w = L.ref.w, h = L.ref.h;
  PlannedStroke k;
  std::copy(L.ref.at(i0, j0), L.ref.at(i0, j0) + 4, k.color);
  double x = i0 + 0.5, y = j0 + 0.5, last_x = 0.0, last_y = 0.0;
  k.xy = {x, y};
  const double fc = L.s.curvature_filter;
  for (int n = 1; n < L.s.max_length; ++n) {  // n control points so far
    const int i = std::clamp(static_cast<int>(std::floor(x)), 0, w - 1);
    const int j = std::clamp(static_cast<int>(std::floor(y)), 0, h - 1);
    const std::size_t p = static_cast<std::size_t>(j) * w + i;
    const float* want = L.ref.at(i, j);
    // Stop once the canvas there is already closer to the reference than this stroke's colour.
    if (n > L.s.min_length && L.canvas.painted[p] && rgb_distance(want, L.canvas.rgb.at(i, j)) < rgb_distance(want, k.color))
      break;
    double gx, gy;
    sobel(L, i, j, gx, gy);
    const double mag = std::sqrt(gx * gx + gy * gy);
    if (!(mag > kVanishingGradient)) break;
    // Along the isophote: perpendicular to the gradient, not turning back.
    double dx = -gy / mag, dy = gx / mag;
    if (dx * last_x + dy * last_y < 0.0) dx = -dx, dy = -dy;
    dx = fc * dx + (1.0 - fc) * last_x;
    dy = fc * dy + (1.0 - fc) * last_y;
    const double len = std::sqrt(dx * dx + dy * dy);
    if (!(len > 0.0)) break;
    dx /= len;
    dy /= len;
    const double nx = x + L.r * dx, ny = y + L.r * dy;
    if (!(nx >= 0.0 && nx < w && ny >= 0.0 && ny < h)) break;  // points stay inside the image
    const int ni = std::min(static_cast<int>(nx), w - 1), nj = std::min(static_cast<int>(ny), h - 1);
    if (!L.allowed[static_cast<std::size_t>(nj) * w + ni]) break;  // and inside the mask
    x = nx, y = ny, last_x = dx, last_y = dy;
    k.xy.push_back(x);
    k.xy.push_back(y);
  }
  return k;
}

}  // namespace

PainterlyStrokes painterly_strokes(const float* reference_rgba, int width, int height, const float* mask,
                                   const PainterlySettings& s) {
  if (!reference_rgba) throw std::invalid_argument("painterly_strokes: the reference image is null");
  if (width < 1 || height < 1 || width > kMaxSide || height > kMaxSide)
    throw std::invalid_argument("painterly_strokes: image size must be in [1, 32768] per side, got " + std::to_string(width) +
                                " by " + std::to_string(height));
  check_settings(s);
  const int w = width, h = height;
  const std::size_t N = static_cast<std::size_t>(w) * h;
  for (std::size_t p = 0; p < 4 * N; ++p)
    if (!std::isfinite(reference_rgba[p]))
      throw std::invalid_argument("painterly_strokes: reference pixel " + std::to_string(p / 4) + " is not finite");
  std::vector<std::uint8_t> allowed(N, 1);
  if (mask) {
    for (std::size_t p = 0; p < N; ++p) {
      if (!std::isfinite(mask[p])) throw std::invalid_argument("painterly_strokes: mask pixel " + std::to_string(p) + " is not finite");
      allowed[p] = mask[p] >= 0.5f;
    }
  }

  // Blurred with alpha weighting (premultiplied, then divided back), so that transparent
  // pixels, whatever their colour, neither darken nor tint their neighbours.
  Image premult(w, h, 4);
  for (std::size_t p = 0; p < N; ++p) {
    const float* src = reference_rgba + 4 * p;
    float* dst = &premult.v[4 * p];
    dst[0] = src[0] * src[3], dst[1] = src[1] * src[3], dst[2] = src[2] * src[3], dst[3] = src[3];
  }

  Canvas canvas{Image(w, h, 3), std::vector<std::uint8_t>(N, 0)};
  DeterministicRandom rng(s.seed);
  PainterlyStrokes out;
  std::vector<double> xy;
  std::vector<float> colors;
  std::vector<double> radius;
  out.first.push_back(0);
  std::vector<float> lum(N), error(N);

  for (std::size_t layer = 0; layer < s.brush_radii.size(); ++layer) {
    const double r = s.brush_radii[layer];
    Image ref = blur(premult, s.blur_factor * r);
    for (std::size_t p = 0; p < N; ++p) {
      float* c = &ref.v[4 * p];
      const float a = c[3];
      if (a != 0.0f) {
        c[0] /= a, c[1] /= a, c[2] /= a;
      } else {
        c[0] = c[1] = c[2] = 0.0f;
      }
      lum[p] = 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2];
      error[p] = canvas.painted[p] ? static_cast<float>(rgb_distance(c, &canvas.rgb.v[3 * p])) : kFar;
    }
    const Layer L{ref, lum, canvas, allowed, r, s};

    // The grid: cells of g by g pixels (the last row and column may be narrower).
    const int g = static_cast<int>(std::clamp(std::round(s.grid_factor * r), 1.0, static_cast<double>(std::max(w, h))));
    std::vector<PlannedStroke> planned;
    for (int j0 = 0; j0 < h; j0 += g) {
      const int j1 = std::min(j0 + g, h);
      for (int i0 = 0; i0 < w; i0 += g) {
        const int i1 = std::min(i0 + g, w);
        const double cx = 0.5 * (i0 + i1), cy = 0.5 * (j0 + j1);
        const int ci = std::min(static_cast<int>(cx), i1 - 1), cj = std::min(static_cast<int>(cy), j1 - 1);
        if (!allowed[static_cast<std::size_t>(cj) * w + ci]) continue;
        // Mean error over the cell's allowed pixels, and its worst pixel (ties, such as the
        // all-unpainted first layer, go to the pixel nearest the cell's centre).
        double sum = 0.0, best = -1.0, best_d2 = 0.0;
        int count = 0, bi = ci, bj = cj;
        for (int j = j0; j < j1; ++j)
          for (int i = i0; i < i1; ++i) {
            const std::size_t p = static_cast<std::size_t>(j) * w + i;
            if (!allowed[p]) continue;
            const double e = error[p];
            sum += e;
            ++count;
            const double d2 = (i + 0.5 - cx) * (i + 0.5 - cx) + (j + 0.5 - cy) * (j + 0.5 - cy);
            if (e > best || (e == best && d2 < best_d2)) best = e, best_d2 = d2, bi = i, bj = j;
          }
        if (sum / count > s.threshold) planned.push_back(make_stroke(L, bi, bj));
      }
    }

    // Hertzmann paints a layer's strokes in random order; Fisher–Yates with our own stream.
    for (std::size_t i = planned.size(); i > 1; --i) {
      const auto k = static_cast<std::size_t>(rng.uniform() * static_cast<double>(i));
      std::swap(planned[i - 1], planned[std::min(k, i - 1)]);
    }
    for (const PlannedStroke& k : planned) {
      paint_stroke(canvas, k, r);
      xy.insert(xy.end(), k.xy.begin(), k.xy.end());
      colors.insert(colors.end(), k.color, k.color + 4);
      radius.push_back(r);
      out.layer.push_back(static_cast<int>(layer));
      out.first.push_back(static_cast<int>(xy.size() / 2));
    }
  }

  const auto np = static_cast<Eigen::Index>(xy.size() / 2), ns = static_cast<Eigen::Index>(radius.size());
  out.points = Eigen::Map<const Points>(xy.data(), np, 2);
  out.radius = Eigen::Map<const Eigen::VectorXd>(radius.data(), ns);
  out.colors = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor>>(colors.data(), ns, 4);
  return out;
}

Points smooth_stroke(const Points& controls, int samples_per_segment) {
  const int k = samples_per_segment;
  if (k < 1 || k > 10000)
    throw std::invalid_argument("smooth_stroke: samples_per_segment must be in [1, 10000], got " + std::to_string(k));
  const Eigen::Index n = controls.rows();
  if (!controls.allFinite()) throw std::invalid_argument("smooth_stroke: control points must be finite");
  if (n <= 1) return controls;
  Points out((n - 1) * k + 1, 2);
  // Control i - 1 … i + 2, the ends continued by reflection (P−1 = 2 P0 − P1).
  const auto ctrl = [&](Eigen::Index i) -> Eigen::RowVector2d {
    if (i < 0) return 2.0 * controls.row(0) - controls.row(1);
    if (i >= n) return 2.0 * controls.row(n - 1) - controls.row(n - 2);
    return controls.row(i);
  };
  for (Eigen::Index seg = 0; seg + 1 < n; ++seg) {
    const Eigen::RowVector2d p0 = ctrl(seg - 1), p1 = ctrl(seg), p2 = ctrl(seg + 1), p3 = ctrl(seg + 2);
    const Eigen::RowVector2d c1 = p2 - p0, c2 = 2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3, c3 = 3.0 * (p1 - p2) + p3 - p0;
    for (int m = 0; m < k; ++m) {
      const double t = static_cast<double>(m) / k;
      // At t = 0 this is exactly p1: the curve passes through the control points.
      out.row(seg * k + m) = p1 + 0.5 * (t * (c1 + t * (c2 + t * c3)));
    }
  }
  out.row((n - 1) * k) = controls.row(n - 1);
  return out;
}

}  // namespace livecanvas

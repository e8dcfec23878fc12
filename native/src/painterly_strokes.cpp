#include "livecanvas/painterly_strokes.h"

#include "livecanvas/box_gaussian_blur.h"

#include "livecanvas/deterministic_random.h"
#include "livecanvas/draw_dots.h"  // kMaxDrawPrimitives

#include "parallel_tiles.h"

#include <algorithm>
#include <array>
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
constexpr float kMaxValue = 1e6f;  // largest reference channel value accepted
// A luminance gradient (per px, after Sobel's normalisation) below this counts as vanished:
// flat regions of the blurred reference are exactly flat (the blur of a constant is the same
// constant everywhere), so this only has to sit above float noise.
constexpr double kVanishingGradient = 1e-6;
constexpr float kFar = std::numeric_limits<float>::infinity();  // the unpainted canvas's error
// Blurs with σ up to this (px) sample the Gaussian (6σ + 1 taps per pixel and pass); wider
// ones run the box cascade of box_gaussian_blur.h, whose cost does not grow with σ.
constexpr double kWidestSampledSigma = 8.0;
// Alpha the box cascade leaves where it should leave none is ~1e-16 of the alpha around; a
// Gaussian's own tail is this small only past 5σ, where the sampled kernel (±3σ) gives 0.
constexpr float kBoxResidueAlpha = 1e-6f;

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

// The reference blurred by a Gaussian of the given σ, with alpha weighting (premultiplied,
// blurred, divided back), so that transparent pixels, whatever their colour, neither darken
// nor tint their neighbours: straight RGBA into ref, and its luminance into lum. Separable,
// edges clamped. Both passes are sums of whole shifted rows (out = Σ w_t · row shifted by t)
// in a fixed order of t, which the compiler vectorises and which gives the same bits every
// run. The vertical pass reads the horizontal one from a ring of 2r + 1 rows, so no
// full-size temporary is needed (fresh pages cost more than the blur itself). Bands of rows
// run on up to `threads` threads, each with its own ring (the 2r rows around a band are
// blurred horizontally twice); every row is computed the same way whatever the banding.
void blur_reference(const float* src, double sigma, int threads, Image& ref, std::vector<float>& lum) {
  const int w = ref.w, h = ref.h;
  const std::size_t n = static_cast<std::size_t>(w) * 4;
  // Straight colour back from the blurred premultiplied row, and its luminance; alpha at or
  // below `clear` is transparent.
  const auto unpremultiply = [&](int j, float clear) {
    float* dst = ref.at(0, j);
    float* l = &lum[static_cast<std::size_t>(j) * w];
    for (int i = 0; i < w; ++i) {
      float* c = dst + static_cast<std::size_t>(i) * 4;
      const float a = c[3];
      if (a > clear) {
        c[0] /= a, c[1] /= a, c[2] /= a;
      } else {
        c[0] = c[1] = c[2] = 0.0f;
        if (clear > 0.0f) c[3] = 0.0f;
      }
      l[i] = 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2];
    }
  };
  if (sigma > kWidestSampledSigma) {
    // A wide kernel: the box cascade, whose cost does not grow with σ.
    for (std::size_t p = 0; p < static_cast<std::size_t>(h) * w; ++p) {
      const float* q = src + 4 * p;
      float* o = &ref.v[4 * p];
      o[0] = q[0] * q[3], o[1] = q[1] * q[3], o[2] = q[2] * q[3], o[3] = q[3];
    }
    box_gaussian_blur(ref.v.data(), w, h, 4, sigma, threads);
    // Where the blur should give 0 (transparent, far from anything opaque) the cascade's
    // running sums may leave residues of ~1e-16, which divided by each other are arbitrary
    // colours: alpha up to kBoxResidueAlpha is transparent, as the sampled kernel gives 0 there.
    for (int j = 0; j < h; ++j) unpremultiply(j, kBoxResidueAlpha);
    return;
  }
  const std::vector<float> k = sigma > 0.05 ? gaussian_kernel(sigma, std::max(w, h)) : std::vector<float>{1.0f};
  const int r = static_cast<int>(k.size() / 2);
  const int ring_rows = std::min(2 * r + 1, h);  // the rows one output row reads are distinct mod this
  const auto band = [&](int j_begin, int j_end) {
    std::vector<float> ring(static_cast<std::size_t>(ring_rows) * n), pad(static_cast<std::size_t>(w + 2 * r) * 4);
    const auto horizontal = [&](int y) {
      const float* row = src + static_cast<std::size_t>(y) * n;
      for (int i = -r; i < w + r; ++i) {
        const float* p = row + static_cast<std::size_t>(std::clamp(i, 0, w - 1)) * 4;
        float* q = &pad[static_cast<std::size_t>(i + r) * 4];
        q[0] = p[0] * p[3], q[1] = p[1] * p[3], q[2] = p[2] * p[3], q[3] = p[3];
      }
      float* dst = &ring[static_cast<std::size_t>(y % ring_rows) * n];
      for (std::size_t m = 0; m < n; ++m) dst[m] = k[0] * pad[m];
      for (int t = 1; t <= 2 * r; ++t) {
        const float wt = k[t];
        const float* s = &pad[static_cast<std::size_t>(t) * 4];
        for (std::size_t m = 0; m < n; ++m) dst[m] += wt * s[m];
      }
    };
    int next = std::max(0, j_begin - r);  // the next row of the horizontal pass
    for (int j = j_begin; j < j_end; ++j) {
      for (; next <= std::min(h - 1, j + r); ++next) horizontal(next);
      float* dst = ref.at(0, j);
      const auto ring_row = [&](int y) { return &ring[static_cast<std::size_t>(std::clamp(y, 0, h - 1) % ring_rows) * n]; };
      const float* s0 = ring_row(j - r);
      for (std::size_t m = 0; m < n; ++m) dst[m] = k[0] * s0[m];
      for (int t = -r + 1; t <= r; ++t) {
        const float wt = k[t + r];
        const float* s = ring_row(j + t);
        for (std::size_t m = 0; m < n; ++m) dst[m] += wt * s[m];
      }
      unpremultiply(j, 0.0f);
    }
  };
  // One band per thread: a band's overlap costs 2r rows, so fewer, taller bands cost less.
  const std::size_t rows = static_cast<std::size_t>(h), per_band = (rows + threads - 1) / threads;
  draw_detail::parallel_ranges(rows, per_band, threads, [&](int, std::size_t j0, std::size_t j1) {
    band(static_cast<int>(j0), static_cast<int>(j1));
  });
}

inline double rgb_distance(const float* a, const float* b) {
  const double dr = a[0] - b[0], dg = a[1] - b[1], db = a[2] - b[2];
  return std::sqrt(dr * dr + dg * dg + db * db);
}

// The canvas painted so far, as the index of the stroke colour covering each pixel (−1 for an
// unpainted pixel, "infinitely far" from every colour): a quarter of the memory traffic of
// RGB floats, and strokes are opaque and flat, so nothing is lost.
struct Canvas {
  int w = 0, h = 0;
  std::vector<std::int32_t> id;
  std::vector<std::array<float, 3>> colors;
  const float* rgb(std::size_t p) const { return colors[static_cast<std::size_t>(id[p])].data(); }
};

// Pixel range [first, last] whose centres (index + 0.5) lie in [lo, hi], clipped to [0, n).
inline bool centre_range(double lo, double hi, int n, int& first, int& last) {
  first = static_cast<int>(std::max(0.0, std::ceil(lo - 0.5)));
  last = static_cast<int>(std::min(n - 1.0, std::floor(hi - 0.5)));
  return first <= last;
}

// Fills one stroke into rows [row_begin, row_end) of the canvas. The capsules of consecutive
// segments overlap heavily (each step is one radius long, each capsule two radii wide), so their
// row spans are merged per row before anything is written: a pixel of the stroke is written
// about once. What a row receives depends on that row alone, so bands of rows fill apart.
class StrokeFiller {
 public:
  StrokeFiller(Canvas& c, int row_begin, int row_end)
      : c_(c), row_begin_(row_begin), row_end_(row_end), lo_(static_cast<std::size_t>(row_end - row_begin), 1),
        hi_(static_cast<std::size_t>(row_end - row_begin), 0), j_min_(row_end) {}

  // Adds the pixels whose centres lie within r of segment a → b (a point when a = b).
  void add_capsule(double ax, double ay, double bx, double by, double r) {
    int j0, j1;
    if (!centre_range(std::min(ay, by) - r, std::max(ay, by) + r, c_.h, j0, j1)) return;
    j0 = std::max(j0, row_begin_), j1 = std::min(j1, row_end_ - 1);
    if (j0 > j1) return;
    const double dx = bx - ax, dy = by - ay, len = std::sqrt(dx * dx + dy * dy);
    const double ux = len > 0.0 ? dx / len : 0.0, uy = len > 0.0 ? dy / len : 0.0;
    for (int j = j0; j <= j1; ++j) {
      const double yc = j + 0.5;
      // The row's interval: the end discs and, between them, the band of half width r.
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (int e = 0; e < 2; ++e) {
        const double ex = e ? bx : ax, ey = yc - (e ? by : ay);
        if (ey * ey > r * r) continue;
        const double half = std::sqrt(r * r - ey * ey);
        lo = std::min(lo, ex - half);
        hi = std::max(hi, ex + half);
      }
      if (len > 0.0 && uy != 0.0 && ux != 0.0) {
        // Points a + t·(b − a) + s·n, t in [0, 1], |s| <= r: on this row, with X = x − ax and
        // Y = yc − ay, 0 <= ux·X + uy·Y <= len and −r <= −uy·X + ux·Y <= r.
        const double Y = yc - ay;
        double p0 = (0.0 - uy * Y) / ux, p1 = (len - uy * Y) / ux;
        double q0 = (ux * Y - r) / uy, q1 = (ux * Y + r) / uy;
        if (p0 > p1) std::swap(p0, p1);
        if (q0 > q1) std::swap(q0, q1);
        const double xlo = std::max(p0, q0), xhi = std::min(p1, q1);
        if (xlo <= xhi) {
          lo = std::min(lo, ax + xlo);
          hi = std::max(hi, ax + xhi);
        }
      } else if (len > 0.0 && uy == 0.0 && std::abs(yc - ay) <= r) {  // horizontal: the band
        lo = std::min(lo, std::min(ax, bx));
        hi = std::max(hi, std::max(ax, bx));
      }
      if (len > 0.0 && ux == 0.0 && std::min(ay, by) <= yc && yc <= std::max(ay, by)) {
        lo = std::min(lo, ax - r);
        hi = std::max(hi, ax + r);
      }
      int i0, i1;
      if (!(lo <= hi) || !centre_range(lo, hi, c_.w, i0, i1)) continue;
      add_span(j, i0, i1);
    }
  }

  // Writes the merged spans with colour index k and resets for the next stroke.
  void flush(std::int32_t k) {
    for (int j = j_min_; j <= j_max_; ++j) {
      int& lo = lo_[j - row_begin_];
      int& hi = hi_[j - row_begin_];
      if (lo <= hi) fill(j, lo, hi, k);
      lo = 1, hi = 0;
    }
    j_min_ = row_end_, j_max_ = -1;
    for (const auto& [j, i0, i1] : spilled_) fill(j, i0, i1, k);
    spilled_.clear();
  }

 private:
  void add_span(int j, int i0, int i1) {
    j_min_ = std::min(j_min_, j), j_max_ = std::max(j_max_, j);
    int& lo = lo_[j - row_begin_];
    int& hi = hi_[j - row_begin_];
    if (lo > hi) {
      lo = i0, hi = i1;
    } else if (i0 <= hi + 1 && i1 >= lo - 1) {
      lo = std::min(lo, i0), hi = std::max(hi, i1);
    } else {
      // Disjoint on this row (the stroke curls back): keep the old span to write as is.
      spilled_.push_back({j, lo, hi});
      lo = i0, hi = i1;
    }
  }
  void fill(int j, int i0, int i1, std::int32_t k) {
    std::fill_n(c_.id.data() + static_cast<std::size_t>(j) * c_.w + i0, i1 - i0 + 1, k);
  }

  Canvas& c_;
  int row_begin_, row_end_;
  std::vector<int> lo_, hi_;  // the merged span of each of the band's rows, row_begin_ first
  int j_min_ = 0, j_max_ = -1;
  std::vector<std::array<int, 3>> spilled_;
};

struct PlannedStroke {
  std::vector<double> xy;  // control points, x y x y …
  float color[4];
};

// Fills stroke s, of radius r, with colour index k.
void paint_stroke(StrokeFiller& filler, const PlannedStroke& s, double r, std::int32_t k) {
  const std::size_t n = s.xy.size() / 2;
  if (n == 1) filler.add_capsule(s.xy[0], s.xy[1], s.xy[0], s.xy[1], r);
  for (std::size_t i = 0; i + 1 < n; ++i) filler.add_capsule(s.xy[2 * i], s.xy[2 * i + 1], s.xy[2 * i + 2], s.xy[2 * i + 3], r);
  filler.flush(k);
}

// Paints a layer's strokes, of radius r, into the canvas in order, the first taking colour index
// `first_color`. Every pixel sees the strokes in the same order whichever band of rows fills it,
// so bands paint in parallel (each skipping the strokes that miss its rows), giving the bits of
// painting one stroke after another. In batches, so that a cancel stops it soon (parallel_chunks
// starts no band once the flag is set).
void paint_layer(Canvas& c, const std::vector<PlannedStroke>& strokes, double r, std::int32_t first_color, int threads) {
  std::vector<std::array<double, 2>> rows(strokes.size());  // each stroke's y extent, radius included
  for (std::size_t k = 0; k < strokes.size(); ++k) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t i = 1; i < strokes[k].xy.size(); i += 2) lo = std::min(lo, strokes[k].xy[i]), hi = std::max(hi, strokes[k].xy[i]);
    rows[k] = {lo - r, hi + r};
  }
  const std::size_t band = draw_detail::four_runs_a_thread(static_cast<std::size_t>(c.h), threads, 8);
  constexpr std::size_t kBatch = 2048;
  for (std::size_t begin = 0; begin < strokes.size(); begin += kBatch) {
    const std::size_t end = std::min(strokes.size(), begin + kBatch);
    draw_detail::parallel_ranges(static_cast<std::size_t>(c.h), band, threads, [&](int, std::size_t j0, std::size_t j1) {
      StrokeFiller filler(c, static_cast<int>(j0), static_cast<int>(j1));
      for (std::size_t k = begin; k < end; ++k) {
        // Rows whose centres lie in [lo, hi] meet the stroke (centre_range's test).
        if (rows[k][1] - 0.5 < static_cast<double>(j0) || rows[k][0] - 0.5 > static_cast<double>(j1) - 1.0) continue;
        paint_stroke(filler, strokes[k], r, first_color + static_cast<std::int32_t>(k));
      }
    });
  }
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
  if (s.threads < 0)
    throw std::invalid_argument("painterly_strokes: threads must be >= 0 (0 = all cores), got " + std::to_string(s.threads));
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
  for (int c = 0; c < 4; ++c) k.color[c] = L.ref.at(i0, j0)[c];
  double x = i0 + 0.5, y = j0 + 0.5, last_x = 0.0, last_y = 0.0;
  k.xy = {x, y};
  const double fc = L.s.curvature_filter;
  for (int n = 1; n < L.s.max_length; ++n) {  // n control points so far
    const int i = std::clamp(static_cast<int>(std::floor(x)), 0, w - 1);
    const int j = std::clamp(static_cast<int>(std::floor(y)), 0, h - 1);
    const std::size_t p = static_cast<std::size_t>(j) * w + i;
    const float* want = L.ref.at(i, j);
    // Stop once the canvas there is already closer to the reference than this stroke's colour.
    if (n > L.s.min_length && L.canvas.id[p] >= 0 && rgb_distance(want, L.canvas.rgb(p)) < rgb_distance(want, k.color))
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
  const int threads = draw_detail::thread_count(DrawSettings{s.threads});
  const int w = width, h = height;
  const std::size_t N = static_cast<std::size_t>(w) * h;
  // Bounded so that the alpha-weighted blur cannot overflow floats (HDR stays far below).
  for (std::size_t p = 0; p < 4 * N; ++p)
    if (!(std::abs(reference_rgba[p]) <= kMaxValue))
      throw std::invalid_argument("painterly_strokes: reference pixel " + std::to_string(p / 4) + " has value " +
                                  std::to_string(reference_rgba[p]) + "; values must be finite and within ±1e6");
  std::vector<std::uint8_t> allowed(N, 1);
  if (mask) {
    for (std::size_t p = 0; p < N; ++p) {
      if (!std::isfinite(mask[p])) throw std::invalid_argument("painterly_strokes: mask pixel " + std::to_string(p) + " is not finite");
      allowed[p] = mask[p] >= 0.5f;
    }
  }

  Canvas canvas;
  canvas.w = w, canvas.h = h;
  canvas.id.assign(N, -1);
  DeterministicRandom rng(s.seed);
  PainterlyStrokes out;
  std::vector<double> xy;
  std::vector<float> colors;
  std::vector<double> radius;
  out.first.push_back(0);
  std::vector<float> lum(N);
  Image ref(w, h, 4);

  for (std::size_t layer = 0; layer < s.brush_radii.size(); ++layer) {
    const double r = s.brush_radii[layer];
    blur_reference(reference_rgba, s.blur_factor * r, threads, ref, lum);
    const Layer L{ref, lum, canvas, allowed, r, s};

    // The grid: cells of g by g pixels (the last row and column may be narrower).
    const int g = static_cast<int>(std::clamp(std::round(s.grid_factor * r), 1.0, static_cast<double>(std::max(w, h))));
    // Each row of cells reads only the blurred reference and the canvas of the layers before,
    // so the rows plan in parallel, each into its own list, read back in row order.
    const auto plan_rows = [&](std::size_t row_begin, std::size_t row_end, std::vector<PlannedStroke>& planned) {
      for (int j0 = static_cast<int>(row_begin) * g; j0 < static_cast<int>(row_end) * g; j0 += g) {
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
              const double e = canvas.id[p] >= 0 ? rgb_distance(ref.at(i, j), canvas.rgb(p)) : kFar;
              sum += e;
              ++count;
              const double d2 = (i + 0.5 - cx) * (i + 0.5 - cx) + (j + 0.5 - cy) * (j + 0.5 - cy);
              if (e > best || (e == best && d2 < best_d2)) best = e, best_d2 = d2, bi = i, bj = j;
            }
          if (sum / count > s.threshold) planned.push_back(make_stroke(L, bi, bj));
        }
      }
    };
    const std::size_t cell_rows = static_cast<std::size_t>((h + g - 1) / g);
    std::vector<PlannedStroke> planned =
        draw_detail::joined(draw_detail::parallel_lists<PlannedStroke>(cell_rows, 1, threads, plan_rows));

    // Hertzmann paints a layer's strokes in random order; Fisher–Yates with our own stream.
    for (std::size_t i = planned.size(); i > 1; --i) {
      const auto k = static_cast<std::size_t>(rng.uniform() * static_cast<double>(i));
      std::swap(planned[i - 1], planned[std::min(k, i - 1)]);
    }
    const auto first_color = static_cast<std::int32_t>(canvas.colors.size());
    for (const PlannedStroke& k : planned) {
      // Offsets are ints, and draw_strokes takes at most kMaxDrawPrimitives points.
      if (xy.size() / 2 + k.xy.size() / 2 > static_cast<std::size_t>(kMaxDrawPrimitives))
        throw std::invalid_argument("painterly_strokes: the plan would exceed " + std::to_string(kMaxDrawPrimitives) +
                                    " control points; use larger brushes or a coarser grid");
      canvas.colors.push_back({k.color[0], k.color[1], k.color[2]});
      xy.insert(xy.end(), k.xy.begin(), k.xy.end());
      colors.insert(colors.end(), k.color, k.color + 4);
      radius.push_back(r);
      out.layer.push_back(static_cast<int>(layer));
      out.first.push_back(static_cast<int>(xy.size() / 2));
    }
    paint_layer(canvas, planned, r, first_color, threads);
  }

  const auto np = static_cast<Eigen::Index>(xy.size() / 2), ns = static_cast<Eigen::Index>(radius.size());
  out.points = Eigen::Map<const Points2>(xy.data(), np, 2);
  out.radius = Eigen::Map<const Eigen::VectorXd>(radius.data(), ns);
  out.colors = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor>>(colors.data(), ns, 4);
  return out;
}

Points2 smooth_stroke(const Points2& controls, int samples_per_segment) {
  const int k = samples_per_segment;
  if (k < 1 || k > 10000)
    throw std::invalid_argument("smooth_stroke: samples_per_segment must be in [1, 10000], got " + std::to_string(k));
  const Eigen::Index n = controls.rows();
  if (!controls.allFinite()) throw std::invalid_argument("smooth_stroke: control points must be finite");
  if (n <= 1) return controls;
  Points2 out((n - 1) * k + 1, 2);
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

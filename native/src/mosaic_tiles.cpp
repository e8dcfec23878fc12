#include "livecanvas/mosaic_tiles.h"

#include "livecanvas/cancel.h"

#include "livecanvas/deterministic_random.h"
#include "livecanvas/thread_limit.h"

#include "parallel_tiles.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace livecanvas {
namespace {

// Memory is about 40 bytes per pixel; beyond 64 Mpx the input is surely a mistake.
constexpr long long kMaxPixels = 1LL << 26;
constexpr long long kMaxTiles = 10'000'000;
constexpr int kMaxIterations = 100'000;
// Below a pixel per tile, cells would be single pixels and the relaxation meaningless.
constexpr double kMinTileSize = 1.0;
// A pixel joins a tile only this close (L∞ in the tile's frame, in tile sizes): far enough
// that the gaps of a jittered start are covered, near enough that a tile never claims a
// region it cannot tile.
constexpr double kReachTiles = 1.5;
// The orientation follows the edges fully up to this distance (in tile sizes) and is axis
// aligned beyond the second one.
constexpr double kAlignedWithinTiles = 3.0;
constexpr double kAxisAlignedBeyondTiles = 6.0;
// Projection steps of the push off the edges; a curved edge converges in two or three.
constexpr int kPushSteps = 8;
// Raster sweep rounds of the assignment: the first fills every star-shaped cell, later ones
// only reach around obstacles, and rarely change anything.
constexpr int kMaxSweepRounds = 4;
// "No edge" in the distance transform: finite, so that the parabola intersections stay
// finite, and far beyond any squared distance in an accepted image (< 2^53).
constexpr double kNoEdge = 1e20;

enum PixelState : std::uint8_t { kFree = 0, kEdge = 1, kMasked = 2 };

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("mosaic tiles: " + what); }

struct Raster {
  int w = 0, h = 0;
  std::size_t at(int i, int j) const { return static_cast<std::size_t>(j) * static_cast<std::size_t>(w) + i; }
  std::size_t size() const { return static_cast<std::size_t>(w) * static_cast<std::size_t>(h); }
};

void check_size(int width, int height) {
  if (width < 1 || height < 1) {
    fail("the reference must be at least 1 by 1 pixel, got " + std::to_string(width) + " by " +
         std::to_string(height));
  }
  if (static_cast<long long>(width) * height > kMaxPixels) fail("the reference has more than 2^26 pixels");
}

void check_threshold(double t) {
  if (!std::isfinite(t) || t < 0.0) {
    std::ostringstream msg;
    msg << "edge_threshold must be finite and >= 0, got " << t;
    fail(msg.str());
  }
}

void check_settings(const MosaicSettings& s, int width, int height) {
  if (!std::isfinite(s.tile_size) || s.tile_size < kMinTileSize) {
    std::ostringstream msg;
    msg << "tile_size must be finite and at least 1 px, got " << s.tile_size;
    fail(msg.str());
  }
  if (s.tile_size > std::min(width, height)) {
    std::ostringstream msg;
    msg << "tile_size " << s.tile_size << " px is larger than the reference's smaller side (" << width << " by "
        << height << " px)";
    fail(msg.str());
  }
  if (s.iterations < 0 || s.iterations > kMaxIterations) {
    fail("iterations must be in [0, 100000], got " + std::to_string(s.iterations));
  }
  if (s.threads < 0) fail("threads must be >= 0 (0 = all cores), got " + std::to_string(s.threads));
  check_threshold(s.edge_threshold);
  const double squares = std::ceil(width / s.tile_size) * std::ceil(height / s.tile_size);
  if (squares > static_cast<double>(kMaxTiles)) {
    std::ostringstream msg;
    msg << "too many tiles: tile_size " << s.tile_size << " px on " << width << " by " << height
        << " px gives about " << squares << " tiles, more than 10000000";
    fail(msg.str());
  }
}

void check_pixels(const float* reference, const float* mask, const Raster& r) {
  if (reference == nullptr) fail("the reference pointer is null");
  for (int j = 0; j < r.h; ++j) {
    for (int i = 0; i < r.w; ++i) {
      const float* px = reference + 4 * r.at(i, j);
      for (int c = 0; c < 4; ++c) {
        // The alpha test is written so that NaN fails it too.
        if (!std::isfinite(px[c]) || (c == 3 && !(px[c] >= 0.0f && px[c] <= 1.0f))) {
          std::ostringstream msg;
          msg << "reference pixel (" << i << ", " << j << ") channel " << c << " is " << px[c]
              << (c == 3 ? "; alpha must be in [0, 1]" : "; values must be finite");
          fail(msg.str());
        }
      }
      if (mask != nullptr) {
        const float m = mask[r.at(i, j)];
        if (!(m >= 0.0f && m <= 1.0f)) {
          std::ostringstream msg;
          msg << "mask pixel (" << i << ", " << j << ") is " << m << "; mask values must be in [0, 1]";
          fail(msg.str());
        }
      }
    }
  }
}

int clamp_index(int i, int n) { return i < 0 ? 0 : (i >= n ? n - 1 : i); }

// The 5-tap binomial kernel (σ = 1 px), separable, edges clamped: enough to keep single-pixel
// noise and staircased anti-aliasing from reading as edges, small enough to keep corners.
void blur_binomial(std::vector<float>& img, const Raster& r) {
  static constexpr double kWeights[5] = {1.0 / 16, 4.0 / 16, 6.0 / 16, 4.0 / 16, 1.0 / 16};
  std::vector<float> tmp(img.size());
  for (int j = 0; j < r.h; ++j) {
    for (int i = 0; i < r.w; ++i) {
      double sum = 0.0;
      for (int t = -2; t <= 2; ++t) sum += kWeights[t + 2] * img[r.at(clamp_index(i + t, r.w), j)];
      tmp[r.at(i, j)] = static_cast<float>(sum);
    }
  }
  for (int j = 0; j < r.h; ++j) {
    for (int i = 0; i < r.w; ++i) {
      double sum = 0.0;
      for (int t = -2; t <= 2; ++t) sum += kWeights[t + 2] * tmp[r.at(i, clamp_index(j + t, r.h))];
      img[r.at(i, j)] = static_cast<float>(sum);
    }
  }
}

// Sobel gradient magnitude at (i, j), normalised by 1/8 to units per pixel (a linear ramp of
// slope g reads g), edges clamped.
double sobel_magnitude(const std::vector<float>& img, const Raster& r, int i, int j) {
  const int i0 = clamp_index(i - 1, r.w), i1 = clamp_index(i + 1, r.w);
  const int j0 = clamp_index(j - 1, r.h), j1 = clamp_index(j + 1, r.h);
  auto v = [&](int x, int y) { return static_cast<double>(img[r.at(x, y)]); };
  const double gx = (v(i1, j0) + 2.0 * v(i1, j) + v(i1, j1) - v(i0, j0) - 2.0 * v(i0, j) - v(i0, j1)) / 8.0;
  const double gy = (v(i0, j1) + 2.0 * v(i, j1) + v(i1, j1) - v(i0, j0) - 2.0 * v(i, j0) - v(i1, j0)) / 8.0;
  return std::sqrt(gx * gx + gy * gy);
}

// Per pixel kFree, kEdge or kMasked (step 1).
std::vector<std::uint8_t> classify_pixels(const float* reference, const float* mask, const Raster& r,
                                          double threshold) {
  const std::size_t n = r.size();
  std::vector<float> luminance(n), alpha(n);
  for (std::size_t p = 0; p < n; ++p) {
    const float* px = reference + 4 * p;
    luminance[p] = static_cast<float>(0.2126 * px[0] + 0.7152 * px[1] + 0.0722 * px[2]);
    alpha[p] = px[3];
  }
  blur_binomial(luminance, r);
  blur_binomial(alpha, r);
  std::vector<std::uint8_t> state(n, kFree);
  if (mask != nullptr) {
    for (std::size_t p = 0; p < n; ++p) state[p] = mask[p] >= 0.5f ? kFree : kMasked;
  }
  for (int j = 0; j < r.h; ++j) {
    for (int i = 0; i < r.w; ++i) {
      const std::size_t p = r.at(i, j);
      if (state[p] == kMasked) continue;
      // Only kMasked is read from the neighbours, and this pass never writes it.
      const bool on_mask_boundary = (i > 0 && state[p - 1] == kMasked) || (i + 1 < r.w && state[p + 1] == kMasked) ||
                                    (j > 0 && state[p - r.w] == kMasked) ||
                                    (j + 1 < r.h && state[p + r.w] == kMasked);
      const double g = std::max(sobel_magnitude(luminance, r, i, j), sobel_magnitude(alpha, r, i, j));
      if (on_mask_boundary || g > threshold) state[p] = kEdge;
    }
  }
  return state;
}

// One line of the Felzenszwalb–Huttenlocher transform: out[q] = min_p (q − p)² + f[p], by the
// lower envelope of the parabolas rooted at every p. v and z are scratch of size n and n + 1.
void distance_transform_line(const double* f, int n, double* out, std::vector<int>& v, std::vector<double>& z) {
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  auto meet = [&](int q, int p) {  // where the parabola at q starts to beat the one at p
    return ((f[q] + static_cast<double>(q) * q) - (f[p] + static_cast<double>(p) * p)) / (2.0 * (q - p));
  };
  for (int q = 1; q < n; ++q) {
    double s = meet(q, v[k]);
    // z[0] = −∞ ends the loop: s is finite because f is.
    while (s <= z[k]) s = meet(q, v[--k]);
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    out[q] = dq * dq + f[v[k]];
  }
}

// Runs work(begin, end) over runs of the indices 0 … count−1, about four runs a thread. Each
// index (a row or a column) is computed on its own, so the runs give the bits of one loop.
template <class Work>
void for_lines(int count, int threads, const Work& work) {
  const std::size_t n = static_cast<std::size_t>(count);
  const std::size_t run = draw_detail::four_runs_a_thread(n, threads, 1);
  draw_detail::parallel_ranges(n, run, threads, [&](int, std::size_t begin, std::size_t end) {
    work(static_cast<int>(begin), static_cast<int>(end));
  });
}

// Euclidean distance from every pixel centre to the nearest edge pixel centre (+∞ without
// edges), exact, separable: columns, then rows.
std::vector<double> distance_to_edges(const std::vector<std::uint8_t>& state, const Raster& r, int threads,
                                      bool& has_edges) {
  const std::size_t n = r.size();
  std::vector<double> d(n);
  has_edges = false;
  for (std::size_t p = 0; p < n; ++p) {
    d[p] = state[p] == kEdge ? 0.0 : kNoEdge;
    has_edges = has_edges || state[p] == kEdge;
  }
  if (!has_edges) {
    std::fill(d.begin(), d.end(), std::numeric_limits<double>::infinity());
    return d;
  }
  const int longest = std::max(r.w, r.h);
  for_lines(r.w, threads, [&](int i0, int i1) {
    std::vector<double> line(longest), out(longest), z(longest + 1);
    std::vector<int> v(longest);
    for (int i = i0; i < i1; ++i) {
      for (int j = 0; j < r.h; ++j) line[j] = d[r.at(i, j)];
      distance_transform_line(line.data(), r.h, out.data(), v, z);
      for (int j = 0; j < r.h; ++j) d[r.at(i, j)] = out[j];
    }
  });
  for_lines(r.h, threads, [&](int j0, int j1) {
    std::vector<double> out(longest), z(longest + 1);
    std::vector<int> v(longest);
    for (int j = j0; j < j1; ++j) {
      double* row = d.data() + r.at(0, j);
      distance_transform_line(row, r.w, out.data(), v, z);
      for (int i = 0; i < r.w; ++i) row[i] = std::sqrt(out[i]);
    }
  });
  return d;
}

// ∇d at pixel (i, j): central differences, one-sided at the image border.
void distance_gradient(const std::vector<double>& d, const Raster& r, int i, int j, double& gx, double& gy) {
  auto diff = [&](int a0, int a1, bool along_x) {
    const double lo = along_x ? d[r.at(a0, j)] : d[r.at(i, a0)];
    const double hi = along_x ? d[r.at(a1, j)] : d[r.at(i, a1)];
    return a1 > a0 ? (hi - lo) / (a1 - a0) : 0.0;
  };
  gx = diff(clamp_index(i - 1, r.w), clamp_index(i + 1, r.w), true);
  gy = diff(clamp_index(j - 1, r.h), clamp_index(j + 1, r.h), false);
}

// Box average of radius `radius`, separable, over the part of the window inside the image (so
// the border is not pulled toward zero). Prefix sums: linear whatever the radius.
void box_blur(std::vector<float>& img, const Raster& r, int radius, int threads) {
  std::vector<float> tmp(img.size());
  const std::size_t longest = static_cast<std::size_t>(std::max(r.w, r.h));
  for_lines(r.h, threads, [&](int j0, int j1) {
    std::vector<double> prefix(longest + 1);
    for (int j = j0; j < j1; ++j) {
      prefix[0] = 0.0;
      for (int i = 0; i < r.w; ++i) prefix[i + 1] = prefix[i] + img[r.at(i, j)];
      for (int i = 0; i < r.w; ++i) {
        const int a = std::max(i - radius, 0), b = std::min(i + radius + 1, r.w);
        tmp[r.at(i, j)] = static_cast<float>((prefix[b] - prefix[a]) / (b - a));
      }
    }
  });
  for_lines(r.w, threads, [&](int i0, int i1) {
    std::vector<double> prefix(longest + 1);
    for (int i = i0; i < i1; ++i) {
      prefix[0] = 0.0;
      for (int j = 0; j < r.h; ++j) prefix[j + 1] = prefix[j] + tmp[r.at(i, j)];
      for (int j = 0; j < r.h; ++j) {
        const int a = std::max(j - radius, 0), b = std::min(j + radius + 1, r.h);
        img[r.at(i, j)] = static_cast<float>((prefix[b] - prefix[a]) / (b - a));
      }
    }
  });
}

// Step 2: the distance field and the orientation field, the latter stored as the 4φ vector
// (cos 4φ, sin 4φ) per pixel, which is continuous where φ jumps by 90° (or by 180°, as ∇d does
// across an edge).
struct Fields {
  std::vector<double> distance;
  std::vector<float> cos4, sin4;
};

Fields orientation_field(const std::vector<std::uint8_t>& state, const Raster& r, double tile, int threads) {
  Fields f;
  bool has_edges = false;
  f.distance = distance_to_edges(state, r, threads, has_edges);
  const std::size_t n = r.size();
  f.cos4.assign(n, 1.0f);
  f.sin4.assign(n, 0.0f);
  if (!has_edges) return f;
  // |∇d| e^{4iφ}: weighting by |∇d| lets the medial axis, where ∇d is small or cancels, count
  // less in the average.
  for_lines(r.h, threads, [&](int j0, int j1) {
    for (int j = j0; j < j1; ++j) {
      for (int i = 0; i < r.w; ++i) {
        double gx, gy;
        distance_gradient(f.distance, r, i, j, gx, gy);
        const double g2 = gx * gx + gy * gy;
        const std::size_t p = r.at(i, j);
        if (!(g2 > 0.0)) {
          f.cos4[p] = f.sin4[p] = 0.0f;
          continue;
        }
        const double c2 = gx * gx - gy * gy, s2 = 2.0 * gx * gy;  // |g|² e^{2iφ}
        const double scale = 1.0 / (g2 * std::sqrt(g2));
        f.cos4[p] = static_cast<float>((c2 * c2 - s2 * s2) * scale);
        f.sin4[p] = static_cast<float>(2.0 * c2 * s2 * scale);
      }
    }
  });
  const int radius = std::max(1, static_cast<int>(std::lround(tile / 2.0)));
  box_blur(f.cos4, r, radius, threads);
  box_blur(f.sin4, r, radius, threads);
  const double full = kAlignedWithinTiles * tile;
  const double span = (kAxisAlignedBeyondTiles - kAlignedWithinTiles) * tile;
  for (std::size_t p = 0; p < n; ++p) {
    const double c = f.cos4[p], s = f.sin4[p];
    const double m = std::sqrt(c * c + s * s);
    // Unit 4φ vector; where the average cancelled there is no direction to follow.
    const double uc = m > 1e-12 ? c / m : 1.0, us = m > 1e-12 ? s / m : 0.0;
    const double t = std::clamp((f.distance[p] - full) / span, 0.0, 1.0);
    const double follow = 1.0 - t * t * (3.0 - 2.0 * t);
    f.cos4[p] = static_cast<float>(follow * uc + (1.0 - follow));
    f.sin4[p] = static_cast<float>(follow * us);
  }
  return f;
}

// The tile angle at (x, y): the 4φ field interpolated bilinearly between pixel centres.
double angle_at(const Fields& f, const Raster& r, double x, double y) {
  auto corner = [](double u, int n, int& a, int& b, double& t) {
    u = std::clamp(u, 0.0, static_cast<double>(n - 1));
    a = std::min(static_cast<int>(u), std::max(n - 2, 0));
    b = std::min(a + 1, n - 1);
    t = u - a;
  };
  int i0, i1, j0, j1;
  double tx, ty;
  corner(x - 0.5, r.w, i0, i1, tx);
  corner(y - 0.5, r.h, j0, j1, ty);
  auto lerp2 = [&](const std::vector<float>& g) {
    const double bottom = (1.0 - tx) * g[r.at(i0, j0)] + tx * g[r.at(i1, j0)];
    const double top = (1.0 - tx) * g[r.at(i0, j1)] + tx * g[r.at(i1, j1)];
    return (1.0 - ty) * bottom + ty * top;
  };
  return std::atan2(lerp2(f.sin4), lerp2(f.cos4)) / 4.0;
}

bool free_at(const std::vector<std::uint8_t>& state, const Raster& r, double x, double y) {
  if (!(x >= 0.0 && x < r.w && y >= 0.0 && y < r.h)) return false;
  return state[r.at(static_cast<int>(x), static_cast<int>(y))] == kFree;
}

// The edge pixel centre nearest (x, y) among those closer than `reach`; false if none.
bool nearest_edge(const std::vector<std::uint8_t>& state, const Fields& f, const Raster& r, double x, double y,
                  double reach, double& ex, double& ey, double& dist) {
  // Most tiles are far from every edge: d at their pixel's centre, less the at most √½ px
  // from there to (x, y), already rules out the search (whose box grows as the tile squared).
  // (Only inside the image: a push may overshoot it, and then the bound does not hold.)
  if (x >= 0.0 && x < r.w && y >= 0.0 && y < r.h &&
      f.distance[r.at(static_cast<int>(x), static_cast<int>(y))] - std::sqrt(0.5) >= reach) {
    return false;
  }
  const int i0 = std::max(0, static_cast<int>(std::floor(x - reach - 0.5)));
  const int i1 = std::min(r.w - 1, static_cast<int>(std::ceil(x + reach - 0.5)));
  const int j0 = std::max(0, static_cast<int>(std::floor(y - reach - 0.5)));
  const int j1 = std::min(r.h - 1, static_cast<int>(std::ceil(y + reach - 0.5)));
  double best = reach * reach;
  bool found = false;
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      if (state[r.at(i, j)] != kEdge) continue;
      const double dx = x - (i + 0.5), dy = y - (j + 0.5), d2 = dx * dx + dy * dy;
      if (d2 < best) {
        best = d2;
        ex = i + 0.5;
        ey = j + 0.5;
        found = true;
      }
    }
  }
  dist = std::sqrt(best);
  return found;
}

// Moves (x, y) to `clearance` from every edge pixel centre: projected away from the nearest
// one (that is, along ∇d) until none is closer. Only places on allowed non-edge pixels are
// kept, the clearest one seen, so that in a gap narrower than a tile the tile keeps the best
// place the gap allows; (x, y) is left alone if no such place came up (the start itself may be
// on an edge pixel: the centroid of a crescent cell can lie on the edge it wraps).
void push_off_edges(const std::vector<std::uint8_t>& state, const Fields& f, const Raster& r, double clearance,
                    double& x, double& y) {
  double cx = x, cy = y, best_x = x, best_y = y, best_clear = -1.0;
  for (int step = 0; step <= kPushSteps; ++step) {
    double ex = 0.0, ey = 0.0, dist = 0.0;
    const bool near = nearest_edge(state, f, r, cx, cy, clearance, ex, ey, dist);
    const double clear = near ? dist : clearance;
    if (clear > best_clear && free_at(state, r, cx, cy)) {
      best_clear = clear;
      best_x = cx;
      best_y = cy;
    }
    if (!near || step == kPushSteps) break;
    double ux = cx - ex, uy = cy - ey;
    if (dist < 1e-9) {
      // On an edge pixel centre: no offset to follow, so take ∇d of the pixel (or +x).
      distance_gradient(f.distance, r, clamp_index(static_cast<int>(std::floor(cx)), r.w),
                        clamp_index(static_cast<int>(std::floor(cy)), r.h), ux, uy);
      if (!(ux * ux + uy * uy > 0.0)) ux = 1.0, uy = 0.0;
    }
    const double len = std::sqrt(ux * ux + uy * uy);
    cx = ex + clearance * ux / len;
    cy = ey + clearance * uy / len;
  }
  if (best_clear >= 0.0) {
    x = best_x;
    y = best_y;
  }
}

struct TileSet {
  std::vector<double> x, y, angle, cos, sin;
  std::size_t size() const { return x.size(); }
  void push(double px, double py) {
    x.push_back(px);
    y.push_back(py);
    angle.push_back(0.0);
    cos.push_back(1.0);
    sin.push_back(0.0);
  }
};

// Pushes tile k (just moved to a candidate place) off the edges, then takes the angle at its
// final place, so that the angle is the one φ has where the tile is drawn. A candidate the
// push could not bring onto a free pixel falls back to (fallback_x, fallback_y), a place known
// to be free.
void settle(TileSet& t, std::size_t k, double fallback_x, double fallback_y, const std::vector<std::uint8_t>& state,
            const Fields& f, const Raster& r, double tile) {
  push_off_edges(state, f, r, tile / 2.0, t.x[k], t.y[k]);
  if (!free_at(state, r, t.x[k], t.y[k])) {
    t.x[k] = fallback_x;
    t.y[k] = fallback_y;
  }
  t.angle[k] = angle_at(f, r, t.x[k], t.y[k]);
  t.cos[k] = std::cos(t.angle[k]);
  t.sin[k] = std::sin(t.angle[k]);
}

// Step 4's assignment: label[p] is the tile of pixel p (−1 for none) and dist[p] its L∞
// distance in that tile's frame. Labels spread from each tile's own pixel through 4-connected
// free pixels only, so no cell crosses an edge pixel; each pixel keeps the nearest tile among
// those offered by its neighbours (ties to the lower index, so the result does not depend on
// the order offers arrive in beyond the sweep order itself).
class Assigner {
 public:
  Assigner(const std::vector<std::uint8_t>& state, const Raster& r, double reach, int threads)
      : state_(state), r_(r), reach_(static_cast<float>(reach)), threads_(threads), label_(r.size()), dist_(r.size()) {}

  const std::vector<int>& labels() const { return label_; }

  // Returns the energy Σ dist².
  double assign(const TileSet& t) {
    std::fill(label_.begin(), label_.end(), -1);
    std::fill(dist_.begin(), dist_.end(), std::numeric_limits<float>::infinity());
    for (std::size_t k = 0; k < t.size(); ++k) {
      if (!free_at(state_, r_, t.x[k], t.y[k])) continue;
      const int i = static_cast<int>(t.x[k]), j = static_cast<int>(t.y[k]);
      offer(t, r_.at(i, j), static_cast<int>(k), i, j);
    }
    // A round would change nothing exactly when no pixel takes a neighbour's offer, which a
    // read-only pass on all threads tells: the round that only confirms the sweeps settled
    // (most assignments end with one) is skipped, and the labels are the same.
    for (int round = 0; round < kMaxSweepRounds && takes_an_offer(t); ++round) {
      sweep_up(t);
      sweep_down(t);
    }
    double energy = 0.0;
    for (std::size_t p = 0; p < label_.size(); ++p) {
      if (label_[p] >= 0) energy += static_cast<double>(dist_[p]) * dist_[p];
    }
    return energy;
  }

 private:
  // Whether pixel p = (i, j) would take tile k, at distance d, over the tile it has.
  bool better(const TileSet& t, std::size_t p, int k, int i, int j, float& d) const {
    if (k < 0 || k == label_[p]) return false;
    const double dx = i + 0.5 - t.x[k], dy = j + 0.5 - t.y[k];
    const double u = dx * t.cos[k] + dy * t.sin[k], v = -dx * t.sin[k] + dy * t.cos[k];
    d = static_cast<float>(std::max(std::abs(u), std::abs(v)));
    if (!(d <= reach_)) return false;
    return d < dist_[p] || (d == dist_[p] && k < label_[p]);
  }

  void offer(const TileSet& t, std::size_t p, int k, int i, int j) {
    float d;
    if (!better(t, p, k, i, j, d)) return;
    label_[p] = k;
    dist_[p] = d;
  }

  // Whether some free pixel would take one of its 4 neighbours' tiles. A round of sweeps offers
  // every free pixel each neighbour's tile, so it changes something exactly then: the first
  // such pixel it reaches, with nothing changed before, still has that offer.
  bool takes_an_offer(const TileSet& t) const {
    const int w = r_.w, h = r_.h;
    std::atomic<bool> found{false};
    const std::size_t rows = static_cast<std::size_t>(h);
    const std::size_t band = draw_detail::four_runs_a_thread(rows, threads_, 8);
    draw_detail::parallel_ranges(rows, band, threads_, [&](int, std::size_t j0, std::size_t j1) {
      float d;
      for (int j = static_cast<int>(j0); j < static_cast<int>(j1) && !found.load(std::memory_order_relaxed); ++j) {
        const std::size_t row = r_.at(0, j);
        for (int i = 0; i < w; ++i) {
          const std::size_t p = row + i;
          if (state_[p] != kFree) continue;
          if ((i > 0 && better(t, p, label_[p - 1], i, j, d)) || (i + 1 < w && better(t, p, label_[p + 1], i, j, d)) ||
              (j > 0 && better(t, p, label_[p - w], i, j, d)) || (j + 1 < h && better(t, p, label_[p + w], i, j, d))) {
            found.store(true, std::memory_order_relaxed);
            return;
          }
        }
      }
    });
    return found.load();
  }

  // Bottom to top, each row from its left and lower neighbours, then from its right ones.
  void sweep_up(const TileSet& t) {
    const int w = r_.w;
    for (int j = 0; j < r_.h; ++j) {
      const std::size_t row = r_.at(0, j);
      for (int i = 0; i < w; ++i) {
        const std::size_t p = row + i;
        if (state_[p] != kFree) continue;
        if (i > 0) offer(t, p, label_[p - 1], i, j);
        if (j > 0) offer(t, p, label_[p - w], i, j);
      }
      for (int i = w - 2; i >= 0; --i) {
        const std::size_t p = row + i;
        if (state_[p] == kFree) offer(t, p, label_[p + 1], i, j);
      }
    }
  }

  // Top to bottom, mirrored.
  void sweep_down(const TileSet& t) {
    const int w = r_.w;
    for (int j = r_.h - 1; j >= 0; --j) {
      const std::size_t row = r_.at(0, j);
      for (int i = w - 1; i >= 0; --i) {
        const std::size_t p = row + i;
        if (state_[p] != kFree) continue;
        if (i + 1 < w) offer(t, p, label_[p + 1], i, j);
        if (j + 1 < r_.h) offer(t, p, label_[p + w], i, j);
      }
      for (int i = 1; i < w; ++i) {
        const std::size_t p = row + i;
        if (state_[p] == kFree) offer(t, p, label_[p - 1], i, j);
      }
    }
  }

  const std::vector<std::uint8_t>& state_;
  Raster r_;
  float reach_;
  int threads_;
  std::vector<int> label_;
  std::vector<float> dist_;
};

// Per-tile sums over the cells of the last assignment, in pixel order.
struct CellSums {
  std::vector<double> count, sx, sy;
  std::vector<double> alpha, premul_rgb, plain_rgb;  // 1, 3 and 3 per tile; colours only
};

CellSums sum_cells(const Assigner& a, const Raster& r, std::size_t tiles, const float* reference) {
  CellSums s;
  s.count.assign(tiles, 0.0);
  s.sx.assign(tiles, 0.0);
  s.sy.assign(tiles, 0.0);
  if (reference != nullptr) {
    s.alpha.assign(tiles, 0.0);
    s.premul_rgb.assign(3 * tiles, 0.0);
    s.plain_rgb.assign(3 * tiles, 0.0);
  }
  const std::vector<int>& label = a.labels();
  for (int j = 0; j < r.h; ++j) {
    for (int i = 0; i < r.w; ++i) {
      const std::size_t p = r.at(i, j);
      const int k = label[p];
      if (k < 0) continue;
      s.count[k] += 1.0;
      s.sx[k] += i + 0.5;
      s.sy[k] += j + 0.5;
      if (reference != nullptr) {
        const float* px = reference + 4 * p;
        s.alpha[k] += px[3];
        for (int c = 0; c < 3; ++c) {
          s.premul_rgb[3 * k + c] += static_cast<double>(px[3]) * px[c];
          s.plain_rgb[3 * k + c] += px[c];
        }
      }
    }
  }
  return s;
}

// Drops the tiles whose cell is empty (and their sums), keeping the order of the rest.
void drop_empty(TileSet& t, CellSums& s) {
  std::size_t kept = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (s.count[k] == 0.0) continue;
    t.x[kept] = t.x[k];
    t.y[kept] = t.y[k];
    t.angle[kept] = t.angle[k];
    t.cos[kept] = t.cos[k];
    t.sin[kept] = t.sin[k];
    s.count[kept] = s.count[k];
    s.sx[kept] = s.sx[k];
    s.sy[kept] = s.sy[k];
    if (!s.alpha.empty()) {
      s.alpha[kept] = s.alpha[k];
      for (int c = 0; c < 3; ++c) {
        s.premul_rgb[3 * kept + c] = s.premul_rgb[3 * k + c];
        s.plain_rgb[3 * kept + c] = s.plain_rgb[3 * k + c];
      }
    }
    ++kept;
  }
  for (auto* v : {&t.x, &t.y, &t.angle, &t.cos, &t.sin}) v->resize(kept);
  for (auto* v : {&s.count, &s.sx, &s.sy}) v->resize(kept);
  if (!s.alpha.empty()) {
    s.alpha.resize(kept);
    s.premul_rgb.resize(3 * kept);
    s.plain_rgb.resize(3 * kept);
  }
}

}  // namespace

std::vector<std::uint8_t> mosaic_edge_pixels(const float* reference_rgba, int width, int height, const float* mask,
                                             double edge_threshold) {
  check_size(width, height);
  check_threshold(edge_threshold);
  const Raster r{width, height};
  check_pixels(reference_rgba, mask, r);
  std::vector<std::uint8_t> state = classify_pixels(reference_rgba, mask, r, edge_threshold);
  for (std::uint8_t& v : state) v = v == kEdge ? 1 : 0;
  return state;
}

MosaicTiles mosaic_tiles(const float* reference_rgba, int width, int height, const float* mask,
                         const MosaicSettings& settings) {
  check_size(width, height);
  check_settings(settings, width, height);
  const Raster r{width, height};
  check_pixels(reference_rgba, mask, r);
  const double tile = settings.tile_size;

  const std::vector<std::uint8_t> state = classify_pixels(reference_rgba, mask, r, settings.edge_threshold);
  const int threads = threads_for(settings.threads);
  const Fields fields = orientation_field(state, r, tile, threads);

  // Step 3: one uniform point per grid square; both coordinates are drawn for every square,
  // kept or not, so that the stream (and so every other square's point) does not depend on
  // which squares the mask or the edges reject.
  TileSet tiles;
  DeterministicRandom rng(settings.seed);
  const int nx = static_cast<int>(std::ceil(width / tile)), ny = static_cast<int>(std::ceil(height / tile));
  for (int gy = 0; gy < ny; ++gy) {
    for (int gx = 0; gx < nx; ++gx) {
      const double x = (gx + rng.uniform()) * tile, y = (gy + rng.uniform()) * tile;
      if (free_at(state, r, x, y)) tiles.push(x, y);
    }
  }
  for (std::size_t k = 0; k < tiles.size(); ++k) settle(tiles, k, tiles.x[k], tiles.y[k], state, fields, r, tile);

  // Step 4.
  Assigner assigner(state, r, kReachTiles * tile, threads);
  MosaicTiles out;
  out.energy.reserve(static_cast<std::size_t>(settings.iterations) + 1);
  CellSums sums;
  for (int it = 0;; ++it) {
    throw_if_cancelled();
    out.energy.push_back(assigner.assign(tiles));
    const bool last = it == settings.iterations;
    sums = sum_cells(assigner, r, tiles.size(), last ? reference_rgba : nullptr);
    drop_empty(tiles, sums);
    if (last) break;
    for (std::size_t k = 0; k < tiles.size(); ++k) {
      // The tile had a non-empty cell, so its current place is on a free pixel.
      const double old_x = tiles.x[k], old_y = tiles.y[k];
      tiles.x[k] = sums.sx[k] / sums.count[k];
      tiles.y[k] = sums.sy[k] / sums.count[k];
      settle(tiles, k, old_x, old_y, state, fields, r, tile);
    }
  }

  // Step 5.
  const Eigen::Index n = static_cast<Eigen::Index>(tiles.size());
  out.centers.resize(n, 2);
  out.angles.resize(n);
  out.colors.resize(n, 4);
  for (Eigen::Index k = 0; k < n; ++k) {
    const std::size_t q = static_cast<std::size_t>(k);
    out.centers(k, 0) = tiles.x[q];
    out.centers(k, 1) = tiles.y[q];
    out.angles(k) = tiles.angle[q];
    const double count = sums.count[q], alpha = sums.alpha[q];
    for (int c = 0; c < 3; ++c) {
      // Straight alpha: the colour a viewer sees is the alpha-weighted one.
      const double v = alpha > 0.0 ? sums.premul_rgb[3 * q + c] / alpha : sums.plain_rgb[3 * q + c] / count;
      out.colors(k, c) = static_cast<float>(v);
    }
    out.colors(k, 3) = static_cast<float>(alpha / count);
  }
  return out;
}

}  // namespace livecanvas

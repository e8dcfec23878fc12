#include "livecanvas/intelligent_scissors.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace livecanvas {
namespace {

// The circular bucket queue: a power of two above the largest link cost, so that every
// tentative cost in the queue (within kScissorsMaxLinkCost of the bucket being emptied) has a
// bucket of its own, and the bucket index is a mask.
constexpr int kBuckets = 512;
static_assert(kBuckets > kScissorsMaxLinkCost, "the queue must span every link cost");
constexpr std::uint32_t kUnreached = std::numeric_limits<std::uint32_t>::max();
constexpr std::uint8_t kReached = 8, kSettled = 128;

// Link directions 0 … 7 counter-clockwise from +x; direction k is at k/8 turn = 32k/256.
constexpr int kDx[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kDy[8] = {0, 1, 1, 1, 0, -1, -1, -1};

std::string point_text(const Eigen::RowVector2d& p) {
  std::ostringstream s;
  s << "(" << p(0) << ", " << p(1) << ")";
  return s.str();
}

// Throws unless point lies in the image; `what` names it ("the seed", "seed 3", "the target").
void check_inside(const Eigen::RowVector2d& point, int width, int height, const std::string& what) {
  // Written so that NaN fails too.
  if (!(point(0) >= 0.0 && point(0) < width && point(1) >= 0.0 && point(1) < height)) {
    throw std::invalid_argument(what + " (x, y) = " + point_text(point) + " is outside the " + std::to_string(width) +
                                " by " + std::to_string(height) + " image (0 <= x < " + std::to_string(width) +
                                ", 0 <= y < " + std::to_string(height) + ")");
  }
}

// The index of the pixel that holds point, in an array of rows `stride` long with `border`
// pixels of border.
std::int64_t pixel_index(const Eigen::RowVector2d& point, std::int64_t stride, int border) {
  return (static_cast<std::int64_t>(std::floor(point(1))) + border) * stride + static_cast<std::int64_t>(std::floor(point(0))) +
         border;
}

// |a − b| for angles in 1/256 turns, in [0, 128].
inline int angle_distance(int a, int b) {
  const int d = (a - b) & 255;
  return d > 128 ? 256 - d : d;
}

// The quantised l(p, q) for the link p → q in direction k, from the two pixels' features. The
// one definition of a link's cost, used by the search and by ScissorsImage::link_cost.
inline int link_cost_of(std::uint32_t fp, std::uint32_t fq, int k, const std::uint8_t* direction_cost) {
  const int ap = static_cast<int>(fp >> 16) & 255, aq = static_cast<int>(fq >> 16) & 255;
  int line = 32 * k;  // the angle of q − p
  int a1 = angle_distance(ap, line);
  // L must make D(p)·L >= 0: beyond a quarter turn from D(p), L is p − q instead. Exactly a
  // quarter turn (D(p)·L = 0) keeps q − p.
  if (a1 > 64) {
    a1 = 128 - a1;
    line += 128;
  }
  const int a2 = angle_distance(aq, line);  // acos(L·D(q)), up to half a turn
  const int base = (k & 1) ? static_cast<int>(fq >> 8) & 255 : static_cast<int>(fq) & 255;
  return base + direction_cost[a1 + a2];
}

// The direction of (x, y) in 1/256 turns, rounded, in 0 … 255 (0 for (0, 0)). std::atan2 per
// pixel is a large part of the precompute at 4K; this octant reduction with
// atan z ≈ z(π/4 + 0.273(1 − z)) on [0, 1] is within 0.004 rad (a sixth of a 1/256-turn step),
// plain float arithmetic (the same bytes everywhere), and selects without branches, so that
// the compiler can vectorise the loop that calls it.
inline std::uint32_t angle_byte(float y, float x) {
  const float pi = 3.14159265358979f;
  const float ax = std::fabs(x), ay = std::fabs(y);
  const float hi = std::max(ax, ay), lo = std::min(ax, ay);
  const float z = lo / std::max(hi, 1e-30f);  // 0 for (0, 0); no branch around the division
  float a = z * (0.25f * pi + 0.273f * (1.0f - z));
  // The octants as a = sign·a + base with both chosen among constants, which the compiler
  // turns into masks (selecting between two computed values it keeps as a branch).
  a = (ay > ax ? -1.0f : 1.0f) * a + (ay > ax ? 0.5f * pi : 0.0f);
  a = (x < 0.0f ? -1.0f : 1.0f) * a + (x < 0.0f ? pi : 0.0f);
  a = (y < 0.0f ? -1.0f : 1.0f) * a;
  // a in [−π, π]: shifted by a whole turn to round a positive number.
  return static_cast<std::uint32_t>(static_cast<int>(a * (128.0f / pi) + 256.5f)) & 255u;
}

void check_settings(const ScissorsSettings& s) {
  const double w[4] = {s.zero_crossing_weight, s.direction_weight, s.magnitude_weight, s.darkness_weight};
  for (double v : w) {
    if (!(std::isfinite(v) && v >= 0.0)) {
      std::ostringstream m;
      m << "scissors weights must be finite and >= 0, got (zero_crossing " << w[0] << ", direction " << w[1]
        << ", magnitude " << w[2] << ", darkness " << w[3] << ")";
      throw std::invalid_argument(m.str());
    }
  }
  if (w[0] + w[1] + w[2] + w[3] <= 0.0) throw std::invalid_argument("scissors weights must not all be zero");
  if (!(s.min_edge_gradient >= 0.0 && s.min_edge_gradient <= 1.0)) {
    throw std::invalid_argument("scissors min_edge_gradient must be in [0, 1], got " +
                                std::to_string(s.min_edge_gradient));
  }
}

// A copy of `src` (h by w, row-major) with a border of one replicated pixel, (h+2) by (w+2):
// the filters below then read every neighbour without a bounds test.
void pad_replicate(const float* src, int w, int h, std::vector<float>& out) {
  const std::size_t pw = static_cast<std::size_t>(w) + 2;
  out.resize(pw * (static_cast<std::size_t>(h) + 2));
  for (int r = -1; r <= h; ++r) {
    const float* row = src + static_cast<std::size_t>(std::min(std::max(r, 0), h - 1)) * w;
    float* o = out.data() + static_cast<std::size_t>(r + 1) * pw;
    o[0] = row[0];
    std::copy(row, row + w, o + 1);
    o[w + 1] = row[w - 1];
  }
}

// Fills the border of a (h+2) by (w+2) array from the nearest pixel inside.
void replicate_border(std::vector<float>& a, int w, int h) {
  const std::size_t pw = static_cast<std::size_t>(w) + 2;
  for (int r = 1; r <= h; ++r) {
    float* row = a.data() + r * pw;
    row[0] = row[1];
    row[w + 1] = row[w];
  }
  std::copy(a.begin() + pw, a.begin() + 2 * pw, a.begin());
  std::copy(a.end() - 2 * pw, a.end() - pw, a.end() - pw);
}

}  // namespace

int ScissorsImage::link_cost(int x, int y, int dx, int dy) const {
  int k = 0;
  while (k < 8 && (kDx[k] != dx || kDy[k] != dy)) ++k;
  if (k == 8) throw std::invalid_argument("a scissors link goes to one of the 8 neighbours: dx, dy in {-1, 0, 1}, not both 0");
  const std::size_t stride = static_cast<std::size_t>(width) + 2;
  const std::size_t p = (static_cast<std::size_t>(y) + 1) * stride + x + 1, q = p + dx + static_cast<std::ptrdiff_t>(dy) * stride;
  return link_cost_of(features[p], features[q], k, direction_cost.data());
}

ScissorsSettings scissors_line_settings() {
  ScissorsSettings s;
  s.zero_crossing_weight = 0.0;
  s.direction_weight = 0.2;
  s.magnitude_weight = 0.1;
  s.darkness_weight = 0.7;
  return s;
}

ScissorsImage scissors_precompute(const ScissorsGrey& grey, const ScissorsSettings& settings) {
  check_settings(settings);
  const Eigen::Index rows = grey.rows(), cols = grey.cols();
  if (rows == 0 || cols == 0) {
    throw std::invalid_argument("the scissors image has no pixels (" + std::to_string(cols) + " by " +
                                std::to_string(rows) + ")");
  }
  // Pixel indices (with the border) are 32-bit in the queue.
  if ((rows + 2) * (cols + 2) > (Eigen::Index(1) << 31)) {
    throw std::invalid_argument("the scissors image is too large (" + std::to_string(cols) + " by " +
                                std::to_string(rows) + "; at most 2^31 pixels)");
  }
  const int w = static_cast<int>(cols), h = static_cast<int>(rows);
  const float* image = grey.data();
  for (Eigen::Index k = 0; k < rows * cols; ++k) {
    if (!std::isfinite(image[k])) {
      throw std::invalid_argument("the scissors image has a non-finite value at pixel (x, y) = (" +
                                  std::to_string(k % cols) + ", " + std::to_string(k / cols) + ")");
    }
    // Far past any picture's range the gradients' squares overflow a float (then NaN costs).
    if (std::abs(image[k]) > kMaxScissorsValue) {
      throw std::invalid_argument("the scissors image has the value " + std::to_string(image[k]) + " at pixel (x, y) = (" +
                                  std::to_string(k % cols) + ", " + std::to_string(k / cols) +
                                  "); grey values must lie within ±1e6 (a picture's are 0 … 1)");
    }
  }
  const std::size_t pw = static_cast<std::size_t>(w) + 2, n = static_cast<std::size_t>(w) * h;

  ScissorsImage out;
  out.width = w;
  out.height = h;
  out.features.assign(pw * (static_cast<std::size_t>(h) + 2), 0);

  // One pass over the rows computes, from the column sums vs = dn + 2·mid + up and the column
  // differences vd = up − dn (c = −1 … w):
  //   the Sobel gradient (its 1-2-1 cross weights already smooth), per pixel of distance:
  //     gx = (vs[c+1] − vs[c−1]) / 8, gy = (vd[c−1] + 2 vd[c] + vd[c+1]) / 8, magnitude into g
  //     and the direction of D = (gy, −gx) into the features' bits 16–23;
  //   the image smoothed by the 3 by 3 binomial filter, (vs[c−1] + 2 vs[c] + vs[c+1]) / 16, for
  //     the Laplacian: that of the raw pixels flips sign on every bit of noise.
  std::vector<float> padded, smooth(pw * (static_cast<std::size_t>(h) + 2)), g(n);
  pad_replicate(image, w, h, padded);
  std::vector<float> vs_row(pw), vd_row(pw);
  float max_g = 0.0f;
  for (int r = 0; r < h; ++r) {
    const float* dn = padded.data() + static_cast<std::size_t>(r) * pw;  // row r − 1, from column −1
    const float* mid = dn + pw;
    const float* up = mid + pw;
    for (std::size_t c = 0; c < pw; ++c) {
      vs_row[c] = dn[c] + 2.0f * mid[c] + up[c];
      vd_row[c] = up[c] - dn[c];
    }
    const float* vs = vs_row.data() + 1;  // column c at vs[c], c = −1 … w
    const float* vd = vd_row.data() + 1;
    float* gr = g.data() + static_cast<std::size_t>(r) * w;
    float* sr = smooth.data() + static_cast<std::size_t>(r + 1) * pw + 1;
    std::uint32_t* fr = out.features.data() + static_cast<std::size_t>(r + 1) * pw + 1;
    for (int c = 0; c < w; ++c) {
      const float gx = 0.125f * (vs[c + 1] - vs[c - 1]);
      const float gy = 0.125f * (vd[c - 1] + 2.0f * vd[c] + vd[c + 1]);
      gr[c] = gx * gx + gy * gy;  // squared here: see below
      sr[c] = 0.0625f * (vs[c - 1] + 2.0f * vs[c] + vs[c + 1]);
      fr[c] = angle_byte(-gx, gy) << 16;
    }
    // Eigen's packet square root: std::sqrt keeps a branch for errno that stops the loop above
    // from vectorising.
    Eigen::Map<Eigen::ArrayXf> magnitude(gr, w);
    magnitude = magnitude.sqrt();
    max_g = std::max(max_g, magnitude.maxCoeff());
  }
  // The Laplacian goes into `padded`, whose image is no longer needed. Borders replicate the
  // nearest pixel, as for the image: the smoothed image's so that the Laplacian needs no
  // bounds tests, the Laplacian's so that a border value always has its neighbour's sign and
  // is never a zero-crossing partner.
  replicate_border(smooth, w, h);
  for (int r = 0; r < h; ++r) {
    const float* s = smooth.data() + static_cast<std::size_t>(r + 1) * pw + 1;
    const float* sd = s - pw;
    const float* su = s + pw;
    float* l = padded.data() + static_cast<std::size_t>(r + 1) * pw + 1;
    for (int c = 0; c < w; ++c) l[c] = s[c - 1] + s[c + 1] + sd[c] + su[c] - 4.0f * s[c];
  }
  // fI from the smoothed image (kept only when it is weighted).
  const bool darkness = settings.darkness_weight > 0.0;
  float dark_min = 0.0f, inv_dark_range = 0.0f;
  if (darkness) {
    dark_min = std::numeric_limits<float>::max();
    float dark_max = -dark_min;
    for (int r = 0; r < h; ++r) {
      const float* s = smooth.data() + static_cast<std::size_t>(r + 1) * pw + 1;
      for (int c = 0; c < w; ++c) dark_min = std::min(dark_min, s[c]), dark_max = std::max(dark_max, s[c]);
    }
    inv_dark_range = dark_max > dark_min ? 1.0f / (dark_max - dark_min) : 0.0f;
  } else {
    std::vector<float>().swap(smooth);
  }
  replicate_border(padded, w, h);

  const double wsum = settings.zero_crossing_weight + settings.direction_weight + settings.magnitude_weight +
                      settings.darkness_weight;
  const float wi = static_cast<float>(255.0 * settings.darkness_weight / wsum);
  const float wi_orthogonal = static_cast<float>(255.0 * settings.darkness_weight / wsum / std::sqrt(2.0));
  const float wz = static_cast<float>(255.0 * settings.zero_crossing_weight / wsum);
  const float wg = static_cast<float>(255.0 * settings.magnitude_weight / wsum);
  const float wg_orthogonal = static_cast<float>(255.0 * settings.magnitude_weight / wsum / std::sqrt(2.0));
  const double wd = 255.0 * settings.direction_weight / wsum;
  // fD = (2/3π)(θ1 + θ2) with θ in 1/256 turns = (θ1 + θ2)/192: 1 at the worst, 64 + 128.
  for (int k = 0; k <= 192; ++k) out.direction_cost[k] = static_cast<std::uint8_t>(std::lround(wd * k / 192.0));
  const float min_g = static_cast<float>(settings.min_edge_gradient) * max_g;
  const float inv_max_g = max_g > 0.0f ? 1.0f / max_g : 0.0f;  // a flat image: fG = 1 everywhere
  for (int r = 0; r < h; ++r) {
    const float* l = padded.data() + static_cast<std::size_t>(r + 1) * pw + 1;
    const float* ld = l - pw;
    const float* lu = l + pw;
    const float* gr = g.data() + static_cast<std::size_t>(r) * w;
    const float* sr = darkness ? smooth.data() + static_cast<std::size_t>(r + 1) * pw + 1 : nullptr;
    std::uint32_t* fr = out.features.data() + static_cast<std::size_t>(r + 1) * pw + 1;
    for (int c = 0; c < w; ++c) {
      const float fi = darkness ? (sr[c] - dark_min) * inv_dark_range : 0.0f;
      // A zero-crossing between p and a 4-neighbour q (signs: > 0 against <= 0) is marked at
      // whichever of the two has the smaller |Laplacian|, at p on a tie when q comes after p
      // in memory, so that each crossing marks exactly one pixel of the pair. Bitwise & and |
      // rather than && and ||: no branches, so the loop vectorises.
      const float lp = l[c], ap = std::fabs(lp);
      const bool positive = lp > 0.0f;
      const float west = l[c - 1], east = l[c + 1], south = ld[c], north = lu[c];
      const bool crossing =
          (gr[c] >= min_g) &
          ((((west > 0.0f) != positive) & (ap < std::fabs(west))) | (((east > 0.0f) != positive) & (ap <= std::fabs(east))) |
           (((south > 0.0f) != positive) & (ap < std::fabs(south))) | (((north > 0.0f) != positive) & (ap <= std::fabs(north))));
      const float zero_term = crossing ? 0.0f : wz;
      const float fg = 1.0f - gr[c] * inv_max_g;
      // Rounded to nearest; all terms are >= 0.
      const auto o = static_cast<std::uint32_t>(static_cast<int>(zero_term + wg_orthogonal * fg + wi_orthogonal * fi + 0.5f));
      const auto d = static_cast<std::uint32_t>(static_cast<int>(zero_term + wg * fg + wi * fi + 0.5f));
      fr[c] |= std::min(o, 255u) | std::min(d, 255u) << 8;
    }
  }
  return out;
}

ScissorsSearch::ScissorsSearch(const ScissorsImage& image, const Eigen::RowVector2d& seed) : image_(&image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.features.size() != (static_cast<std::size_t>(image.width) + 2) * (static_cast<std::size_t>(image.height) + 2)) {
    throw std::invalid_argument("the scissors image is empty or not from scissors_precompute");
  }
  check_inside(seed, image.width, image.height, "the seed");
  seed_x_ = static_cast<int>(std::floor(seed(0)));
  seed_y_ = static_cast<int>(std::floor(seed(1)));
  // With the features' border, whose cost 0 marks it settled: the search never goes there, and
  // never needs to test whether a neighbour is in the image.
  const std::size_t stride = static_cast<std::size_t>(image.width) + 2, n = image.features.size();
  dist_.assign(n, kUnreached);
  std::fill(dist_.begin(), dist_.begin() + stride, 0u);
  std::fill(dist_.end() - stride, dist_.end(), 0u);
  for (std::size_t r = 1; r + 1 < n / stride; ++r) dist_[r * stride] = dist_[r * stride + stride - 1] = 0;
  state_.assign(n, 0);
  buckets_.resize(kBuckets);
  const std::size_t s = (static_cast<std::size_t>(seed_y_) + 1) * stride + seed_x_ + 1;
  dist_[s] = 0;
  state_[s] = kReached;
  buckets_[0].push_back(static_cast<std::uint32_t>(s));
  queued_ = 1;
}

std::int64_t ScissorsSearch::pixel_of(const Eigen::RowVector2d& point, const char* what) const {
  check_inside(point, image_->width, image_->height, what);
  return pixel_index(point, image_->width + 2, 1);
}

bool ScissorsSearch::is_settled(const Eigen::RowVector2d& target) const {
  if (!(target(0) >= 0.0 && target(0) < image_->width && target(1) >= 0.0 && target(1) < image_->height)) return false;
  return !state_.empty() && (state_[pixel_index(target, image_->width + 2, 1)] & kSettled) != 0;
}

void ScissorsSearch::extend_to(const Eigen::RowVector2d& target) {
  const std::int64_t t = pixel_of(target, "the target");
  if (state_.empty()) throw std::invalid_argument("this scissors search gave its arrays away (take_map)");
  if (!(state_[t] & kSettled)) expand(t);
}

void ScissorsSearch::expand(std::int64_t stop_pixel) {
  const std::ptrdiff_t stride = image_->width + 2;
  // Restricted pointers and local counters: the state bytes are unsigned char, whose stores
  // may alias anything, and without this the compiler reloads every member, bucket pointer
  // and counter after each one (it halves the speed).
  const std::uint32_t* __restrict features = image_->features.data();
  const std::uint8_t* __restrict direction_cost = image_->direction_cost.data();
  std::uint32_t* __restrict dist = dist_.data();
  std::uint8_t* __restrict state = state_.data();
  std::vector<std::uint32_t>* __restrict buckets = buckets_.data();
  std::ptrdiff_t offset[8];
  for (int k = 0; k < 8; ++k) offset[k] = kDx[k] + kDy[k] * stride;
  std::uint64_t now = now_;
  std::int64_t queued = queued_, settled = settled_;
  auto save = [&] {
    now_ = now;
    queued_ = queued;
    settled_ = settled;
  };

  while (queued > 0) {
    std::vector<std::uint32_t>& bucket = buckets[now & (kBuckets - 1)];
    // Last in, first out within a bucket: any fixed order gives cheapest paths, and this one
    // needs no head index. Zero-cost links push into this same bucket, which is fine.
    while (!bucket.empty()) {
      const std::uint32_t p = bucket.back();
      bucket.pop_back();
      --queued;
      const std::uint32_t base = dist[p];
      // Lazy deletion: a pixel whose cost went down was pushed again into an earlier bucket
      // and settled from there; its older entries are skipped here. (A pixel is pushed once
      // per strictly lower cost, so only one entry can match now.)
      if (base != now) continue;
      state[p] |= kSettled;
      ++settled;
      const std::uint32_t fp = features[p];
      for (int k = 0; k < 8; ++k) {
        const std::uint32_t q = static_cast<std::uint32_t>(p + offset[k]);
        const std::uint32_t old = dist[q];
        // Settled pixels and the border have costs <= base: links cost >= 0, so they cannot
        // improve, and their features need not be read.
        if (old <= base) continue;
        const std::uint32_t c = base + static_cast<std::uint32_t>(link_cost_of(fp, features[q], k, direction_cost));
        if (c < old) {
          dist[q] = c;
          state[q] = static_cast<std::uint8_t>(kReached | k);
          buckets[c & (kBuckets - 1)].push_back(q);
          ++queued;
        }
      }
      if (p == stop_pixel) return save();
    }
    ++now;
    // Costs are 32-bit; kUnreached is the largest. Reached only by paths of more than 16
    // million of the most expensive links.
    if (now + kScissorsMaxLinkCost >= kUnreached) {
      save();
      throw std::overflow_error("scissors path costs overflowed 32 bits");
    }
  }
  save();
}

namespace {

// The path of pixel centres from the seed to pixel `to`, following arrival directions back.
// Pixel indices in rows `stride` long with `border` pixels of border, `size` of them in all.
// The checks matter only for a ScissorsMap that did not come from scissors_map: a path is never
// longer than the image has pixels, and never leaves it.
template <class Arrival>
Points2 trace_back(std::int64_t stride, int border, std::int64_t size, std::int64_t seed, std::int64_t to,
                   const Arrival& arrival_of) {
  std::vector<std::int64_t> pixels{to};
  while (pixels.back() != seed) {
    const int k = arrival_of(pixels.back());
    const std::int64_t next = pixels.back() - (kDx[k] + kDy[k] * stride);
    if (next < 0 || next >= size || static_cast<std::int64_t>(pixels.size()) >= size)
      throw std::invalid_argument("the scissors map's arrival directions are not from scissors_map");
    pixels.push_back(next);
  }
  Points2 path(static_cast<Eigen::Index>(pixels.size()), 2);
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const std::int64_t p = pixels[pixels.size() - 1 - i];
    path(static_cast<Eigen::Index>(i), 0) = static_cast<double>(p % stride - border) + 0.5;
    path(static_cast<Eigen::Index>(i), 1) = static_cast<double>(p / stride - border) + 0.5;
  }
  return path;
}

}  // namespace

Points2 ScissorsSearch::path_to(const Eigen::RowVector2d& target) {
  extend_to(target);
  const std::int64_t stride = image_->width + 2, seed = (seed_y_ + 1) * stride + seed_x_ + 1;
  return trace_back(stride, 1, static_cast<std::int64_t>(state_.size()), seed, pixel_index(target, stride, 1),
                    [&](std::int64_t p) { return state_[p] & 7; });
}

ScissorsMap ScissorsSearch::take_map() {
  if (state_.empty()) throw std::invalid_argument("this scissors search gave its arrays away (take_map)");
  expand(-1);
  const int w = image_->width, h = image_->height;
  ScissorsMap map;
  map.width = w;
  map.height = h;
  map.seed = Eigen::Vector2i(seed_x_, seed_y_);
  // Without the border.
  const Eigen::Index stride = w + 2;
  map.cost = Eigen::Map<const Eigen::Matrix<std::uint32_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>, 0,
                        Eigen::OuterStride<>>(dist_.data() + stride + 1, h, w, Eigen::OuterStride<>(stride));
  std::vector<std::uint32_t>().swap(dist_);
  map.arrival.resize(h, w);
  for (int r = 0; r < h; ++r) {
    const std::uint8_t* s = state_.data() + (r + 1) * stride + 1;
    std::uint8_t* a = map.arrival.data() + static_cast<std::size_t>(r) * w;
    for (int c = 0; c < w; ++c) a[c] = static_cast<std::uint8_t>(s[c] & 7);
  }
  map.arrival(seed_y_, seed_x_) = 255;
  std::vector<std::uint8_t>().swap(state_);
  std::vector<std::vector<std::uint32_t>>().swap(buckets_);
  return map;
}

ScissorsMap scissors_map(const ScissorsImage& image, const Eigen::RowVector2d& seed) {
  ScissorsSearch search(image, seed);
  return search.take_map();
}

Points2 scissors_path(const ScissorsMap& map, const Eigen::RowVector2d& target) {
  if (map.width <= 0 || map.height <= 0 || map.arrival.rows() != map.height || map.arrival.cols() != map.width) {
    throw std::invalid_argument("the scissors map is empty or not from scissors_map");
  }
  check_inside(target, map.width, map.height, "the target");
  const std::int64_t seed = static_cast<std::int64_t>(map.seed(1)) * map.width + map.seed(0);
  const std::uint8_t* arrival = map.arrival.data();
  if (map.seed(0) < 0 || map.seed(1) < 0 || map.seed(0) >= map.width || map.seed(1) >= map.height)
    throw std::invalid_argument("the scissors map's seed is outside its image");
  return trace_back(map.width, 0, static_cast<std::int64_t>(map.arrival.size()), seed, pixel_index(target, map.width, 0),
                    [&](std::int64_t p) {
    if (arrival[p] > 7) throw std::invalid_argument("the scissors map's arrival directions are not from scissors_map");
    return static_cast<int>(arrival[p]);
  });
}

Loop scissors_loop(const ScissorsImage& image, const Points2& seeds) {
  std::vector<Eigen::Index> kept;  // seeds not in the pixel of the seed kept before them
  std::int64_t last = -1;
  for (Eigen::Index i = 0; i < seeds.rows(); ++i) {
    check_inside(seeds.row(i), image.width, image.height, "scissors seed " + std::to_string(i));
    const std::int64_t p = pixel_index(seeds.row(i), image.width, 0);
    if (p != last) kept.push_back(i);
    last = p;
  }
  // Cyclically: the last seeds in the first one's pixel close the loop already.
  while (kept.size() > 1 &&
         pixel_index(seeds.row(kept.back()), image.width, 0) == pixel_index(seeds.row(kept[0]), image.width, 0))
    kept.pop_back();
  if (kept.size() < 2) {
    throw std::invalid_argument("scissors_loop needs at least 2 different seeds (seeds in different pixels), got " +
                                std::to_string(seeds.rows()) + " seed(s) in " + std::to_string(kept.size()) + " pixel(s)");
  }
  std::vector<Points2> legs;
  Eigen::Index total = 0;
  for (std::size_t i = 0; i < kept.size(); ++i) {
    ScissorsSearch search(image, seeds.row(kept[i]));
    legs.push_back(search.path_to(seeds.row(kept[(i + 1) % kept.size()])));
    total += legs.back().rows() - 1;  // each leg's last point is the next leg's first
  }
  Loop loop(total, 2);
  Eigen::Index row = 0;
  for (const Points2& leg : legs) {
    loop.middleRows(row, leg.rows() - 1) = leg.topRows(leg.rows() - 1);
    row += leg.rows() - 1;
  }
  return loop;
}

}  // namespace livecanvas

#include "livecanvas/draw_stamps.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace livecanvas {

namespace {

constexpr double kSub = 256.0;  // centres are snapped to 1/kSub px

// One mip level as a stamp samples it: texel coordinate X = ax·dx + (bx·dy + cx) (and Y
// likewise) for the pixel centre at offset (dx, dy) from the stamp's centre, in texels from
// the centre of texel 0.
struct Level {
  const float* texels;
  int w, h;
  float wmax, hmax;  // w − 1, h − 1: the clamp to the edge texels
  float ax, bx, cx, ay, by, cy;
};

// A visible stamp in its own pixel frame: the centre is pixel (ci, cj) plus (fx, fy) in
// [0, 1)², both exact, so anything computed from (i − ci) and the fraction is the same for
// the stamp moved by whole pixels.
struct Stamp {
  int ci, cj;
  double offx, offy;  // ½ − fx, ½ − fy: pixel centre i is at dx = (i − ci) + offx
  // Inside test, s·D = as·dx + bs·dy and t·D = at·dx + bt·dy with D = |det(u, v)| > 0,
  // unnormalised so that stamps of round sizes put their edges exactly where they belong.
  double as, bs, at, bt, half_d;  // half_d = D / 2
  int x0, x1, y0, y1;             // pixels its bounding box touches, clipped to the frame
  Level lo, hi;                   // mip levels; hi is used only when blend > 0
  float blend;                    // weight of hi in [0, 1)
  bool two;                       // whether hi is sampled at all
  float color[4];
};

// Splits a centre coordinate, snapped to 1/kSub px, into whole pixel and fraction.
void split(double c, int& whole, double& frac) {
  const auto k = static_cast<std::int64_t>(std::nearbyint(c * kSub));
  const std::int64_t sub = static_cast<std::int64_t>(kSub);
  const std::int64_t w = k >= 0 ? k / sub : -((-k + sub - 1) / sub);  // floor division
  whole = static_cast<int>(w);
  frac = static_cast<double>(k - w * sub) / kSub;
}

// The range of offsets k = i − ci of pixel centres dx = k + off with lo_incl <= a·dx + r <
// hi_excl, intersected with [kmin, kmax] (which it narrows; empty when kmin > kmax after).
void clip_span(double a, double r, double lo_incl, double hi_excl, double off, int& kmin, int& kmax) {
  if (a == 0.0) {
    if (!(r >= lo_incl && r < hi_excl)) kmin = kmax + 1;
    return;
  }
  double lo, hi;
  bool lo_open, hi_open;
  if (a > 0.0) {
    lo = (lo_incl - r) / a, hi = (hi_excl - r) / a, lo_open = false, hi_open = true;
  } else {
    lo = (hi_excl - r) / a, hi = (lo_incl - r) / a, lo_open = true, hi_open = false;
  }
  // Clamped to the box first, so that the conversions to int cannot overflow.
  const double klo = std::clamp(lo - off, static_cast<double>(kmin) - 1.0, static_cast<double>(kmax) + 1.0);
  const double khi = std::clamp(hi - off, static_cast<double>(kmin) - 1.0, static_cast<double>(kmax) + 1.0);
  const int first = static_cast<int>(lo_open ? std::floor(klo) + 1.0 : std::ceil(klo));
  const int last = static_cast<int>(hi_open ? std::ceil(khi) - 1.0 : std::floor(khi));
  kmin = std::max(kmin, first);
  kmax = std::min(kmax, last);
}

// Bilinear sample of level L at texel coordinates (X, Y), clamped to the edge texels.
inline void bilinear(const Level& L, float X, float Y, float out[4]) {
  // Written so that a NaN (which valid input cannot make) would clamp to 0, not index wild.
  X = X > 0.0f ? (X < L.wmax ? X : L.wmax) : 0.0f;
  Y = Y > 0.0f ? (Y < L.hmax ? Y : L.hmax) : 0.0f;
  const int x0 = static_cast<int>(X), y0 = static_cast<int>(Y);  // floor: both are >= 0
  const float fx = X - static_cast<float>(x0), fy = Y - static_cast<float>(y0);
  const std::size_t dx = x0 < L.w - 1 ? 4 : 0;
  const std::size_t dy = y0 < L.h - 1 ? static_cast<std::size_t>(L.w) * 4 : 0;
  const float* p = L.texels + (static_cast<std::size_t>(y0) * static_cast<std::size_t>(L.w) + static_cast<std::size_t>(x0)) * 4;
  const float* q = p + dy;
  float bottom[4], top[4];
  for (int c = 0; c < 4; ++c) bottom[c] = p[c] + (p[dx + c] - p[c]) * fx;
  for (int c = 0; c < 4; ++c) top[c] = q[c] + (q[dx + c] - q[c]) * fx;
  for (int c = 0; c < 4; ++c) out[c] = bottom[c] + (top[c] - bottom[c]) * fy;
}

// Composites the part of stamp d inside the tile [tx0, tx1] × [ty0, ty1] (pixels,
// inclusive). Each row's span of inside pixels and each pixel's texel coordinates come from
// the row's and column's offsets to the stamp's centre alone, so every pixel gets the same
// value whichever tile it is drawn in and wherever the stamp is.
void draw_stamp_in_tile(const Stamp& d, int tx0, int tx1, int ty0, int ty1, Frame& frame) {
  const int x0 = std::max(d.x0, tx0), x1 = std::min(d.x1, tx1);
  const int y0 = std::max(d.y0, ty0), y1 = std::min(d.y1, ty1);
  if (x0 > x1 || y0 > y1) return;
  const float offx = static_cast<float>(d.offx);  // a multiple of 1/256 in (−½, ½]: exact
  const Level& lo = d.lo;
  const Level& hi = d.hi;
  for (int j = y0; j <= y1; ++j) {
    const int kj = j - d.cj;
    const double dy = static_cast<double>(kj) + d.offy;
    // Pixels of this row whose centre is inside: −D/2 <= s·D < D/2 and the same for t.
    int kmin = x0 - d.ci, kmax = x1 - d.ci;
    clip_span(d.as, d.bs * dy, -d.half_d, d.half_d, d.offx, kmin, kmax);
    if (kmin > kmax) continue;
    clip_span(d.at, d.bt * dy, -d.half_d, d.half_d, d.offx, kmin, kmax);
    if (kmin > kmax) continue;
    const float dyf = static_cast<float>(kj) + static_cast<float>(d.offy);  // exact, like offx
    const float rlx = lo.bx * dyf + lo.cx, rly = lo.by * dyf + lo.cy;
    const float rhx = hi.bx * dyf + hi.cx, rhy = hi.by * dyf + hi.cy;
    float* px = frame.rgba + (static_cast<std::size_t>(j) * static_cast<std::size_t>(frame.width) +
                              static_cast<std::size_t>(d.ci + kmin)) * 4;
    for (int k = kmin; k <= kmax; ++k, px += 4) {
      const float dxf = static_cast<float>(k) + offx;
      float texel[4];
      bilinear(lo, lo.ax * dxf + rlx, lo.ay * dxf + rly, texel);
      if (d.two) {
        float other[4];
        bilinear(hi, hi.ax * dxf + rhx, hi.ay * dxf + rhy, other);
        for (int c = 0; c < 4; ++c) texel[c] += (other[c] - texel[c]) * d.blend;
      }
      float src[4];
      for (int c = 0; c < 4; ++c) src[c] = texel[c] * d.color[c];
      // A transparent texel changes nothing (out·1 + 0); skipping it spares the write.
      if (src[3] == 0.0f && src[0] == 0.0f && src[1] == 0.0f && src[2] == 0.0f) continue;
      draw_detail::over(px, src, 1.0f);
    }
  }
}

// Throws unless textures[t] is shaped as build_mipmaps makes it (so that sampling cannot
// read outside its levels).
void check_texture(const MipTexture& tex, std::size_t t) {
  const std::string name = "texture " + std::to_string(t);
  if (tex.levels.empty()) throw std::invalid_argument(name + " has no levels (make it with build_mipmaps)");
  for (std::size_t k = 0; k < tex.levels.size(); ++k) {
    const Texture& L = tex.levels[k];
    const int want_w = k == 0 ? L.width : std::max(1, tex.levels[k - 1].width / 2);
    const int want_h = k == 0 ? L.height : std::max(1, tex.levels[k - 1].height / 2);
    if (L.width <= 0 || L.height <= 0 || L.width > kMaxTextureSide || L.height > kMaxTextureSide)
      throw std::invalid_argument(name + " level " + std::to_string(k) + " is " + std::to_string(L.width) + " by " +
                                  std::to_string(L.height) + "; sides must be in [1, 16384]");
    if (L.width != want_w || L.height != want_h)
      throw std::invalid_argument(name + " level " + std::to_string(k) + " is " + std::to_string(L.width) + " by " +
                                  std::to_string(L.height) + ", expected " + std::to_string(want_w) + " by " +
                                  std::to_string(want_h) + " (make it with build_mipmaps)");
    if (L.rgba.size() != static_cast<std::size_t>(L.width) * static_cast<std::size_t>(L.height) * 4)
      throw std::invalid_argument(name + " level " + std::to_string(k) + " holds " + std::to_string(L.rgba.size()) +
                                  " floats, not width * height * 4");
  }
}

Level make_level(const Texture& t, double sa, double sb, double ta, double tb) {
  // X = (s + ½)·w − ½ with s = sa·dx + sb·dy (texel centres at integers), Y likewise.
  Level L;
  L.texels = t.rgba.data();
  L.w = t.width;
  L.h = t.height;
  L.wmax = static_cast<float>(t.width - 1);
  L.hmax = static_cast<float>(t.height - 1);
  const double w = t.width, h = t.height;
  L.ax = static_cast<float>(w * sa);
  L.bx = static_cast<float>(w * sb);
  L.cx = static_cast<float>(0.5 * w - 0.5);
  L.ay = static_cast<float>(h * ta);
  L.by = static_cast<float>(h * tb);
  L.cy = static_cast<float>(0.5 * h - 0.5);
  return L;
}

}  // namespace

void draw_stamps(const Points& centers, const Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>& axes,
                 const Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor>& colors,
                 const Eigen::VectorXi& texture_index, const std::vector<MipTexture>& textures,
                 const DrawSettings& settings, Frame& frame) {
  // Everything is checked before the frame is touched.
  const Eigen::Index n = centers.rows();
  if (n > kMaxDrawPrimitives)
    throw std::invalid_argument("too many stamps: " + std::to_string(n) + " (at most " + std::to_string(kMaxDrawPrimitives) + ")");
  if (axes.rows() != n)
    throw std::invalid_argument("need one row of axes per stamp: " + std::to_string(axes.rows()) + " rows for " +
                                std::to_string(n) + " centres");
  if (colors.rows() != n)
    throw std::invalid_argument("need one colour per stamp: " + std::to_string(colors.rows()) + " colours for " +
                                std::to_string(n) + " centres");
  if (texture_index.size() != n)
    throw std::invalid_argument("need one texture index per stamp: " + std::to_string(texture_index.size()) +
                                " indices for " + std::to_string(n) + " centres");
  draw_detail::check_frame(frame);
  const int threads = draw_detail::thread_count(settings);
  for (std::size_t t = 0; t < textures.size(); ++t) check_texture(textures[t], t);
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::string name = "stamp " + std::to_string(i);
    if (!std::isfinite(centers(i, 0)) || !std::isfinite(centers(i, 1))) throw std::invalid_argument(name + " has a non-finite centre");
    for (int k = 0; k < 4; ++k)
      if (!std::isfinite(axes(i, k))) throw std::invalid_argument(name + " has non-finite axes");
    for (int k = 0; k < 4; ++k)
      if (!std::isfinite(colors(i, k))) throw std::invalid_argument(name + " has a non-finite colour");
    const double ex = std::abs(axes(i, 0)) + std::abs(axes(i, 2)), ey = std::abs(axes(i, 1)) + std::abs(axes(i, 3));
    if (ex > kMaxStampExtent || ey > kMaxStampExtent)
      throw std::invalid_argument(name + " is " + std::to_string(ex) + " by " + std::to_string(ey) +
                                  " px across; at most 4096 px per side are supported");
    const int t = texture_index(i);
    if (t < 0 || static_cast<std::size_t>(t) >= textures.size())
      throw std::invalid_argument(name + " has texture index " + std::to_string(t) + " but there are " +
                                  std::to_string(textures.size()) + " textures");
  }

  // Visible stamps, in input order.
  const int w = frame.width, h = frame.height;
  std::vector<Stamp> stamps;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (colors(i, 0) == 0.0f && colors(i, 1) == 0.0f && colors(i, 2) == 0.0f && colors(i, 3) == 0.0f) continue;
    const double ux = axes(i, 0), uy = axes(i, 1), vx = axes(i, 2), vy = axes(i, 3);
    const double det = ux * vy - vx * uy;
    if (!(std::abs(det) >= kMinStampArea)) continue;
    const double x = centers(i, 0), y = centers(i, 1);
    const double hw = 0.5 * (std::abs(ux) + std::abs(vx)), hh = 0.5 * (std::abs(uy) + std::abs(vy));
    // Cheap cull on the unsnapped box (generous by a pixel) before the exact one below: the
    // far-off centres it drops could not even be split into int pixels.
    if (x + hw < -1.0 || y + hh < -1.0 || x - hw > w + 1.0 || y - hh > h + 1.0) continue;
    Stamp d;
    double fx, fy;
    split(x, d.ci, fx);
    split(y, d.cj, fy);
    d.offx = 0.5 - fx;
    d.offy = 0.5 - fy;
    // Box of pixel centres within the half-extents, in the stamp's own frame, then placed.
    d.x0 = std::max(0, d.ci + static_cast<int>(std::ceil(-hw - d.offx)));
    d.x1 = std::min(w - 1, d.ci + static_cast<int>(std::floor(hw - d.offx)));
    d.y0 = std::max(0, d.cj + static_cast<int>(std::ceil(-hh - d.offy)));
    d.y1 = std::min(h - 1, d.cj + static_cast<int>(std::floor(hh - d.offy)));
    if (d.x0 > d.x1 || d.y0 > d.y1) continue;
    // s = (vy·dx − vx·dy) / det, t = (−uy·dx + ux·dy) / det, with det's sign folded in.
    const double sign = det > 0.0 ? 1.0 : -1.0, D = std::abs(det);
    d.as = sign * vy, d.bs = -sign * vx, d.at = -sign * uy, d.bt = sign * ux, d.half_d = 0.5 * D;
    const double sa = d.as / D, sb = d.bs / D, ta = d.at / D, tb = d.bt / D;

    // Level of detail: log2 of the largest singular value of the pixel → level-0 texel map
    // J = [[W·sa, W·sb], [H·ta, H·tb]], from σ² = (E + √(E² − 4·det(J)²)) / 2.
    const MipTexture& tex = textures[static_cast<std::size_t>(texture_index(i))];
    const Texture& base = tex.levels[0];
    const double p = base.width * sa, q = base.width * sb, r = base.height * ta, s = base.height * tb;
    const double E = p * p + q * q + r * r + s * s, dj = p * s - q * r;
    const double sigma2 = 0.5 * (E + std::sqrt(std::max(0.0, E * E - 4.0 * dj * dj)));
    const double lod = 0.5 * std::log2(std::max(sigma2, 1e-300));
    const int last = static_cast<int>(tex.levels.size()) - 1;
    int level = 0;
    d.blend = 0.0f;
    d.two = false;
    if (lod > 0.0) {
      level = static_cast<int>(std::min<double>(last, std::floor(lod)));
      if (level < last) {
        d.blend = static_cast<float>(lod - level);
        d.two = d.blend > 0.0f;
      }
    }
    d.lo = make_level(tex.levels[static_cast<std::size_t>(level)], sa, sb, ta, tb);
    d.hi = make_level(tex.levels[static_cast<std::size_t>(std::min(level + 1, last))], sa, sb, ta, tb);
    for (int k = 0; k < 4; ++k) d.color[k] = colors(i, k);
    stamps.push_back(d);
  }
  if (stamps.empty()) return;

  // Bins in stamp order: each tile composites its stamps bottom to top.
  constexpr int T = draw_detail::kTile;
  const int tiles_x = (w + T - 1) / T, tiles_y = (h + T - 1) / T;
  const draw_detail::TileBins bins = draw_detail::bin_by_tile(tiles_x * tiles_y, stamps.size(), [&](std::size_t k, auto&& add) {
    const Stamp& d = stamps[k];
    for (int ty = d.y0 / T; ty <= d.y1 / T; ++ty)
      for (int tx = d.x0 / T; tx <= d.x1 / T; ++tx) add(ty * tiles_x + tx);
  });

  draw_detail::run_tiles(bins, threads, [&](int t) {
    const int tx0 = (t % tiles_x) * T, ty0 = (t / tiles_x) * T;
    const int tx1 = std::min(tx0 + T, w) - 1, ty1 = std::min(ty0 + T, h) - 1;
    draw_detail::prefetch_tile(frame, tx0, tx1, ty0, ty1);
    const std::size_t end = bins.first[t + 1];
    for (std::size_t k = bins.first[t]; k < end; ++k) {
#if defined(__GNUC__)
      // The tile's stamps are scattered through the array: ask for later ones early.
      if (k + 4 < end) __builtin_prefetch(&stamps[bins.items[k + 4]]);
#endif
      draw_stamp_in_tile(stamps[bins.items[k]], tx0, tx1, ty0, ty1, frame);
    }
  });
}

}  // namespace livecanvas

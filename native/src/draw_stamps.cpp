#include "livecanvas/draw_stamps.h"

#include "huge_page_array.h"
#include "parallel_tiles.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#endif
// AVX2 and AVX-512 paths, chosen at run time, where the compiler can build them (GCC, Clang
// on x86-64).
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define LIVECANVAS_STAMPS_AVX2 1
#include <immintrin.h>
#endif

// Every path below must give the same bits: no fused multiply-adds.
#include "no_fused_multiply_add.h"

namespace livecanvas {

namespace {

constexpr double kSub = 256.0;  // centres are snapped to 1/kSub px

// The part of each mip octave (in log2 σ) over which two levels are blended (see make_stamp).
constexpr double kBlendBand = 0.125;

// Four floats (a pixel's RGBA, or a texel coordinate pair for two mip levels), in one SSE
// register where there is one (every x86-64 CPU), else in an array (other CPUs; the
// compiler vectorises what it can). Both spell out the same IEEE single-precision
// operations in the same order, and so give the same bits.
#if defined(__SSE2__) || defined(_M_X64)
struct V4 {
  __m128 v;
};
inline V4 load(const float* p) { return {_mm_loadu_ps(p)}; }
inline void store(float* p, V4 a) { _mm_storeu_ps(p, a.v); }
inline V4 splat(float x) { return {_mm_set1_ps(x)}; }
inline V4 operator+(V4 a, V4 b) { return {_mm_add_ps(a.v, b.v)}; }
inline V4 operator-(V4 a, V4 b) { return {_mm_sub_ps(a.v, b.v)}; }
inline V4 operator*(V4 a, V4 b) { return {_mm_mul_ps(a.v, b.v)}; }
// max(a, b) and min(a, b) give b when a is NaN (as the SSE instructions do).
inline V4 vmax(V4 a, V4 b) { return {_mm_max_ps(a.v, b.v)}; }
inline V4 vmin(V4 a, V4 b) { return {_mm_min_ps(a.v, b.v)}; }
template <int L>
inline V4 lane(V4 a) {
  return {_mm_shuffle_ps(a.v, a.v, _MM_SHUFFLE(L, L, L, L))};
}
// a (>= 0) split into its integer parts (truncated) and fractions.
inline V4 split_floor(V4 a, int whole[4]) {
  const __m128i i = _mm_cvttps_epi32(a.v);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(whole), i);
  return {_mm_sub_ps(a.v, _mm_cvtepi32_ps(i))};
}
#else
struct V4 {
  float f[4];
};
inline V4 load(const float* p) { return {{p[0], p[1], p[2], p[3]}}; }
inline void store(float* p, V4 a) {
  for (int c = 0; c < 4; ++c) p[c] = a.f[c];
}
inline V4 splat(float x) { return {{x, x, x, x}}; }
#define LIVECANVAS_STAMPS_OP(op) \
  inline V4 operator op(V4 a, V4 b) { return {{a.f[0] op b.f[0], a.f[1] op b.f[1], a.f[2] op b.f[2], a.f[3] op b.f[3]}}; }
LIVECANVAS_STAMPS_OP(+)
LIVECANVAS_STAMPS_OP(-)
LIVECANVAS_STAMPS_OP(*)
#undef LIVECANVAS_STAMPS_OP
inline V4 vmax(V4 a, V4 b) {
  for (int c = 0; c < 4; ++c) a.f[c] = a.f[c] > b.f[c] ? a.f[c] : b.f[c];
  return a;
}
inline V4 vmin(V4 a, V4 b) {
  for (int c = 0; c < 4; ++c) a.f[c] = a.f[c] < b.f[c] ? a.f[c] : b.f[c];
  return a;
}
template <int L>
inline V4 lane(V4 a) {
  return splat(a.f[L]);
}
inline V4 split_floor(V4 a, int whole[4]) {
  for (int c = 0; c < 4; ++c) {
    whole[c] = static_cast<int>(a.f[c]);
    a.f[c] -= static_cast<float>(whole[c]);
  }
  return a;
}
#endif

// One of the inside test's two conditions, lo <= a·dx + b·dy < hi, solved for the offsets
// k = i − ci of a row's pixel centres (dx = k + offx): k0_lo + q·dy <= k < k0_hi + q·dy for
// a > 0, k0_lo + q·dy < k <= k0_hi + q·dy for a < 0 (dividing by a flips the sides).
struct SpanEdge {
  double k0_lo, k0_hi, q;
};

// The condition's edge for a != 0 (a == 0 is a condition on rows, see row_range).
SpanEdge span_edge(double a, double b, double lo, double hi, double offx, bool& negative) {
  SpanEdge e;
  negative = a < 0.0;
  // With a, lo, hi the unnormalised s·D, ±D/2 (see draw_stamps), a stamp of round size
  // gets exact bounds here: a 40 px square's edges are at exactly ±20.
  e.k0_lo = (negative ? hi : lo) / a - offx;
  e.k0_hi = (negative ? lo : hi) / a - offx;
  e.q = -b / a;
  return e;
}

// A condition met by every pixel (its rows are limited by row_range instead).
SpanEdge always() { return SpanEdge{-1e300, 1e300, 0.0}; }

// Narrows rows [y0, y1] (offsets kj = j − cj, dy = kj + offy) to those with lo <= b·dy < hi.
void row_range(double b, double lo, double hi, double offy, int& y0, int& y1) {
  // b != 0 here (the stamp's area is not 0); clamped so that the conversions cannot overflow.
  const double a = std::clamp((b > 0.0 ? lo : hi) / b - offy, y0 - 1.0, y1 + 1.0);
  const double z = std::clamp((b > 0.0 ? hi : lo) / b - offy, y0 - 1.0, y1 + 1.0);
  y0 = std::max(y0, b > 0.0 ? static_cast<int>(std::ceil(a)) : static_cast<int>(std::floor(a)) + 1);
  y1 = std::min(y1, b > 0.0 ? static_cast<int>(std::ceil(z)) - 1 : static_cast<int>(std::floor(z)));
}

// A visible stamp in its own pixel frame: the centre is pixel (ci, cj) plus (fx, fy) in
// [0, 1)², both exact, so anything computed from (i − ci) and the fraction is the same for
// the stamp moved by whole pixels. Three cache lines, starting on a line of its own: a tile
// reads its stamps from all over the array.
struct alignas(64) Stamp {
  // Texel coordinates of the pixel centre at offset (dx, dy) from the centre, in texels from
  // the centre of texel 0, for the two mip levels: (X, Y, X', Y') = A·dx + (B·dy + C),
  // clamped to [0, M] (the edge texels).
  alignas(16) float A[4], B[4], C[4], M[4];
  alignas(16) float color[4];
  const float* texels[2];  // the two levels, padded; the second is sampled only when blend > 0
  int w[2];
  float blend;        // weight of the second level, in [0, 1)
  bool grey;          // texels are MipTexture::padded_grey's, for stamp_avx2_grey
  bool grey_texels;   // every texel's r, g, b and a are the same bits (its texture has grey planes)
  bool s_negative, t_negative;  // the edges' a < 0 (see SpanEdge)
  int ci, cj;
  // ½ − fx, ½ − fy: pixel centre i is at dx = (i − ci) + offx. Multiples of 1/256 in
  // (−½, ½]: exact in float, and so in every double computed from them as before.
  float offx, offy;
  SpanEdge s, t;      // the inside test, −½ <= s < ½ and −½ <= t < ½
  int x0, x1, y0, y1; // pixels its bounding box touches, clipped to the frame
};
static_assert(sizeof(Stamp) == 192, "a stamp is three cache lines");
// A stamp's pixel box (as in Stamp), for binning.
struct StampBox {
  int x0, x1, y0, y1;
};
// Read in tiles in no particular order: prefetched whole (see draw_stamps).
constexpr std::size_t kStampLines = (sizeof(Stamp) + 63) / 64;
constexpr std::size_t kAhead = 4;  // stamps

// Splits a centre coordinate, snapped to 1/kSub px, into whole pixel and fraction.
void split(double c, int& whole, double& frac) {
  const auto k = static_cast<std::int64_t>(std::nearbyint(c * kSub));
  const std::int64_t sub = static_cast<std::int64_t>(kSub);
  const std::int64_t w = k >= 0 ? k / sub : -((-k + sub - 1) / sub);  // floor division
  whole = static_cast<int>(w);
  frac = static_cast<double>(k - w * sub) / kSub;
}

// ⌊x⌋ and ⌈x⌉ for |x| < 2^31, without a library call (x86-64 has no rounding instruction
// before SSE4.1).
inline int floor_int(double x) {
  const int i = static_cast<int>(x);
  return i - (static_cast<double>(i) > x);
}
inline int ceil_int(double x) {
  const int i = static_cast<int>(x);
  return i + (static_cast<double>(i) < x);
}

// Narrows [kmin, kmax] to the pixel centres of the row at dy that meet condition e (empty
// when kmin > kmax after). A function of dy and the stamp alone, like everything per pixel.
inline void clip_span(const SpanEdge& e, bool negative, double dy, int& kmin, int& kmax) {
  // Clamped to the box first, so that the conversions to int cannot overflow.
  const double lo_box = static_cast<double>(kmin) - 1.0, hi_box = static_cast<double>(kmax) + 1.0;
  const double lo = e.k0_lo + e.q * dy, hi = e.k0_hi + e.q * dy;
  if (std::isnan(lo) || std::isnan(hi)) {  // an edge so nearly flat that inf·0 came out (fuzz_draw_calls)
    kmin = 1, kmax = 0;
    return;
  }
  const double klo = std::clamp(lo, lo_box, hi_box);
  const double khi = std::clamp(hi, lo_box, hi_box);
  kmin = std::max(kmin, negative ? floor_int(klo) + 1 : ceil_int(klo));
  kmax = std::min(kmax, negative ? floor_int(khi) : ceil_int(khi) - 1);
}

// Bilinear sample at texel (x, y) + (fx, fy) of a w by h level, padded (MipTexture::padded:
// the edge texels repeated, so that reading x + 1 and y + 1 clamps to the edge); x, y are the
// clamped coordinates' integer parts, so x < w and y < h.
inline V4 bilinear(const float* padded, int w, int x, int y, V4 fx, V4 fy) {
  const std::size_t row = static_cast<std::size_t>(w) + 1;
  const float* p = padded + (static_cast<std::size_t>(y) * row + static_cast<std::size_t>(x)) * 4;
  const std::ptrdiff_t up = static_cast<std::ptrdiff_t>(row) * 4;
  const V4 p00 = load(p), p10 = load(p + 4), p01 = load(p + up), p11 = load(p + up + 4);
  const V4 bottom = p00 + (p10 - p00) * fx, top = p01 + (p11 - p01) * fx;
  return bottom + (top - bottom) * fy;
}

// The stamp's constants for span_pixel, loaded once per stamp and tile.
struct Consts {
  V4 A, B, C, M, color, blend, zero, one;
  explicit Consts(const Stamp& d)
      : A(load(d.A)), B(load(d.B)), C(load(d.C)), M(load(d.M)), color(load(d.color)), blend(splat(d.blend)),
        zero(splat(0.0f)), one(splat(1.0f)) {}
};

// Composites the pixel at px, at offset dx (all four lanes) from stamp d's centre in a row
// whose B·dy + C is `row`. Two: whether the second mip level is blended in. The value
// depends on (dx, dy) and the stamp alone.
template <bool Two>
inline void span_pixel(const Stamp& d, const Consts& c, V4 dx, V4 row, float* px) {
  int whole[4];
  const V4 frac = split_floor(vmin(vmax(c.A * dx + row, c.zero), c.M), whole);  // NaN → 0, never wild
  V4 texel = bilinear(d.texels[0], d.w[0], whole[0], whole[1], lane<0>(frac), lane<1>(frac));
  if (Two) {
    const V4 other = bilinear(d.texels[1], d.w[1], whole[2], whole[3], lane<2>(frac), lane<3>(frac));
    texel = texel + (other - texel) * c.blend;
  }
  const V4 src = texel * c.color;
  // draw_detail::over at coverage 1, four channels at once: out = src + out·(1 − src.a).
  // Every pixel of the span, a transparent texel's too: out·1 + 0 is out again, the same
  // number (a −0 comes out +0). The SIMD loops do as this one does, and testing each pixel
  // for it costs them more than the writes it spares (docs/benchmarks.md).
  store(px, src + load(px) * (c.one - lane<3>(src)));
}

// Row j's pixels inside stamp d, limited to columns [x0, x1], as offsets k = i − ci in
// [kmin, kmax]; false if none. A function of j − cj and the stamp alone (beside the limits).
inline bool row_span(const Stamp& d, int j, int x0, int x1, int& kmin, int& kmax) {
  const double dy = static_cast<double>(j - d.cj) + d.offy;
  kmin = x0 - d.ci, kmax = x1 - d.ci;
  clip_span(d.s, d.s_negative, dy, kmin, kmax);
  clip_span(d.t, d.t_negative, dy, kmin, kmax);
  return kmin <= kmax;
}

inline float* pixel_at(const Frame& frame, int i, int j) {
  return frame.rgba + (static_cast<std::size_t>(j) * static_cast<std::size_t>(frame.width) + static_cast<std::size_t>(i)) * 4;
}

// Composites stamp d's pixels in [x0, x1] × [y0, y1] (within its box and one tile), one
// pixel at a time. dx = k + offx and dy are exact in float (multiples of 1/256 below 2^13),
// so stepping dx by 1 gives the same values as computing each afresh.
template <bool Two>
void stamp_portable(const Stamp& d, int x0, int x1, int y0, int y1, const Frame& frame) {
  const Consts c(d);
  const float offx = d.offx, offy = d.offy;
  for (int j = y0; j <= y1; ++j) {
    int kmin, kmax;
    if (!row_span(d, j, x0, x1, kmin, kmax)) continue;
    const V4 row = c.B * splat(static_cast<float>(j - d.cj) + offy) + c.C;
    float* px = pixel_at(frame, d.ci + kmin, j);
    V4 dx = splat(static_cast<float>(kmin) + offx);
    for (int k = kmin; k <= kmax; ++k, px += 4, dx = dx + c.one) span_pixel<Two>(d, c, dx, row, px);
  }
}

#if defined(LIVECANVAS_STAMPS_AVX2)
// stamp_portable two pixels at a time in 256-bit registers (pixel k in the low half, k+1 in
// the high half), for CPUs with AVX2 (chosen at run time). The same IEEE operations in the
// same order (no FMA), so every pixel gets exactly the bits stamp_portable would give it,
// and the result depends neither on which path ran nor on how a row pairs its pixels.
#define LIVECANVAS_AVX2_INLINE __attribute__((target("avx2"), always_inline)) inline

// bilinear for two pixels of a padded level: texel offsets a, b (in floats), `up` floats to
// the next row. Texels x and x + 1 are adjacent: each row's pair is one load.
LIVECANVAS_AVX2_INLINE __m256 bilinear2(const float* t, int a, int b, int up, __m256 fx, __m256 fy) {
  const __m256 lo_a = _mm256_loadu_ps(t + a), lo_b = _mm256_loadu_ps(t + b);
  const __m256 hi_a = _mm256_loadu_ps(t + a + up), hi_b = _mm256_loadu_ps(t + b + up);
  const __m256 p00 = _mm256_permute2f128_ps(lo_a, lo_b, 0x20), p10 = _mm256_permute2f128_ps(lo_a, lo_b, 0x31);
  const __m256 p01 = _mm256_permute2f128_ps(hi_a, hi_b, 0x20), p11 = _mm256_permute2f128_ps(hi_a, hi_b, 0x31);
  const __m256 bottom = _mm256_add_ps(p00, _mm256_mul_ps(_mm256_sub_ps(p10, p00), fx));
  const __m256 top = _mm256_add_ps(p01, _mm256_mul_ps(_mm256_sub_ps(p11, p01), fx));
  return _mm256_add_ps(bottom, _mm256_mul_ps(_mm256_sub_ps(top, bottom), fy));
}

// The stamp's constants for pixels2, in 256-bit registers (each 128-bit half holds one
// pixel's, as in Consts).
struct Consts256 {
  __m256 A, M, B, C, color, zero, one, blend;
  __m256i stride;
  int up0, up1;
  const float* t0;
  const float* t1;
};

// Two pixels of one row at offsets dx (the low half pixel k, the high half k + 1), composited
// at px where `keep` (all bits of a half) says; the others are written back unchanged (this
// tile's pixels are this thread's). Plain loads, stores and a blend rather than masked ones
// (microcoded on AMD). Alone: only pixel k is touched (k + 1 may be another tile's), in 128
// bits.
template <bool Two, bool Alone>
LIVECANVAS_AVX2_INLINE void pixels2(const Consts256& c, __m256 dx, __m256 row, float* px, __m256 keep) {
  const __m256 xy = _mm256_min_ps(_mm256_max_ps(_mm256_add_ps(_mm256_mul_ps(c.A, dx), row), c.zero), c.M);
  const __m256i whole = _mm256_cvttps_epi32(xy);
  const __m256 frac = _mm256_sub_ps(xy, _mm256_cvtepi32_ps(whole));
  // Offsets (x + y·(w + 1))·4 in floats per level.
  const __m256i at = _mm256_slli_epi32(_mm256_hadd_epi32(_mm256_mullo_epi32(whole, c.stride), _mm256_setzero_si256()), 2);
  alignas(32) int o[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(o), at);
  // o = (level 0, level 1, 0, 0) for pixel k, then for k + 1.
  __m256 texel = bilinear2(c.t0, o[0], o[4], c.up0, _mm256_permute_ps(frac, 0x00), _mm256_permute_ps(frac, 0x55));
  if (Two) {
    const __m256 other = bilinear2(c.t1, o[1], o[5], c.up1, _mm256_permute_ps(frac, 0xAA), _mm256_permute_ps(frac, 0xFF));
    texel = _mm256_add_ps(texel, _mm256_mul_ps(_mm256_sub_ps(other, texel), c.blend));
  }
  const __m256 src = _mm256_mul_ps(texel, c.color);
  if (Alone) {
    const __m128 s = _mm256_castps256_ps128(src), dst = _mm_loadu_ps(px);
    const __m128 a = _mm_shuffle_ps(s, s, _MM_SHUFFLE(3, 3, 3, 3));
    const __m128 out = _mm_add_ps(s, _mm_mul_ps(dst, _mm_sub_ps(_mm256_castps256_ps128(c.one), a)));
    _mm_storeu_ps(px, _mm_blendv_ps(dst, out, _mm256_castps256_ps128(keep)));
  } else {
    const __m256 dst = _mm256_loadu_ps(px);
    const __m256 out = _mm256_add_ps(src, _mm256_mul_ps(dst, _mm256_sub_ps(c.one, _mm256_permute_ps(src, 0xFF))));
    _mm256_storeu_ps(px, _mm256_blendv_ps(dst, out, keep));
  }
}

// The halves of a pair at offsets dx whose pixel lies in [lo, hi] (dx values of a row's first
// and last pixel: exact, as dx is).
LIVECANVAS_AVX2_INLINE __m256 in_span2(__m256 dx, __m256 lo, __m256 hi) {
  return _mm256_and_ps(_mm256_cmp_ps(dx, lo, _CMP_GE_OQ), _mm256_cmp_ps(dx, hi, _CMP_LE_OQ));
}

// row_span for rows j and j + 1 at once, the four edge conditions (s and t on each row) in
// the four lanes of one register: the same double operations on each as clip_span does, so
// the same spans. A span's bounds do not depend on clamping to the box a first edge left
// rather than to the whole one (clamped bounds only differ where the span is empty), so all
// four are clamped to the same box.
struct RowPairSpans {
  __m256d k0_lo, k0_hi, q, negative;  // lanes: (s, t, s, t), negative all bits where the edge's is
  __m256d box_lo, box_hi;             // kmin − 1, kmax + 1 of the columns [x0, x1]
  __m128i kmin, kmax;                 // x0 − ci, x1 − ci
  double offy;
  int cj;
};

LIVECANVAS_AVX2_INLINE RowPairSpans row_pair_spans(const Stamp& d, int x0, int x1) {
  RowPairSpans r;
  r.k0_lo = _mm256_setr_pd(d.s.k0_lo, d.t.k0_lo, d.s.k0_lo, d.t.k0_lo);
  r.k0_hi = _mm256_setr_pd(d.s.k0_hi, d.t.k0_hi, d.s.k0_hi, d.t.k0_hi);
  r.q = _mm256_setr_pd(d.s.q, d.t.q, d.s.q, d.t.q);
  const double ns = d.s_negative ? -1.0 : 0.0, nt = d.t_negative ? -1.0 : 0.0;
  r.negative = _mm256_cmp_pd(_mm256_setr_pd(ns, nt, ns, nt), _mm256_setzero_pd(), _CMP_NEQ_OQ);
  const int kmin = x0 - d.ci, kmax = x1 - d.ci;
  r.box_lo = _mm256_set1_pd(static_cast<double>(kmin) - 1.0);
  r.box_hi = _mm256_set1_pd(static_cast<double>(kmax) + 1.0);
  r.kmin = _mm_set1_epi32(kmin);
  r.kmax = _mm_set1_epi32(kmax);
  r.offy = d.offy;
  r.cj = d.cj;
  return r;
}

// Rows j and j + 1's spans (k offsets); bit 0: row j's is not empty, bit 1: row j + 1's.
LIVECANVAS_AVX2_INLINE unsigned two_row_spans(const RowPairSpans& r, int j, int& kmin0, int& kmax0, int& kmin1, int& kmax1) {
  const double dy0 = static_cast<double>(j - r.cj) + r.offy, dy1 = static_cast<double>(j + 1 - r.cj) + r.offy;
  const __m256d dy = _mm256_setr_pd(dy0, dy0, dy1, dy1);
  const __m256d qdy = _mm256_mul_pd(r.q, dy);
  const __m256d lo = _mm256_add_pd(r.k0_lo, qdy), hi = _mm256_add_pd(r.k0_hi, qdy);
  // An edge so nearly flat that inf·0 came out empties its row (as in clip_span).
  const int nan = _mm256_movemask_pd(_mm256_cmp_pd(lo, hi, _CMP_UNORD_Q));
  const __m256d klo = _mm256_min_pd(_mm256_max_pd(lo, r.box_lo), r.box_hi);
  const __m256d khi = _mm256_min_pd(_mm256_max_pd(hi, r.box_lo), r.box_hi);
  const __m256d one = _mm256_set1_pd(1.0);
  // ⌈klo⌉ where the edge's a > 0, ⌊klo⌋ + 1 where a < 0; ⌈khi⌉ − 1, or ⌊khi⌋.
  const __m256d first = _mm256_blendv_pd(_mm256_round_pd(klo, _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC),
                                         _mm256_add_pd(_mm256_round_pd(klo, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC), one), r.negative);
  const __m256d last = _mm256_blendv_pd(_mm256_sub_pd(_mm256_round_pd(khi, _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC), one),
                                        _mm256_round_pd(khi, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC), r.negative);
  // Lanes (s, t) of each row: the larger first, the smaller last, within the box.
  __m128i lo4 = _mm256_cvtpd_epi32(first), hi4 = _mm256_cvtpd_epi32(last);
  lo4 = _mm_max_epi32(_mm_max_epi32(lo4, _mm_shuffle_epi32(lo4, _MM_SHUFFLE(2, 3, 0, 1))), r.kmin);
  hi4 = _mm_min_epi32(_mm_min_epi32(hi4, _mm_shuffle_epi32(hi4, _MM_SHUFFLE(2, 3, 0, 1))), r.kmax);
  kmin0 = _mm_cvtsi128_si32(lo4), kmax0 = _mm_cvtsi128_si32(hi4);
  kmin1 = _mm_extract_epi32(lo4, 2), kmax1 = _mm_extract_epi32(hi4, 2);
  return static_cast<unsigned>(kmin0 <= kmax0 && (nan & 3) == 0) | static_cast<unsigned>(kmin1 <= kmax1 && (nan & 12) == 0) << 1;
}

// A stamp's rows in pairs, each pair's spans (two_row_spans) found a pass ahead: taking rows
// j and j + 1 starts on j + 2 and j + 3, before the pair just taken draws. The end of a row's
// pixels is a branch the CPU cannot predict, and what it fetched after that branch is thrown
// away, so spans found after the pixels would start their long chain late every time.
struct RowPairs {
  RowPairSpans spans;
  int next[4];
  unsigned next_inside;
  LIVECANVAS_AVX2_INLINE RowPairs(const Stamp& d, int x0, int x1, int y0) : spans(row_pair_spans(d, x0, x1)) {
    next_inside = two_row_spans(spans, y0, next[0], next[1], next[2], next[3]);
  }
  // Rows j and j + 1's spans, as two_row_spans gives them; j steps by 2 from y0.
  LIVECANVAS_AVX2_INLINE unsigned take(int j, int& kmin0, int& kmax0, int& kmin1, int& kmax1) {
    kmin0 = next[0], kmax0 = next[1], kmin1 = next[2], kmax1 = next[3];
    const unsigned inside = next_inside;
    next_inside = two_row_spans(spans, j + 2, next[0], next[1], next[2], next[3]);
    return inside;
  }
};

// Two rows per pass, over the union of their spans, each kept to its own (as in
// stamp_avx512): the rows' chains of dependent steps overlap. The union lies inside
// [x0, x1] and both rows inside [y0, y1], so every pixel written is this tile's.
template <bool Two>
__attribute__((target("avx2"))) void stamp_avx2(const Stamp& d, int x0, int x1, int y0, int y1, const Frame& frame) {
  Consts256 c;
  c.A = _mm256_broadcast_ps(reinterpret_cast<const __m128*>(d.A));
  c.M = _mm256_broadcast_ps(reinterpret_cast<const __m128*>(d.M));
  c.B = _mm256_broadcast_ps(reinterpret_cast<const __m128*>(d.B));
  c.C = _mm256_broadcast_ps(reinterpret_cast<const __m128*>(d.C));
  c.color = _mm256_broadcast_ps(reinterpret_cast<const __m128*>(d.color));
  c.zero = _mm256_setzero_ps(), c.one = _mm256_set1_ps(1.0f);
  c.blend = _mm256_set1_ps(d.blend);
  // Per half, like (x, y, x', y') of the two levels: the padded levels' row strides.
  c.stride = _mm256_setr_epi32(1, d.w[0] + 1, 1, d.w[1] + 1, 1, d.w[0] + 1, 1, d.w[1] + 1);
  c.up0 = 4 * (d.w[0] + 1), c.up1 = 4 * (d.w[1] + 1);
  c.t0 = d.texels[0];
  c.t1 = d.texels[1];
  const __m256 two = _mm256_set1_ps(2.0f);
  const __m256 halves = _mm256_setr_ps(0, 0, 0, 0, 1, 1, 1, 1);
  const float offx = d.offx, offy = d.offy;
  RowPairs rows(d, x0, x1, y0);
  for (int j = y0; j <= y1; j += 2) {
    int kmin0, kmax0, kmin1, kmax1;
    const unsigned inside = rows.take(j, kmin0, kmax0, kmin1, kmax1);
    const bool first = inside & 1u, second = j + 1 <= y1 && (inside & 2u);
    if (!first && !second) continue;
    if (!first) kmin0 = kmin1, kmax0 = kmin1 - 1;  // empty, inside the other's range
    if (!second) kmin1 = kmin0, kmax1 = kmin0 - 1;
    const int kmin = std::min(kmin0, kmin1), kmax = std::max(kmax0, kmax1);
    const __m256 row0 = _mm256_add_ps(_mm256_mul_ps(c.B, _mm256_set1_ps(static_cast<float>(j - d.cj) + offy)), c.C);
    const __m256 row1 = _mm256_add_ps(_mm256_mul_ps(c.B, _mm256_set1_ps(static_cast<float>(j + 1 - d.cj) + offy)), c.C);
    // dx of pixel k, exact. (No lambdas in these loops: Clang does not build them for AVX2.)
    const __m256 lo0 = _mm256_set1_ps(static_cast<float>(kmin0) + offx), hi0 = _mm256_set1_ps(static_cast<float>(kmax0) + offx);
    const __m256 lo1 = _mm256_set1_ps(static_cast<float>(kmin1) + offx), hi1 = _mm256_set1_ps(static_cast<float>(kmax1) + offx);
    float* px0 = pixel_at(frame, d.ci + kmin, j);
    // The second row's pointer is not made when that row is past y1 (it may be past the frame).
    float* px1 = second ? pixel_at(frame, d.ci + kmin, j + 1) : px0;
    __m256 dx = _mm256_add_ps(_mm256_set1_ps(static_cast<float>(kmin) + offx), halves);
    int k = kmin;
    for (; k < kmax; k += 2, px0 += 8, px1 += 8, dx = _mm256_add_ps(dx, two)) {
      pixels2<Two, false>(c, dx, row0, px0, in_span2(dx, lo0, hi0));
      if (second) pixels2<Two, false>(c, dx, row1, px1, in_span2(dx, lo1, hi1));
    }
    if (k == kmax) {  // an odd union's last pixel
      pixels2<Two, true>(c, dx, row0, px0, in_span2(dx, lo0, hi0));
      if (second) pixels2<Two, true>(c, dx, row1, px1, in_span2(dx, lo1, hi1));
    }
  }
}

// stamp_avx2 for a grey texture (MipTexture::padded_grey: d.texels point to one float per
// texel): eight pixels at a time for the texel lookups, one channel instead of four, then
// two at a time for the compositing. Every channel of an RGBA texel would go through the
// same operations as this one value, so the bits are those of stamp_portable on the RGBA
// levels.
struct ConstsGrey {
  __m256 A[4], C[4], M[4];  // per coordinate (x, y, x', y'), as Stamp's lanes
  __m256 zero, one, blend, color, a;  // a: the colour's alpha
  int stride0, stride1;  // the padded levels' row lengths, w + 1
  const float* t0;
  const float* t1;
};

// Eight lanes' texel coordinate (lane: pixel k + lane) for coordinate q of the row whose
// B·dy + C is `row`: clamped, split into whole and fraction.
LIVECANVAS_AVX2_INLINE __m256 coordinate8(const ConstsGrey& c, int q, __m256 dx, float row, __m256i& whole) {
  const __m256 v = _mm256_min_ps(_mm256_max_ps(_mm256_add_ps(_mm256_mul_ps(c.A[q], dx), _mm256_set1_ps(row)), c.zero), c.M[q]);
  whole = _mm256_cvttps_epi32(v);
  return _mm256_sub_ps(v, _mm256_cvtepi32_ps(whole));
}

// Four pixels' texel pairs (x, x + 1) at offsets a, b, c, d of t: 64-bit loads (gathers are
// slower), as integers (the pairs are only float-aligned, which _mm_load_sd's double may not be).
LIVECANVAS_AVX2_INLINE __m128 texel_pairs2(const float* t, int a, int b) {
  const __m128i lo = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(t + a));
  const __m128i hi = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(t + b));
  return _mm_castsi128_ps(_mm_unpacklo_epi64(lo, hi));
}
LIVECANVAS_AVX2_INLINE __m256 texel_pairs4(const float* t, int a, int b, int c, int d) {
  return _mm256_insertf128_ps(_mm256_castps128_ps256(texel_pairs2(t, a, b)), texel_pairs2(t, c, d), 1);
}

// Bilinear samples of a padded grey level at texels `at` (lane: pixel) + fractions. Texel x
// and x + 1 of a row are adjacent: one 64-bit load holds both.
LIVECANVAS_AVX2_INLINE __m256 bilinear8(const float* t, __m256i at, int stride, __m256 fx, __m256 fy) {
  alignas(32) int o[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(o), at);
  // Pixels (0, 1, 4, 5) and (2, 3, 6, 7): the shuffles below then give lanes 0 … 7 in order.
  const __m256 ba = texel_pairs4(t, o[0], o[1], o[4], o[5]), bb = texel_pairs4(t, o[2], o[3], o[6], o[7]);
  const __m256 ta = texel_pairs4(t, o[0] + stride, o[1] + stride, o[4] + stride, o[5] + stride);
  const __m256 tb = texel_pairs4(t, o[2] + stride, o[3] + stride, o[6] + stride, o[7] + stride);
  const __m256 p00 = _mm256_shuffle_ps(ba, bb, _MM_SHUFFLE(2, 0, 2, 0)), p10 = _mm256_shuffle_ps(ba, bb, _MM_SHUFFLE(3, 1, 3, 1));
  const __m256 p01 = _mm256_shuffle_ps(ta, tb, _MM_SHUFFLE(2, 0, 2, 0)), p11 = _mm256_shuffle_ps(ta, tb, _MM_SHUFFLE(3, 1, 3, 1));
  const __m256 bottom = _mm256_add_ps(p00, _mm256_mul_ps(_mm256_sub_ps(p10, p00), fx));
  const __m256 top = _mm256_add_ps(p01, _mm256_mul_ps(_mm256_sub_ps(p11, p01), fx));
  return _mm256_add_ps(bottom, _mm256_mul_ps(_mm256_sub_ps(top, bottom), fy));
}

// Pixels k + 2p and k + 2p + 1 (Alone: k + 2p only, in 128 bits) of a group whose texel
// values and 1 − src.a are t and keep (lane: pixel).
template <bool Alone>
LIVECANVAS_AVX2_INLINE void composite_pair(const ConstsGrey& c, __m256i pick, __m256 t, __m256 keep, float* px) {
  const __m256 src = _mm256_mul_ps(_mm256_permutevar8x32_ps(t, pick), c.color);
  const __m256 k = _mm256_permutevar8x32_ps(keep, pick);
  if (Alone) {
    const __m128 dst = _mm_loadu_ps(px);
    _mm_storeu_ps(px, _mm_add_ps(_mm256_castps256_ps128(src), _mm_mul_ps(dst, _mm256_castps256_ps128(k))));
  } else {
    const __m256 dst = _mm256_loadu_ps(px);
    _mm256_storeu_ps(px, _mm256_add_ps(src, _mm256_mul_ps(dst, k)));
  }
}

// Row j's pixels k in [kmin, kmax] of stamp_avx2_grey: eight at a time for the texel
// lookups, then composited in pairs. pick[p]: lanes of pixels 2p and 2p + 1; lanes: 0 … 7.
template <bool Two>
LIVECANVAS_AVX2_INLINE void grey_row(const ConstsGrey& c, const Stamp& d, const __m256i* pick, __m256 lanes, int j, int kmin,
                                     int kmax, const Frame& frame) {
  const __m256 eight = _mm256_set1_ps(8.0f);
  const float offx = d.offx, offy = d.offy;
  // B·dy + C per coordinate, in the same float operations as the RGBA loops' lanes.
  const float dyf = static_cast<float>(j - d.cj) + offy;
  float row[4];
  for (int q = 0; q < 4; ++q) row[q] = d.B[q] * dyf + d.C[q];
  float* px = pixel_at(frame, d.ci + kmin, j);
  __m256 dx = _mm256_add_ps(_mm256_set1_ps(static_cast<float>(kmin) + offx), lanes);  // exact
  for (int k = kmin; k <= kmax; k += 8, px += 32, dx = _mm256_add_ps(dx, eight)) {
    __m256i wx, wy;
    const __m256 fx = coordinate8(c, 0, dx, row[0], wx), fy = coordinate8(c, 1, dx, row[1], wy);
    __m256 t = bilinear8(c.t0, _mm256_add_epi32(wx, _mm256_mullo_epi32(wy, _mm256_set1_epi32(c.stride0))), c.stride0, fx, fy);
    if (Two) {
      const __m256 gx = coordinate8(c, 2, dx, row[2], wx), gy = coordinate8(c, 3, dx, row[3], wy);
      const __m256 other = bilinear8(c.t1, _mm256_add_epi32(wx, _mm256_mullo_epi32(wy, _mm256_set1_epi32(c.stride1))), c.stride1, gx, gy);
      t = _mm256_add_ps(t, _mm256_mul_ps(_mm256_sub_ps(other, t), c.blend));
    }
    // src = t·colour; its alpha t·a.
    const __m256 keep = _mm256_sub_ps(c.one, _mm256_mul_ps(t, c.a));
    // The group's pixels in the row: pairs, then an odd last one alone (the pixel after
    // the span may be another tile's).
    const int n = std::min(8, kmax - k + 1);
    int p = 0;
    for (; 2 * p + 1 < n; ++p) composite_pair<false>(c, pick[p], t, keep, px + 8 * p);
    if (2 * p < n) composite_pair<true>(c, pick[p], t, keep, px + 8 * p);
  }
}

template <bool Two>
__attribute__((target("avx2"))) void stamp_avx2_grey(const Stamp& d, int x0, int x1, int y0, int y1, const Frame& frame) {
  ConstsGrey c;
  for (int q = 0; q < 4; ++q) c.A[q] = _mm256_set1_ps(d.A[q]), c.C[q] = _mm256_set1_ps(d.C[q]), c.M[q] = _mm256_set1_ps(d.M[q]);
  c.zero = _mm256_setzero_ps(), c.one = _mm256_set1_ps(1.0f), c.blend = _mm256_set1_ps(d.blend);
  c.color = _mm256_broadcast_ps(reinterpret_cast<const __m128*>(d.color));
  c.a = _mm256_set1_ps(d.color[3]);
  c.stride0 = d.w[0] + 1, c.stride1 = d.w[1] + 1;
  c.t0 = d.texels[0];
  c.t1 = d.texels[1];
  const __m256i pick[4] = {_mm256_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1), _mm256_setr_epi32(2, 2, 2, 2, 3, 3, 3, 3),
                           _mm256_setr_epi32(4, 4, 4, 4, 5, 5, 5, 5), _mm256_setr_epi32(6, 6, 6, 6, 7, 7, 7, 7)};
  const __m256 lanes = _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7);
  // Rows in pairs for their spans, drawn one after the other.
  RowPairs rows(d, x0, x1, y0);
  for (int j = y0; j <= y1; j += 2) {
    int kmin0, kmax0, kmin1, kmax1;
    const unsigned inside = rows.take(j, kmin0, kmax0, kmin1, kmax1);
    if (inside & 1u) grey_row<Two>(c, d, pick, lanes, j, kmin0, kmax0, frame);
    if (j + 1 <= y1 && (inside & 2u)) grey_row<Two>(c, d, pick, lanes, j + 1, kmin1, kmax1, frame);
  }
}

bool have_avx2() {
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes;
}

// GCC 12's AVX-512 intrinsics fill "don't care" operands with a self-initialised value,
// which its -Wmaybe-uninitialized mistakes for a bug once they are inlined here.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

// stamp_avx2 four pixels at a time in 512-bit registers (pixel k + q in 128-bit lane q), for
// CPUs with AVX-512F. Again the same operations in the same order: the same bits.
#define LIVECANVAS_AVX512_INLINE __attribute__((target("avx512f"), always_inline)) inline

// Two texels at a and two at b (each pair adjacent in a row), as the low and high halves.
LIVECANVAS_AVX512_INLINE __m512 texel_pairs(const float* a, const float* b) {
  return _mm512_castpd_ps(_mm512_insertf64x4(_mm512_castps_pd(_mm512_castps256_ps512(_mm256_loadu_ps(a))),
                                             _mm256_castps_pd(_mm256_loadu_ps(b)), 1));
}

// bilinear for four pixels of one padded level (MipTexture::padded): o[q] is pixel q's texel
// offset in floats, up the step to the next row. Texel x and x + 1 of a row are adjacent, so
// each row's pair is one 256-bit load; the edge copies make clamping unnecessary.
LIVECANVAS_AVX512_INLINE __m512 bilinear4(const float* t, int o0, int o1, int o2, int o3, int up, __m512 fx, __m512 fy) {
  const float* p0 = t + o0;
  const float* p1 = t + o1;
  const float* p2 = t + o2;
  const float* p3 = t + o3;
  // (p00, p10) of pixels 0 and 1, and of 2 and 3, for the row and the one above.
  const __m512 lo01 = texel_pairs(p0, p1), lo23 = texel_pairs(p2, p3);
  const __m512 hi01 = texel_pairs(p0 + up, p1 + up), hi23 = texel_pairs(p2 + up, p3 + up);
  const __m512 p00 = _mm512_shuffle_f32x4(lo01, lo23, _MM_SHUFFLE(2, 0, 2, 0));
  const __m512 p10 = _mm512_shuffle_f32x4(lo01, lo23, _MM_SHUFFLE(3, 1, 3, 1));
  const __m512 p01 = _mm512_shuffle_f32x4(hi01, hi23, _MM_SHUFFLE(2, 0, 2, 0));
  const __m512 p11 = _mm512_shuffle_f32x4(hi01, hi23, _MM_SHUFFLE(3, 1, 3, 1));
  const __m512 bottom = _mm512_add_ps(p00, _mm512_mul_ps(_mm512_sub_ps(p10, p00), fx));
  const __m512 top = _mm512_add_ps(p01, _mm512_mul_ps(_mm512_sub_ps(p11, p01), fx));
  return _mm512_add_ps(bottom, _mm512_mul_ps(_mm512_sub_ps(top, bottom), fy));
}

// The lanes of pixels whose dx lies in [lo, hi] (as in_span2, as a mask).
LIVECANVAS_AVX512_INLINE __mmask16 in_span4(__m512 dx, __m512 lo, __m512 hi) {
  return _mm512_mask_cmp_ps_mask(_mm512_cmp_ps_mask(dx, lo, _CMP_GE_OQ), dx, hi, _CMP_LE_OQ);
}

// The stamp's constants for pixels4, in 512-bit registers.
struct Consts512 {
  __m512 A, M, B, C, color, alpha, zero, one, blend;
  __m512i stride;
  int up0, up1;
  const float* t0;
  const float* t1;
};

// Four pixels of one row at offsets dx (lane q: pixel k + q), composited at px where
// in_span (all four bits of a pixel's lanes) says, the others untouched. Grey: the texels'
// four channels are the same bits (Stamp::grey_texels), and so are the sample's, so src.a in
// every lane is texel · colour.a: a multiply in place of a broadcast, which would wait for
// the shuffle units.
template <bool Two, bool Grey>
LIVECANVAS_AVX512_INLINE void pixels4(const Consts512& c, __m512 dx, __m512 row, float* px, __mmask16 in_span) {
  const __m512 xy = _mm512_min_ps(_mm512_max_ps(_mm512_add_ps(_mm512_mul_ps(c.A, dx), row), c.zero), c.M);
  const __m512i whole = _mm512_cvttps_epi32(xy);
  const __m512 frac = _mm512_sub_ps(xy, _mm512_cvtepi32_ps(whole));
  // Per pixel, in floats: (x·4, y·4·(w + 1), x'·4, y'·4·(w' + 1)), each texel's offset the sum
  // of a pair. Through memory, and summed there: left alone, the compiler turns this store and
  // the loads below into lane extracts, and a shuffle would pair the lanes; both wait for the
  // same shuffle units as the texels' inserts and shuffles, the loop's busiest, where a store,
  // loads and scalar adds take the load units and the integer ones instead.
  alignas(64) int o[16];
  _mm512_store_si512(o, _mm512_mullo_epi32(whole, c.stride));
  __asm__("" : "+m"(o));
  __m512 texel = bilinear4(c.t0, o[0] + o[1], o[4] + o[5], o[8] + o[9], o[12] + o[13], c.up0, _mm512_permute_ps(frac, 0x00),
                           _mm512_permute_ps(frac, 0x55));
  if (Two) {
    const __m512 other = bilinear4(c.t1, o[2] + o[3], o[6] + o[7], o[10] + o[11], o[14] + o[15], c.up1,
                                   _mm512_permute_ps(frac, 0xAA), _mm512_permute_ps(frac, 0xFF));
    texel = _mm512_add_ps(texel, _mm512_mul_ps(_mm512_sub_ps(other, texel), c.blend));
  }
  const __m512 src = _mm512_mul_ps(texel, c.color);
  // Every pixel of the span, as stamp_portable (a transparent texel's too).
  const __m512 dst = _mm512_maskz_loadu_ps(in_span, px);
  const __m512 alpha = Grey ? _mm512_mul_ps(texel, c.alpha) : _mm512_permute_ps(src, 0xFF);
  const __m512 out = _mm512_add_ps(src, _mm512_mul_ps(dst, _mm512_sub_ps(c.one, alpha)));
  _mm512_mask_storeu_ps(px, in_span, out);
}

// Two rows per pass, over the union of their spans, each masked to its own: the rows'
// pixels are independent, so the CPU overlaps their long chains of dependent steps, and a
// stamp's rows end (a branch the CPU cannot predict) half as often. Every pixel's value
// depends on its dx and dy alone, so the pairing changes no bit.
template <bool Two, bool Grey>
__attribute__((target("avx512f"))) void stamp_avx512(const Stamp& d, int x0, int x1, int y0, int y1, const Frame& frame) {
  Consts512 c;
  c.A = _mm512_broadcast_f32x4(_mm_load_ps(d.A));
  c.M = _mm512_broadcast_f32x4(_mm_load_ps(d.M));
  c.B = _mm512_broadcast_f32x4(_mm_load_ps(d.B));
  c.C = _mm512_broadcast_f32x4(_mm_load_ps(d.C));
  c.color = _mm512_broadcast_f32x4(_mm_load_ps(d.color));
  c.alpha = _mm512_set1_ps(d.color[3]);
  c.zero = _mm512_setzero_ps(), c.one = _mm512_set1_ps(1.0f);
  c.blend = _mm512_set1_ps(d.blend);
  // Per lane, like (x, y, x', y'): a texel's and the padded levels' rows' steps, in floats.
  c.stride = _mm512_broadcast_i32x4(_mm_setr_epi32(4, 4 * (d.w[0] + 1), 4, 4 * (d.w[1] + 1)));
  c.up0 = 4 * (d.w[0] + 1), c.up1 = 4 * (d.w[1] + 1);
  c.t0 = d.texels[0];
  c.t1 = d.texels[1];
  const __m512 four = _mm512_set1_ps(4.0f);
  const __m512 lanes = _mm512_setr_ps(0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3);
  const float offx = d.offx, offy = d.offy;
  RowPairs rows(d, x0, x1, y0);
  for (int j = y0; j <= y1; j += 2) {
    int kmin0, kmax0, kmin1, kmax1;
    const unsigned inside = rows.take(j, kmin0, kmax0, kmin1, kmax1);
    const bool first = inside & 1u, second = j + 1 <= y1 && (inside & 2u);
    if (!first && !second) continue;
    if (!first) kmin0 = kmin1, kmax0 = kmin1 - 1;  // empty, inside the other's range
    if (!second) kmin1 = kmin0, kmax1 = kmin0 - 1;
    const int kmin = std::min(kmin0, kmin1), kmax = std::max(kmax0, kmax1);
    const __m512 row0 = _mm512_add_ps(_mm512_mul_ps(c.B, _mm512_set1_ps(static_cast<float>(j - d.cj) + offy)), c.C);
    const __m512 row1 = _mm512_add_ps(_mm512_mul_ps(c.B, _mm512_set1_ps(static_cast<float>(j + 1 - d.cj) + offy)), c.C);
    // Columns kmin … kmax are inside [x0, x1], so in the frame on both rows; the second
    // row's pointer is not made when that row is past y1 (it may be past the frame).
    float* px0 = pixel_at(frame, d.ci + kmin, j);
    float* px1 = second ? pixel_at(frame, d.ci + kmin, j + 1) : px0;
    __m512 dx = _mm512_add_ps(_mm512_set1_ps(static_cast<float>(kmin) + offx), lanes);  // exact
    // dx of each row's first and last pixel, exact as dx is: a lane is in its row's span
    // where its dx lies between them (an empty row's lo is above its hi).
    const __m512 lo0 = _mm512_set1_ps(static_cast<float>(kmin0) + offx), hi0 = _mm512_set1_ps(static_cast<float>(kmax0) + offx);
    const __m512 lo1 = _mm512_set1_ps(static_cast<float>(kmin1) + offx), hi1 = _mm512_set1_ps(static_cast<float>(kmax1) + offx);
    // The rows' last one to three pixels ride in a partial group, masked, rather than one by
    // one: rows are short (a 20 px stamp's are), and the lanes beyond a span read clamped
    // texels and touch no pixel.
    for (int k = kmin; k <= kmax; k += 4, px0 += 16, px1 += 16, dx = _mm512_add_ps(dx, four)) {
      pixels4<Two, Grey>(c, dx, row0, px0, in_span4(dx, lo0, hi0));
      pixels4<Two, Grey>(c, dx, row1, px1, in_span4(dx, lo1, hi1));
    }
  }
}

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

bool have_avx512() {
  static const bool yes = __builtin_cpu_supports("avx512f");
  return yes;
}
#endif

// Composites the part of stamp d inside the tile [tx0, tx1] × [ty0, ty1] (pixels,
// inclusive). Each row's span of inside pixels and each pixel's texel coordinates come from
// the row's and column's offsets to the stamp's centre alone, so every pixel gets the same
// value whichever tile it is drawn in and wherever the stamp is.
std::atomic<int> loop_limit{static_cast<int>(draw_detail::StampLoop::Best)};

// The loop that draws under `limit` on this CPU: the widest the CPU has, at most the limit
// (Best stands for the AVX-512 loop).
draw_detail::StampLoop loop_that_runs(draw_detail::StampLoop limit) {
  using draw_detail::StampLoop;
#if defined(LIVECANVAS_STAMPS_AVX2)
  if (limit == StampLoop::Best && have_avx512()) return StampLoop::Best;
  if (limit != StampLoop::Portable && have_avx2()) return StampLoop::Avx2;
#endif
  (void)limit;
  return StampLoop::Portable;
}

void draw_stamp_in_tile(const Stamp& d, int tx0, int tx1, int ty0, int ty1, const Frame& frame, draw_detail::StampLoop limit) {
  const int x0 = std::max(d.x0, tx0), x1 = std::min(d.x1, tx1);
  const int y0 = std::max(d.y0, ty0), y1 = std::min(d.y1, ty1);
  if (x0 > x1 || y0 > y1) return;
  const bool two = d.blend > 0.0f;
#if defined(LIVECANVAS_STAMPS_AVX2)
  using draw_detail::StampLoop;
  switch (loop_that_runs(limit)) {
    case StampLoop::Best:
      if (d.grey_texels)
        return two ? stamp_avx512<true, true>(d, x0, x1, y0, y1, frame) : stamp_avx512<false, true>(d, x0, x1, y0, y1, frame);
      return two ? stamp_avx512<true, false>(d, x0, x1, y0, y1, frame) : stamp_avx512<false, false>(d, x0, x1, y0, y1, frame);
    case StampLoop::Avx2:
      if (d.grey) return two ? stamp_avx2_grey<true>(d, x0, x1, y0, y1, frame) : stamp_avx2_grey<false>(d, x0, x1, y0, y1, frame);
      return two ? stamp_avx2<true>(d, x0, x1, y0, y1, frame) : stamp_avx2<false>(d, x0, x1, y0, y1, frame);
    case StampLoop::Portable:
      break;
  }
#endif
  (void)limit;
  two ? stamp_portable<true>(d, x0, x1, y0, y1, frame) : stamp_portable<false>(d, x0, x1, y0, y1, frame);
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

// Each level of a texture, padded (MipTexture::padded): the texture's own, or made here for
// a MipTexture that lacks them; and its grey planes where the stamps sample those.
struct PaddedLevels {
  std::vector<const float*> rgba;
  std::vector<const float*> grey;  // empty unless stamp_avx2_grey draws this texture's stamps
  bool grey_texels = false;        // the texture has grey planes (see Stamp::grey_texels)
};

// Whether stamps of a texture with grey planes are drawn by stamp_avx2_grey: where the AVX2
// loop is the one that runs (AVX-512 and portable loops read RGBA).
bool grey_loop_runs(draw_detail::StampLoop limit) { return loop_that_runs(limit) == draw_detail::StampLoop::Avx2; }

// Fills lane pair `slot` (0 or 1) of d's texel-coordinate constants for level t:
// X = (s + ½)·w − ½ with s = sa·dx + sb·dy (texel centres at integers), Y likewise.
void set_level(Stamp& d, int slot, const Texture& t, const float* padded, double sa, double sb, double ta, double tb) {
  const double w = t.width, h = t.height;
  d.texels[slot] = padded;
  d.w[slot] = t.width;
  d.A[2 * slot] = static_cast<float>(w * sa);
  d.A[2 * slot + 1] = static_cast<float>(h * ta);
  d.B[2 * slot] = static_cast<float>(w * sb);
  d.B[2 * slot + 1] = static_cast<float>(h * tb);
  d.C[2 * slot] = static_cast<float>(0.5 * w - 0.5);
  d.C[2 * slot + 1] = static_cast<float>(0.5 * h - 0.5);
  d.M[2 * slot] = static_cast<float>(t.width - 1);
  d.M[2 * slot + 1] = static_cast<float>(t.height - 1);
}

// Room for a call's prepared stamps. Not value-initialised: every entry is written before
// it is read. A frame's worth (tens of MB at 100k stamps) is kept by the calling thread for
// its next call, only ever growing, up to kKeptStampBytes (~700k stamps): fresh pages every
// frame cost a page fault per 4 KB.
constexpr std::size_t kKeptStampBytes = std::size_t{128} << 20;

struct KeptStamps {
  draw_detail::HugePageArray<Stamp> block;
  std::size_t count = 0;
  std::vector<StampBox> boxes;
};

KeptStamps& kept_stamps() {
  thread_local KeptStamps kept;
  return kept;
}

struct StampBuffer {
  Stamp* stamps;
  draw_detail::HugePageArray<Stamp> once;  // a call too large to keep
  explicit StampBuffer(std::size_t count) {
    KeptStamps& kept = kept_stamps();
    if (count * sizeof(Stamp) > kKeptStampBytes) {
      once = draw_detail::HugePageArray<Stamp>(count);
      stamps = once.get();
      return;
    }
    if (count > kept.count) {
      kept.block.reset();  // the old block goes back before the new one is taken
      kept.count = 0;      // as it stands should the allocation below throw
      kept.block = draw_detail::HugePageArray<Stamp>(count);
      kept.count = kept.block.capacity();  // a frame a little larger fits too
    }
    stamps = kept.block.get();
  }
};

// Prepares a stamp (inputs checked already, and passed the cheap cull) for a w by h frame:
// false if no pixel centre of the frame is in its box.
template <class Row2, class Row4, class RowC>
bool make_stamp(const Row2& center, const Row4& axes, const RowC& color, const MipTexture& tex, const PaddedLevels& padded,
                int w, int h, Stamp& d) {
  const double ux = axes(0), uy = axes(1), vx = axes(2), vy = axes(3);
  const double det = ux * vy - vx * uy;
  const double hw = 0.5 * (std::abs(ux) + std::abs(vx)), hh = 0.5 * (std::abs(uy) + std::abs(vy));
  double fx, fy;
  split(center(0), d.ci, fx);
  split(center(1), d.cj, fy);
  d.offx = static_cast<float>(0.5 - fx);  // exact (see Stamp)
  d.offy = static_cast<float>(0.5 - fy);
  // Box of pixel centres within the half-extents, in the stamp's own frame, then placed.
  // In double, clamped to the frame before the conversion: a close-up's stamp may be far
  // larger than the frame.
  const auto clamped = [](double v, int lo, int hi) {
    return static_cast<int>(std::clamp(v, static_cast<double>(lo), static_cast<double>(hi)));
  };
  d.x0 = clamped(d.ci + std::ceil(-hw - d.offx), 0, w);
  d.x1 = clamped(d.ci + std::floor(hw - d.offx), -1, w - 1);
  d.y0 = clamped(d.cj + std::ceil(-hh - d.offy), 0, h);
  d.y1 = clamped(d.cj + std::floor(hh - d.offy), -1, h - 1);
  if (d.x0 > d.x1 || d.y0 > d.y1) return false;
  // s = (vy·dx − vx·dy) / det, t = (−uy·dx + ux·dy) / det. The inside test is done on
  // s·D and t·D (det's sign folded in, D = |det|), unnormalised, so that stamps of round
  // sizes put their edges exactly where they belong.
  const double sign = det > 0.0 ? 1.0 : -1.0, D = std::abs(det);
  const double as = sign * vy, bs = -sign * vx, at = -sign * uy, bt = sign * ux;
  d.s = always(), d.t = always();
  d.s_negative = d.t_negative = false;
  int ry0 = d.y0 - d.cj, ry1 = d.y1 - d.cj;
  // An edge whose slope is below 1e-12 of its rise is a row condition: dividing by a
  // coefficient that small (a denormal axis component, found by fuzz_draw_calls) overflows.
  const auto slanted = [](double a, double b) { return std::abs(a) > 1e-12 * std::abs(b); };
  if (slanted(as, bs))
    d.s = span_edge(as, bs, -0.5 * D, 0.5 * D, d.offx, d.s_negative);
  else
    row_range(bs, -0.5 * D, 0.5 * D, d.offy, ry0, ry1);
  if (slanted(at, bt))
    d.t = span_edge(at, bt, -0.5 * D, 0.5 * D, d.offx, d.t_negative);
  else
    row_range(bt, -0.5 * D, 0.5 * D, d.offy, ry0, ry1);
  d.y0 = d.cj + ry0, d.y1 = d.cj + ry1;
  if (d.y0 > d.y1) return false;
  const double sa = as / D, sb = bs / D, ta = at / D, tb = bt / D;

  // Level of detail: log2 of the largest singular value of the pixel → level-0 texel map
  // J = [[W·sa, W·sb], [H·ta, H·tb]], from σ² = (E + √(E² − 4·det(J)²)) / 2.
  const Texture& base = tex.levels[0];
  const double p = base.width * sa, q = base.width * sb, r = base.height * ta, s = base.height * tb;
  const double E = p * p + q * q + r * r + s * s, dj = p * s - q * r;
  const double sigma2 = 0.5 * (E + std::sqrt(std::max(0.0, E * E - 4.0 * dj * dj)));
  const double lod = 0.5 * std::log2(std::max(sigma2, 1e-300));
  const int last = static_cast<int>(tex.levels.size()) - 1;
  int level = 0;
  d.blend = 0.0f;
  if (lod > 0.0) {
    level = static_cast<int>(std::min<double>(last, std::floor(lod)));
    if (level < last) {
      // Blend only across the middle kBlendBand of each octave, one level alone elsewhere
      // (GPUs' "brilinear" filtering): still continuous in σ, at half the lookups for most
      // stamps.
      const double blend = std::clamp((lod - level - 0.5) / kBlendBand + 0.5, 0.0, 1.0);
      if (blend >= 1.0)
        ++level;
      else
        d.blend = static_cast<float>(blend);
    }
  }
  const auto second = static_cast<std::size_t>(std::min(level + 1, last));
  d.grey = !padded.grey.empty();
  d.grey_texels = padded.grey_texels;
  const std::vector<const float*>& planes = d.grey ? padded.grey : padded.rgba;
  set_level(d, 0, tex.levels[static_cast<std::size_t>(level)], planes[static_cast<std::size_t>(level)], sa, sb, ta, tb);
  set_level(d, 1, tex.levels[second], planes[second], sa, sb, ta, tb);
  for (int k = 0; k < 4; ++k) d.color[k] = color(k);
  return true;
}

}  // namespace

void draw_stamps(const Eigen::Ref<const Points2>& centers,
                 const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>>& axes,
                 const Eigen::Ref<const Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor>>& colors,
                 const Eigen::Ref<const Eigen::VectorXi>& texture_index, const std::vector<MipTexture>& textures,
                 const DrawSettings& settings, Frame& frame, bool blank) {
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
  const auto limit = static_cast<draw_detail::StampLoop>(loop_limit.load(std::memory_order_relaxed));
  const bool grey_loop = grey_loop_runs(limit);
  std::vector<PaddedLevels> padded(textures.size());
  std::vector<std::vector<float>> padded_here;  // for textures without their own
  for (std::size_t t = 0; t < textures.size(); ++t) {
    const MipTexture& tex = textures[t];
    bool grey = tex.padded_grey.size() == tex.levels.size();
    for (std::size_t k = 0; k < tex.levels.size(); ++k) {
      const Texture& level = tex.levels[k];
      const std::size_t texels = (static_cast<std::size_t>(level.width) + 1) * (static_cast<std::size_t>(level.height) + 1);
      if (tex.padded.size() == tex.levels.size() && tex.padded[k].size() == 4 * texels) {
        padded[t].rgba.push_back(tex.padded[k].data());
      } else {
        padded_here.push_back(pad_texture(level));
        padded[t].rgba.push_back(padded_here.back().data());  // the vector's buffer stays put when it moves
      }
      grey = grey && tex.padded_grey[k].size() == texels;
    }
    padded[t].grey_texels = grey;
    if (grey && grey_loop)
      for (const std::vector<float>& plane : tex.padded_grey) padded[t].grey.push_back(plane.data());
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    // The name only when it is needed: this loop is serial, and a string per stamp adds up.
    const auto name = [i] { return "stamp " + std::to_string(i); };
    if (!std::isfinite(centers(i, 0)) || !std::isfinite(centers(i, 1))) throw std::invalid_argument(name() + " has a non-finite centre");
    for (int k = 0; k < 4; ++k)
      if (!std::isfinite(axes(i, k))) throw std::invalid_argument(name() + " has non-finite axes");
    for (int k = 0; k < 4; ++k)
      if (!std::isfinite(colors(i, k))) throw std::invalid_argument(name() + " has a non-finite colour");
    const double ex = std::abs(axes(i, 0)) + std::abs(axes(i, 2)), ey = std::abs(axes(i, 1)) + std::abs(axes(i, 3));
    if (ex > kMaxStampExtent || ey > kMaxStampExtent)
      throw std::invalid_argument(name() + " is " + std::to_string(ex) + " by " + std::to_string(ey) +
                                  " px across; at most 16777216 px per side are supported (is the camera inside the drawing?)");
    const int t = texture_index(i);
    if (t < 0 || static_cast<std::size_t>(t) >= textures.size())
      throw std::invalid_argument(name() + " has texture index " + std::to_string(t) + " but there are " +
                                  std::to_string(textures.size()) + " textures");
  }

  // Visible stamps, in input order, made in parallel chunks. A cheap cull on the unsnapped
  // box (generous by a pixel) places them in the array; make_stamp's exact one marks the rest
  // empty. The far-off centres the cheap one drops could not even be split into int pixels.
  const int w = frame.width, h = frame.height;
  auto maybe_visible = [&](Eigen::Index i) {
    if (colors(i, 0) == 0.0f && colors(i, 1) == 0.0f && colors(i, 2) == 0.0f && colors(i, 3) == 0.0f) return false;
    const double ux = axes(i, 0), uy = axes(i, 1), vx = axes(i, 2), vy = axes(i, 3);
    if (!(std::abs(ux * vy - vx * uy) >= kMinStampArea)) return false;
    const double x = centers(i, 0), y = centers(i, 1);
    const double hw = 0.5 * (std::abs(ux) + std::abs(vx)), hh = 0.5 * (std::abs(uy) + std::abs(vy));
    return !(x + hw < -1.0 || y + hh < -1.0 || x - hw > w + 1.0 || y - hh > h + 1.0);
  };
  constexpr std::size_t kChunk = 8192;
  const int chunks = draw_detail::chunk_count(static_cast<std::size_t>(n), kChunk);
  std::vector<std::size_t> offset(static_cast<std::size_t>(chunks) + 1, 0);
  draw_detail::parallel_ranges(static_cast<std::size_t>(n), kChunk, threads, [&](int c, std::size_t i0, std::size_t i1) {
    std::size_t count = 0;
    for (Eigen::Index i = static_cast<Eigen::Index>(i0), e = static_cast<Eigen::Index>(i1); i < e; ++i) count += maybe_visible(i);
    offset[static_cast<std::size_t>(c) + 1] = count;
  });
  for (int c = 0; c < chunks; ++c) offset[c + 1] += offset[c];
  const std::size_t count = offset.back();
  if (count == 0) return draw_detail::nothing_to_draw(frame, blank);
  StampBuffer buffer(count);
  Stamp* const stamps = buffer.stamps;
  // The stamps' boxes again, side by side: binning reads 16 bytes a stamp instead of a line of
  // each of them (kept like the stamps, so that no call pays fresh pages for them).
  std::vector<StampBox> once_boxes;  // for a call too large to keep its stamps
  std::vector<StampBox>& kept_boxes = buffer.once.get() ? once_boxes : kept_stamps().boxes;
  if (kept_boxes.size() < count) kept_boxes.resize(count);
  StampBox* const boxes = kept_boxes.data();
  draw_detail::parallel_ranges(static_cast<std::size_t>(n), kChunk, threads, [&](int c, std::size_t i0, std::size_t i1) {
    std::size_t k = offset[static_cast<std::size_t>(c)];
    for (Eigen::Index i = static_cast<Eigen::Index>(i0), e = static_cast<Eigen::Index>(i1); i < e; ++i)
      if (maybe_visible(i)) {
        const int t = texture_index(i);
        if (!make_stamp(centers.row(i), axes.row(i), colors.row(i), textures[static_cast<std::size_t>(t)],
                        padded[static_cast<std::size_t>(t)], w, h, stamps[k]))
          stamps[k].x0 = 1, stamps[k].x1 = 0;  // empty: in no tile
        boxes[k] = StampBox{stamps[k].x0, stamps[k].x1, stamps[k].y0, stamps[k].y1};
        ++k;
      }
  });

  // Bins in stamp order: each tile composites its stamps bottom to top.
  // Tiles of 128 px (256 KB of float RGBA, within a core's L2) rather than 64: about half as
  // many stamps are cut by a tile's edges, each cut one more set-up and more part-filled
  // groups of pixels. 64 px where 128 leaves fewer than four tiles a thread. Which one it is
  // changes no bit (each pixel's value depends on the stamps alone).
  const int side = draw_detail::TileGrid(w, h, 2 * draw_detail::kTile).count() >= 4 * threads ? 2 * draw_detail::kTile : draw_detail::kTile;
  const draw_detail::TileGrid grid(w, h, side);
  const draw_detail::TileBins bins = draw_detail::bin_by_box(grid, boxes, count, threads);

  draw_detail::draw_tiles(frame, grid, bins, threads, blank, [&](int t, int tx0, int tx1, int ty0, int ty1) {
    const std::size_t end = bins.first[t + 1];
    for (std::size_t k = bins.first[t]; k < end; ++k) {
#if defined(__GNUC__)
      // The tile's stamps are scattered through the array: ask for later ones early, all of
      // each (a stamp spans several cache lines, and a miss costs more than a small stamp).
      if (k + kAhead < end)
        for (std::size_t line = 0; line < kStampLines; ++line)
          __builtin_prefetch(reinterpret_cast<const char*>(&stamps[bins.items[k + kAhead]]) + 64 * line);
#endif
      draw_stamp_in_tile(stamps[bins.items[k]], tx0, tx1, ty0, ty1, frame, limit);
    }
  });
}

void release_kept_stamps() {
  KeptStamps& kept = kept_stamps();
  kept.block.reset();
  kept.count = 0;
  std::vector<StampBox>().swap(kept.boxes);
}

draw_detail::StampLoop draw_detail::limit_stamp_loop(StampLoop loop) {
  return static_cast<StampLoop>(loop_limit.exchange(static_cast<int>(loop), std::memory_order_relaxed));
}

}  // namespace livecanvas

#include "livecanvas/draw_strokes.h"

#include "clip_segment.h"
#include "parallel_tiles.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace livecanvas {
namespace {

constexpr double kSub = 256.0;  // points are snapped to 1/kSub px
// Segments are clipped to the frame grown by kGuard on every side before snapping, so that
// local coordinates stay small enough (< 2^23 px) to be exact with 8 fractional bits. The
// guard exceeds the largest width, so a cut end (and its cap) never shows in the frame.
constexpr double kGuard = 2097152.0;  // 2^21 px
static_assert(kGuard > kMaxStrokeWidth, "the guard band must hide clipped segment ends");
// Reaches are widened by this much so that rounding never leaves out a pixel with coverage:
// the extra pixels get coverage exactly 0 (far beyond rounding of ~1e-9 px), so whichever
// tile or span visits a pixel, it gets the same value.
constexpr double kMargin = 1e-6;
constexpr int T = draw_detail::kTile;
// How far a channel may differ from the exact picture because pixels whose transmittance is
// nearly gone are closed (TileLayers::cutoff): half of one 8-bit step.
constexpr float kUnseen = 0.5f / 255.0f;

// A visible segment in its own pixel frame: local coordinates are relative to pixel (ox, oy)
// and exact (multiples of 1/kSub), so everything computed from them is the same for the
// segment moved by whole pixels. A single-point stroke is a segment with a = b.
struct Segment {
  std::int64_t ox, oy;
  double ax, ay, bx, by;  // local end points
  double wa, wb;          // widths at a and b
  int x0, x1, y0, y1;     // pixels with coverage lie in here (inclusive, clipped to the frame)
};

// The segments of a call, in storage the calling thread keeps for its next call (up to
// kKeptSegmentBytes, ~800k segments): fresh memory costs a page fault per 4 KB where it is
// first written, and a 1080p PAINTERLY frame has hundreds of thousands of segments.
constexpr std::size_t kKeptSegmentBytes = std::size_t{64} << 20;

struct KeptSegments {
  std::unique_ptr<Segment[]> data;
  std::size_t capacity = 0;
};

KeptSegments& kept_segments() {
  thread_local KeptSegments kept;
  return kept;
}

// Room for `count` segments, not initialised: the thread's kept storage (grown with a quarter
// to spare, so that a slightly larger next frame does not fault it in again), or for a call
// too large to keep, storage of its own given back at its end.
class SegmentBuffer {
 public:
  explicit SegmentBuffer(std::size_t count) {
    constexpr std::size_t kKeptMax = kKeptSegmentBytes / sizeof(Segment);
    if (count > kKeptMax) {
      own_.reset(new Segment[count]);
      data_ = own_.get();
      return;
    }
    KeptSegments& kept = kept_segments();
    if (kept.capacity < count) {
      kept.data.reset();
      kept.capacity = 0;  // as it stands should the allocation below throw
      const std::size_t room = std::min(kKeptMax, count + count / 4);
      kept.data.reset(new Segment[room]);
      kept.capacity = room;
    }
    data_ = kept.data.get();
  }
  SegmentBuffer(const SegmentBuffer&) = delete;
  SegmentBuffer& operator=(const SegmentBuffer&) = delete;
  Segment* get() { return data_; }

 private:
  std::unique_ptr<Segment[]> own_;
  Segment* data_ = nullptr;
};

struct Stroke {
  std::size_t seg_begin, seg_end;  // its visible segments
  float color[4];
};

// A stroke in one tile: the run of its segments that touch the tile (segments in between that
// do not touch it add no coverage) and the box of their pixels there, relative to the tile.
struct Piece {
  int stroke;  // index into the visible strokes
  int tile;
  std::uint32_t seg_first, seg_last;  // inclusive
  std::uint8_t x0, x1, y0, y1;
};
static_assert(T <= 256, "piece boxes are kept in bytes");

enum ShapeKind { kCone, kDiscA, kDiscB };

// What coverage needs of a segment, derived from it when a tile draws it (cheap next to the
// pixels, and it keeps the per-segment storage small).
struct Shape {
  ShapeKind kind;
  double ax, ay, bx, by;
  double inv_len;  // 1 / length (cone only)
  // The upper side of the hull of the two discs touches them where their normal is
  // (nx, ny) in (along, across) coordinates; side_len is the length of that tangent segment.
  double nx, ny, side_len;
  double ra, rb;   // radii, at least 0.5 px (see draw_strokes.h)
  double wa, dw;   // width at a and its change towards b, for the thin-line fade
  double reach;    // pixel centres with coverage lie closer than this to the segment
  double dux, duy, len;      // unit direction a → b and length (0 for a point)
  double inv_dux, inv_duy;  // their reciprocals (0 where a component is 0), for row spans
  // Pixel centres closer than this to the segment are surely covered fully (the smaller
  // radius less the ramp and the margin); negative when there is no such interior, or the
  // thin-line fade applies.
  double inner;
};

// Pixel centres with coverage of segment s lie closer than this to it: the hull lies within
// the larger radius (at least 0.5 px, see draw_strokes.h) of the segment, and coverage needs
// d < 0.5. All that the box and the binning of a segment need of its shape.
inline double segment_reach(const Segment& s) { return std::max(std::max(0.5 * s.wa, 0.5), std::max(0.5 * s.wb, 0.5)) + 0.5 + kMargin; }

Shape make_shape(const Segment& s) {
  Shape h{};
  h.ax = s.ax, h.ay = s.ay, h.bx = s.bx, h.by = s.by;
  h.ra = std::max(0.5 * s.wa, 0.5);
  h.rb = std::max(0.5 * s.wb, 0.5);
  h.reach = segment_reach(s);
  const double dx = s.bx - s.ax, dy = s.by - s.ay;
  const double len = std::sqrt(dx * dx + dy * dy);
  h.len = len;
  h.dux = len > 0.0 ? dx / len : 0.0;
  h.duy = len > 0.0 ? dy / len : 0.0;
  h.inv_dux = h.dux != 0.0 ? 1.0 / h.dux : 0.0;
  h.inv_duy = h.duy != 0.0 ? 1.0 / h.duy : 0.0;
  // The hull holds the capsule of the smaller radius; a centre within that radius − 0.5 has
  // d <= −0.5, so coverage exactly 1 (as coverage() would compute it, margin included).
  h.inner = std::min(s.wa, s.wb) >= 1.0 ? std::min(h.ra, h.rb) - 0.5 - kMargin : -1.0;
  if (len <= std::abs(h.ra - h.rb)) {
    // One disc holds the other (a single point included): the hull is the larger disc.
    h.kind = h.ra >= h.rb ? kDiscA : kDiscB;
    h.wa = h.ra >= h.rb ? s.wa : s.wb;
    h.dw = 0.0;
    return h;
  }
  h.kind = kCone;
  h.inv_len = 1.0 / len;
  // The tangent line {q : n·q = ra} touches disc a (centre 0, radius ra) and disc b (centre
  // (len, 0), radius rb) when n·(len, 0) + rb = ra.
  h.nx = (h.ra - h.rb) / len;
  h.ny = std::sqrt(std::max(0.0, 1.0 - h.nx * h.nx));
  h.side_len = len * h.ny;
  h.wa = s.wa;
  h.dw = s.wb - s.wa;
  return h;
}

// Coverage of the pixel whose centre is (px, py) (local): clamp(0.5 − d, 0, 1), d the signed
// distance to the hull of the discs, times the width where it is below 1 px.
inline double coverage(const Shape& h, double px, double py) {
  const double qx = px - h.ax, qy = py - h.ay;
  double d, w;
  if (h.kind == kCone) {
    // In (along, across) coordinates, across folded to the upper side by symmetry. The
    // tangent segment runs along (ny, −nx); sigma is the position along it: before its start
    // the nearest edge is disc a's arc, past its end disc b's, in between the side itself.
    const double qu = h.dux * qx + h.duy * qy;
    const double qv = std::abs(h.dux * qy - h.duy * qx);
    const double sigma = h.ny * qu - h.nx * qv;
    if (sigma < 0.0) {
      d = std::sqrt(qx * qx + qy * qy) - h.ra;
    } else if (sigma > h.side_len) {
      const double rx = px - h.bx, ry = py - h.by;
      d = std::sqrt(rx * rx + ry * ry) - h.rb;
    } else {
      d = h.nx * qu + h.ny * qv - h.ra;
    }
    const double t = std::clamp(qu * h.inv_len, 0.0, 1.0);
    w = h.wa + t * h.dw;
  } else if (h.kind == kDiscA) {
    d = std::sqrt(qx * qx + qy * qy) - h.ra;
    w = h.wa;
  } else {
    const double rx = px - h.bx, ry = py - h.by;
    d = std::sqrt(rx * rx + ry * ry) - h.rb;
    w = h.wa;
  }
  double c = 0.5 - d;
  if (!(c > 0.0)) return 0.0;
  if (c > 1.0) c = 1.0;
  if (w < 1.0) c *= std::max(w, 0.0);
  return c;
}

// x-interval [lo, hi] (local) holding every pixel centre with coverage whose y lies in
// [ylo, yhi]: the part of the segment within reach of that band of y, widened by reach.
// False when there is none.
bool band_span(const Segment& s, double reach, double ylo, double yhi, double& lo, double& hi) {
  const double b0 = ylo - reach, b1 = yhi + reach;
  double xa, xb;
  if (s.ay == s.by) {
    if (s.ay < b0 || s.ay > b1) return false;
    xa = s.ax;
    xb = s.bx;
  } else {
    const double inv = 1.0 / (s.by - s.ay);
    double t0 = (b0 - s.ay) * inv, t1 = (b1 - s.ay) * inv;
    if (t0 > t1) std::swap(t0, t1);
    t0 = std::max(t0, 0.0);
    t1 = std::min(t1, 1.0);
    if (t0 > t1) return false;
    xa = s.ax + t0 * (s.bx - s.ax);
    xb = s.ax + t1 * (s.bx - s.ax);
  }
  lo = std::min(xa, xb) - reach;
  hi = std::max(xa, xb) + reach;
  return true;
}

// The x-intervals (local) of the points on the line y = yc within distance `reach` and within
// distance `inner` of the segment: the two end discs and the band between them, for both radii
// at once (they share everything but the radius; a row of a segment is asked for both).
// Tighter than band_span (which bounds a whole band of rows), so that a short, wide segment is
// not evaluated over its bounding box. Rounding (~1e-12 px) stays far below kMargin. An empty
// interval has lo > hi; inner <= 0 asks for no inner interval.
struct RowSpans {
  double lo, hi;    // within reach: the pixels that may have coverage
  double ilo, ihi;  // within inner: the pixels surely covered fully
};

RowSpans capsule_rows(const Shape& h, double yc) {
  const double inf = std::numeric_limits<double>::infinity();
  RowSpans r{inf, -inf, inf, -inf};
  const double reach = h.reach, inner = h.inner;
  const bool want_inner = inner > 0.0;
  const double reach2 = reach * reach, inner2 = inner * inner;
  const double ends[2][2] = {{h.ax, h.ay}, {h.bx, h.by}};
  for (const auto& e : ends) {
    const double dy = yc - e[1], dy2 = dy * dy;
    if (dy2 > reach2) continue;  // inner < reach: outside the one, outside the other
    const double half = std::sqrt(reach2 - dy2);
    r.lo = std::min(r.lo, e[0] - half);
    r.hi = std::max(r.hi, e[0] + half);
    if (want_inner && dy2 <= inner2) {
      const double ihalf = std::sqrt(inner2 - dy2);
      r.ilo = std::min(r.ilo, e[0] - ihalf);
      r.ihi = std::max(r.ihi, e[0] + ihalf);
    }
  }
  if (h.len > 0.0) {
    const double Y = yc - h.ay;
    if (h.dux != 0.0 && h.duy != 0.0) {
      // Points a + (X, Y) with 0 <= along = dux·X + duy·Y <= len and |across| =
      // |−duy·X + dux·Y| <= rad: two intervals of X, the first the same for both radii.
      double p0 = -h.duy * Y * h.inv_dux, p1 = (h.len - h.duy * Y) * h.inv_dux;
      if (p0 > p1) std::swap(p0, p1);
      const double across = h.dux * Y;
      const auto band = [&](double rad, double& lo, double& hi) {
        double q0 = (across - rad) * h.inv_duy, q1 = (across + rad) * h.inv_duy;
        if (q0 > q1) std::swap(q0, q1);
        const double x0 = std::max(p0, q0), x1 = std::min(p1, q1);
        if (x0 <= x1) {
          lo = std::min(lo, h.ax + x0);
          hi = std::max(hi, h.ax + x1);
        }
      };
      band(reach, r.lo, r.hi);
      if (want_inner) band(inner, r.ilo, r.ihi);
    } else if (h.duy == 0.0) {  // horizontal
      const double xa = std::min(h.ax, h.bx), xb = std::max(h.ax, h.bx);
      if (std::abs(Y) <= reach) r.lo = std::min(r.lo, xa), r.hi = std::max(r.hi, xb);
      if (want_inner && std::abs(Y) <= inner) r.ilo = std::min(r.ilo, xa), r.ihi = std::max(r.ihi, xb);
    } else if (yc >= std::min(h.ay, h.by) && yc <= std::max(h.ay, h.by)) {  // vertical
      r.lo = std::min(r.lo, h.ax - reach), r.hi = std::max(r.hi, h.ax + reach);
      if (want_inner) r.ilo = std::min(r.ilo, h.ax - inner), r.ihi = std::max(r.ihi, h.ax + inner);
    }
  }
  return r;
}

// Local pixel indices whose centres (index + 0.5) lie in [lo, hi]. lo and hi are finite and
// far below 2^52 in size (local coordinates stay below 2^23 px), so ceil and floor through
// integer truncation give std::ceil's and std::floor's values without their library calls
// (the portable build has no SSE4.1 rounding instruction).
inline void centre_range(double lo, double hi, std::int64_t& first, std::int64_t& last) {
  const double a = lo - 0.5, b = hi - 0.5;
  first = static_cast<std::int64_t>(a);
  if (static_cast<double>(first) < a) ++first;
  last = static_cast<std::int64_t>(b);
  if (static_cast<double>(last) > b) --last;
}

// Clips segment p → q (widths wp → wq) to the box, the widths of cut ends taken linearly
// along the segment; false when nothing is left (see draw_detail::clip_segment).
bool clip_with_widths(double& px, double& py, double& qx, double& qy, double& wp, double& wq, double x0, double y0,
                      double x1, double y1) {
  double s0, s1;
  if (!draw_detail::clip_segment(px, py, qx, qy, x0, y0, x1, y1, s0, s1)) return false;
  if (s0 == 0.0 && s1 == 2.0) return true;  // not cut: the widths stay exactly as given
  const double ow = wp, dw = wq - wp, wlo = std::min(wp, wq), whi = std::max(wp, wq);
  wp = std::clamp(ow + 0.5 * s0 * dw, wlo, whi);
  wq = std::clamp(ow + 0.5 * s1 * dw, wlo, whi);
  return true;
}

// Whether a segment's width crosses 1 px between its ends (make_segment splits it there).
inline bool crosses_one_pixel(double wp, double wq) { return std::min(wp, wq) < 1.0 && std::max(wp, wq) > 1.0; }

// Splits a coordinate snapped to 1/kSub px into its integer sub-pixel count.
inline std::int64_t snap(double c) { return static_cast<std::int64_t>(std::nearbyint(c * kSub)); }

// Completes s (its pixel box, from its reach) and keeps it when that box meets the frame.
void push_segment(Segment s, int w, int h, Segment*& out) {
  const double reach = segment_reach(s);
  std::int64_t fx, lx, fy, ly;
  centre_range(std::min(s.ax, s.bx) - reach, std::max(s.ax, s.bx) + reach, fx, lx);
  centre_range(std::min(s.ay, s.by) - reach, std::max(s.ay, s.by) + reach, fy, ly);
  s.x0 = static_cast<int>(std::max<std::int64_t>(0, s.ox + fx));
  s.x1 = static_cast<int>(std::min<std::int64_t>(w - 1, s.ox + lx));
  s.y0 = static_cast<int>(std::max<std::int64_t>(0, s.oy + fy));
  s.y1 = static_cast<int>(std::min<std::int64_t>(h - 1, s.oy + ly));
  if (s.x0 <= s.x1 && s.y0 <= s.y1) *out++ = s;
}

// Writes the visible parts of segment p → q (widths wp, wq) at out, advancing it: at most
// two, the second only where the width crosses 1 px (draw_strokes makes room for them).
void make_segment(double px, double py, double qx, double qy, double wp, double wq, int w, int h, Segment*& out) {
  if (!(std::max(wp, wq) > 0.0)) return;  // zero width everywhere: the fade leaves nothing
  // Coverage lies within max(r, 0.5) + 0.5 of the segment: cull on its box grown by that.
  const double grow = std::max(0.5 * std::max(wp, wq), 0.5) + 1.0;
  if (std::max(px, qx) + grow <= 0.0 || std::max(py, qy) + grow <= 0.0 || std::min(px, qx) - grow >= w ||
      std::min(py, qy) - grow >= h)
    return;
  if (!clip_with_widths(px, py, qx, qy, wp, wq, -kGuard, -kGuard, w + kGuard, h + kGuard)) return;
  const std::int64_t pkx = snap(px), pky = snap(py), qkx = snap(qx), qky = snap(qy);
  const std::int64_t sub = static_cast<std::int64_t>(kSub);
  Segment s;
  s.ox = draw_detail::floor_div(pkx, sub);
  s.oy = draw_detail::floor_div(pky, sub);
  s.ax = static_cast<double>(pkx - s.ox * sub) / kSub;
  s.ay = static_cast<double>(pky - s.oy * sub) / kSub;
  s.bx = static_cast<double>(qkx - s.ox * sub) / kSub;
  s.by = static_cast<double>(qky - s.oy * sub) / kSub;
  s.wa = wp;
  s.wb = wq;
  if (crosses_one_pixel(wp, wq)) {
    // The width crosses 1 px: the part thinner than that is drawn 1 px wide and faded, the
    // rest at its true width. Splitting at the crossing keeps the thick part's outline exact
    // (clamping the thin end's radius instead would widen the whole segment). The split point
    // is computed from local coordinates alone, so whole-pixel moves stay exact.
    const double t = (1.0 - wp) / (wq - wp);
    Segment thin = s, thick = s;
    thin.bx = thick.ax = s.ax + t * (s.bx - s.ax);
    thin.by = thick.ay = s.ay + t * (s.by - s.ay);
    thin.wb = thick.wa = 1.0;
    push_segment(thin, w, h, out);
    push_segment(thick, w, h, out);
    return;
  }
  push_segment(s, w, h, out);
}

// Per row of a tile, which of its pixels are not hidden yet (by strokes above, whose
// transmittance left is exactly 0): bit i for the tile's column i. A row's open pixels in any
// range of columns are then found at once, without reading the pixels.
using OpenBits = std::uint64_t;
static_assert(T == 64, "a tile row's open pixels are kept in one 64-bit word");

// The lowest and the highest set bit of bits != 0.
inline int lowest_bit(OpenBits bits) {
#if defined(__GNUC__)
  return __builtin_ctzll(bits);
#else
  int i = 0;
  while (!((bits >> i) & 1)) ++i;
  return i;
#endif
}
inline int highest_bit(OpenBits bits) {
#if defined(__GNUC__)
  return T - 1 - __builtin_clzll(bits);
#else
  int i = T - 1;
  while (!((bits >> i) & 1)) --i;
  return i;
#endif
}

// The bits of columns x0 … x1 of a tile row (0 <= x0, x1 < T; none when x0 > x1).
inline OpenBits columns(int x0, int x1) {
  if (x0 > x1) return 0;
  const OpenBits upto = x1 == T - 1 ? ~OpenBits{0} : (OpenBits{1} << (x1 + 1)) - 1;
  return upto & (~OpenBits{0} << x0);
}

// Adds the coverage of segment s within the tile's rows and columns to cov (the tile's
// coverage buffer, row stride T, origin (tx0, ty0)) by taking the maximum. Pixels whose
// transmittance `through` (same layout) is 0 are hidden by strokes above: they are skipped,
// whole rows and the ends of rows at once (open[j − ty0]), as are pixels the stroke already
// covers fully (full[j − ty0], which it extends). touched[j − ty0] gets the columns it may
// have written.
void segment_coverage(const Segment& s, int tx0, int tx1, int ty0, int ty1, const float* through,
                      const OpenBits* open, float* cov, OpenBits* touched, OpenBits* full) {
  const int y0 = std::max(s.y0, ty0), y1 = std::min(s.y1, ty1);
  const int sx0 = std::max(s.x0, tx0), sx1 = std::min(s.x1, tx1);
  if (y0 > y1 || sx0 > sx1) return;
  // Nothing to do where every row it reaches is hidden there (common under the finer layers):
  // found before the shape is made.
  const OpenBits reach = columns(sx0 - tx0, sx1 - tx0);
  int open_y0 = y0;
  while (open_y0 <= y1 && (open[open_y0 - ty0] & reach & ~full[open_y0 - ty0]) == 0) ++open_y0;
  if (open_y0 > y1) return;
  const Shape h = make_shape(s);
  for (int j = open_y0; j <= y1; ++j) {
    // Open pixels that the stroke's segments so far have not covered fully: where the row
    // has none (inside a stroke of short, wide segments), the row is done.
    const OpenBits bits = open[j - ty0] & reach & ~full[j - ty0];
    if (bits == 0) continue;
    // The first and last open columns the segment's box reaches in this row.
    const int x0 = tx0 + lowest_bit(bits), x1 = tx0 + highest_bit(bits);
    const double yc = static_cast<double>(j - s.oy) + 0.5;
    const RowSpans spans = capsule_rows(h, yc);
    if (!(spans.lo <= spans.hi)) continue;
    std::int64_t first, last;
    centre_range(spans.lo, spans.hi, first, last);
    const int i0 = static_cast<int>(std::max<std::int64_t>(x0, s.ox + first));
    const int i1 = static_cast<int>(std::min<std::int64_t>(x1, s.ox + last));
    if (i0 > i1) continue;
    // The surely covered middle of the row is set without evaluating it (same value).
    int k0 = i1 + 1, k1 = i1;
    if (spans.ilo <= spans.ihi) {
      centre_range(spans.ilo, spans.ihi, first, last);
      k0 = static_cast<int>(std::max<std::int64_t>(i0, s.ox + first));
      k1 = static_cast<int>(std::min<std::int64_t>(i1, s.ox + last));
      if (k0 > k1) k0 = i1 + 1, k1 = i1;
    }
    touched[j - ty0] |= columns(i0 - tx0, i1 - tx0);
    float* row = cov + static_cast<std::size_t>(j - ty0) * T;
    const float* seen = through + static_cast<std::size_t>(j - ty0) * T;
    const auto evaluate = [&](int from, int to) {
      for (int i = from; i < to; ++i) {
        float& dst = row[i - tx0];
        // Already fully covered by an earlier segment of the stroke (common inside a stroke
        // whose segments are short next to its width): the maximum cannot grow. Or hidden.
        if (dst >= 1.0f || seen[i - tx0] == 0.0f) continue;
        const float c = static_cast<float>(coverage(h, static_cast<double>(i - s.ox) + 0.5, yc));
        if (c > dst) dst = c;
      }
    };
    evaluate(i0, std::min(k0, i1 + 1));
    for (int i = k0; i <= k1; ++i) row[i - tx0] = 1.0f;
    full[j - ty0] |= columns(k0 - tx0, k1 - tx0);
    evaluate(std::max(k0, k1 + 1), i1 + 1);
  }
}

// The largest channel value in the tile's pixels, at least 1: with the strokes' brightest it
// bounds what a closed pixel leaves out (TileLayers::cutoff). Eight running maxima, so that
// the loop is not one long chain of dependent comparisons (the maximum is the same).
float brightest_in_tile(const Frame& frame, int tx0, int tx1, int ty0, int ty1) {
  float lanes[8] = {1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f};
  const int n = 4 * (tx1 - tx0 + 1);
  for (int j = ty0; j <= ty1; ++j) {
    const float* row = frame.rgba + (static_cast<std::size_t>(j) * frame.width + tx0) * 4;
    int k = 0;
    for (; k + 8 <= n; k += 8)
      for (int l = 0; l < 8; ++l) lanes[l] = row[k + l] > lanes[l] ? row[k + l] : lanes[l];
    for (; k < n; ++k) lanes[0] = row[k] > lanes[0] ? row[k] : lanes[0];
  }
  float m = lanes[0];
  for (float v : lanes) m = std::max(m, v);
  return m;
}

// One tile's strokes composited front to back (the last one first), keeping per pixel the
// colour gathered so far and the transmittance left (the product of 1 − alpha·coverage of the
// strokes above): out = gathered + transmittance · frame, the same picture as stroke after
// stroke "over" the frame up to float rounding. A pixel under an opaque stroke's fully
// covered inside has transmittance exactly 0, and nothing beneath it is evaluated again; rows,
// strokes and at last the whole tile with nothing left to see through are skipped. PAINTERLY
// frames stack ~45 strokes on every pixel, most of them under others.
//
// On a blank frame (cleared before the tile is drawn) out = gathered + transmittance · 0 =
// gathered, the same bits (the sums start at +0 and never become −0; the transmittance stays
// finite: in [0, 1] while every alpha is): the colour is then gathered straight in
// the frame's pixels, and there is nothing to composite.
struct TileLayers {
  int tx0, tx1, ty0, ty1;
  // The stroke's coverage, the maximum over its segments. Zero at every open pixel between
  // strokes: gather reads and clears what a stroke left there (a closed pixel's value is
  // never read again), so no stroke has to clear its box first.
  std::array<float, T * T> cov;
  std::array<float, T * T> through;  // transmittance left
  std::array<float, T * T * 4> gathered;  // unused when gathered in the frame
  float* frame_rgba;  // the blank frame the colour is gathered in, or null
  std::size_t frame_row;  // its floats per row
  std::array<OpenBits, T> rows;  // open pixels, per row
  // Per row, the columns where the stroke's segments may have left coverage (a superset):
  // gather visits only those, and clears them.
  std::array<OpenBits, T> touched;
  std::array<OpenBits, T> full;  // per row, columns the stroke covers fully (a subset of touched)
  int open;  // pixels of the tile not hidden yet

  // in_frame: the frame, when it is blank (and this tile of it cleared) to gather in it.
  TileLayers(int x0, int x1, int y0, int y1, Frame* in_frame)
      : tx0(x0), tx1(x1), ty0(y0), ty1(y1), frame_rgba(in_frame ? in_frame->rgba : nullptr),
        frame_row(in_frame ? static_cast<std::size_t>(in_frame->width) * 4 : 0) {
    cov.fill(0.0f);
    rows.fill(0);
    touched.fill(0);
    full.fill(0);
    for (int j = ty0; j <= ty1; ++j) {
      std::fill_n(through.data() + (j - ty0) * T, tx1 - tx0 + 1, 1.0f);
      if (!frame_rgba) std::fill_n(gathered.data() + (j - ty0) * T * 4, 4 * (tx1 - tx0 + 1), 0.0f);
      rows[j - ty0] = columns(0, tx1 - tx0);
    }
    open = (tx1 - tx0 + 1) * (ty1 - ty0 + 1);
  }

  // Rows of these arrays, indexed by absolute pixel column.
  float* left(int j) { return through.data() + (j - ty0) * T - tx0; }
  float* sum(int j) {
    if (frame_rgba) return frame_rgba + static_cast<std::size_t>(j) * frame_row;
    return gathered.data() + (static_cast<std::ptrdiff_t>(j - ty0) * T - tx0) * 4;
  }
  float* coverage_row(int j) { return cov.data() + (j - ty0) * T - tx0; }

  // Whether every pixel of the box is hidden already.
  bool hidden(int x0, int x1, int y0, int y1) const {
    const OpenBits box = columns(x0 - tx0, x1 - tx0);
    for (int j = y0; j <= y1; ++j)
      if (rows[j - ty0] & box) return false;
    return true;
  }

  // Transmittance below this is taken as none (set to exactly 0: the pixel is closed). What
  // a closed pixel leaves out, everything beneath it, is at most transmittance × the
  // brightest value beneath (a straight stroke colour or the frame's), so a cutoff of
  // kUnseen / brightest keeps every channel within kUnseen of the exact picture.
  float cutoff = 0.0f;

  // The stroke of this colour, at the coverage in cov over the box, goes under what is there.
  // Only the open pixels its segments touched in rows y0 … y1 (its box) are visited, their
  // coverage read and cleared.
  void gather(const float* color, int y0, int y1) {
    for (int j = y0; j <= y1; ++j) {
      OpenBits& row = rows[j - ty0];
      if (touched[j - ty0] == 0) continue;
      float* c = coverage_row(j);
      float* l = left(j);
      float* acc = sum(j);
      for (OpenBits bits = row & touched[j - ty0]; bits != 0; bits &= bits - 1) {
        const int b = lowest_bit(bits);
        const int i = tx0 + b;
        const float ci = c[i];
        c[i] = 0.0f;
        if (!(ci > 0.0f)) continue;
        const float weight = l[i] * ci;
        for (int ch = 0; ch < 4; ++ch) acc[4 * i + ch] += color[ch] * weight;
        l[i] *= 1.0f - color[3] * ci;
        if (l[i] < cutoff) l[i] = 0.0f;
        if (l[i] == 0.0f) --open, row &= ~(OpenBits{1} << b);
      }
      touched[j - ty0] = 0;
      full[j - ty0] = 0;
    }
  }

  // out = gathered + transmittance · frame over the tile (already there when gathered in it).
  void composite_over(Frame& frame) {
    if (frame_rgba) return;
    for (int j = ty0; j <= ty1; ++j) {
      float* row = frame.rgba + (static_cast<std::size_t>(j) * frame.width) * 4;
      const float* l = left(j);
      const float* acc = sum(j);
      for (int i = tx0; i <= tx1; ++i) {
        float* px = row + static_cast<std::size_t>(i) * 4;
        for (int ch = 0; ch < 4; ++ch) px[ch] = acc[4 * i + ch] + l[i] * px[ch];
      }
    }
  }
};

}  // namespace

void release_kept_segments() {
  KeptSegments& kept = kept_segments();
  kept.data.reset();
  kept.capacity = 0;
}

void draw_strokes(const Strokes& strokes, const DrawSettings& settings, Frame& frame, bool blank) {
  // Everything is checked before the frame is touched.
  const Points2& P = strokes.points;
  const Eigen::Index np = P.rows(), ns = strokes.colors.rows();
  if (np > kMaxDrawPrimitives)
    throw std::invalid_argument("too many stroke points: " + std::to_string(np) + " (at most " +
                                std::to_string(kMaxDrawPrimitives) + ")");
  if (ns > kMaxDrawPrimitives)
    throw std::invalid_argument("too many strokes: " + std::to_string(ns) + " (at most " + std::to_string(kMaxDrawPrimitives) + ")");
  if (strokes.widths.size() != np)
    throw std::invalid_argument("need one width per point: " + std::to_string(strokes.widths.size()) + " widths for " +
                                std::to_string(np) + " points");
  const std::vector<int>& first = strokes.first;
  if (first.empty()) {
    if (np != 0 || ns != 0)
      throw std::invalid_argument("stroke offsets `first` are missing: need #strokes + 1 = " + std::to_string(ns + 1) +
                                  " of them");
  } else {
    if (static_cast<Eigen::Index>(first.size()) != ns + 1)
      throw std::invalid_argument("need #strokes + 1 offsets: " + std::to_string(first.size()) + " offsets for " +
                                  std::to_string(ns) + " stroke colours");
    if (first.front() != 0) throw std::invalid_argument("stroke offsets must start at 0, got " + std::to_string(first.front()));
    for (std::size_t k = 0; k + 1 < first.size(); ++k)
      if (first[k + 1] < first[k])
        throw std::invalid_argument("stroke offsets must not decrease: first[" + std::to_string(k + 1) + "] = " +
                                    std::to_string(first[k + 1]) + " < first[" + std::to_string(k) + "] = " + std::to_string(first[k]));
    if (first.back() != np)
      throw std::invalid_argument("the last stroke offset must be the point count " + std::to_string(np) + ", got " +
                                  std::to_string(first.back()));
  }
  draw_detail::check_frame(frame);
  const int threads = draw_detail::thread_count(settings);
  for (Eigen::Index i = 0; i < np; ++i) {
    if (!std::isfinite(P(i, 0)) || !std::isfinite(P(i, 1)))
      throw std::invalid_argument("stroke point " + std::to_string(i) + " is not finite");
    const double wi = strokes.widths(i);
    if (!std::isfinite(wi) || wi < 0.0 || wi > kMaxStrokeWidth)
      throw std::invalid_argument("stroke point " + std::to_string(i) + " has width " + std::to_string(wi) +
                                  "; widths must be finite and in [0, 1e4] px");
  }
  for (Eigen::Index k = 0; k < ns; ++k)
    for (int c = 0; c < 4; ++c)
      if (!std::isfinite(strokes.colors(k, c))) throw std::invalid_argument("stroke " + std::to_string(k) + " has a non-finite colour");

  // Visible strokes and their visible segments, in input order. Each stroke writes its
  // segments into its own room in one buffer (its count of segments before culling, a split
  // at 1 px counted as two), so strokes are cut into segments in parallel; the room culled
  // segments leave is not read.
  const int w = frame.width, h = frame.height;
  const auto drawn = [&](Eigen::Index k) {
    const auto col = strokes.colors.row(k);
    return first[k] != first[k + 1] && !(col(0) == 0.0f && col(1) == 0.0f && col(2) == 0.0f && col(3) == 0.0f);
  };
  std::vector<std::size_t> room(static_cast<std::size_t>(ns) + 1, 0);
  for (Eigen::Index k = 0; k < ns; ++k) {
    std::size_t count = 0;
    if (drawn(k)) {
      count = first[k + 1] - first[k] == 1 ? 1 : 0;
      for (int i = first[k]; i + 1 < first[k + 1]; ++i) count += crosses_one_pixel(strokes.widths(i), strokes.widths(i + 1)) ? 2 : 1;
    }
    room[k + 1] = room[k] + count;
  }
  SegmentBuffer segment_buffer(room.back());
  Segment* const segments = segment_buffer.get();
  std::vector<Stroke> cut(static_cast<std::size_t>(ns));
  constexpr std::size_t kCutChunk = 512;
  draw_detail::parallel_ranges(static_cast<std::size_t>(ns), kCutChunk, threads, [&](int, std::size_t k0, std::size_t k1) {
    for (Eigen::Index k = static_cast<Eigen::Index>(k0); k < static_cast<Eigen::Index>(k1); ++k) {
      Stroke& s = cut[static_cast<std::size_t>(k)];
      s.seg_begin = s.seg_end = room[static_cast<std::size_t>(k)];
      if (!drawn(k)) continue;
      const int p0 = first[k], p1 = first[k + 1];
      Segment* out = segments + s.seg_begin;
      if (p1 - p0 == 1) {
        make_segment(P(p0, 0), P(p0, 1), P(p0, 0), P(p0, 1), strokes.widths(p0), strokes.widths(p0), w, h, out);
      } else {
        for (int i = p0; i + 1 < p1; ++i)
          make_segment(P(i, 0), P(i, 1), P(i + 1, 0), P(i + 1, 1), strokes.widths(i), strokes.widths(i + 1), w, h, out);
      }
      s.seg_end = static_cast<std::size_t>(out - segments);
      for (int ch = 0; ch < 4; ++ch) s.color[ch] = strokes.colors(k, ch);
    }
  });
  std::vector<Stroke> visible;
  for (const Stroke& s : cut)
    if (s.seg_begin != s.seg_end) visible.push_back(s);
  std::vector<Stroke>().swap(cut);
  if (visible.empty()) return draw_detail::nothing_to_draw(frame, blank);

  // Bins in stroke order. Per band of tile rows only the tiles under a segment's span there
  // are listed, so a long diagonal stroke is not given every tile of its bounding box. Each
  // stroke's tiles are found once, in parallel (strokes in chunks; a stroke's list does not
  // depend on which thread makes it), then binned in order. A stroke is listed once per tile
  // it touches, as a piece: the run of its segments that touch the tile and their box there,
  // so that a tile reads only those segments of a long stroke.
  const draw_detail::TileGrid grid(w, h, T);
  const std::size_t tiles = static_cast<std::size_t>(grid.count());
  // Each chunk of strokes lists its strokes' pieces in stroke order, in one vector.
  constexpr std::size_t kStrokesPerChunk = 256;
  const int chunks = draw_detail::chunk_count(visible.size(), kStrokesPerChunk);
  std::vector<std::vector<Piece>> chunk_pieces(static_cast<std::size_t>(chunks));
  draw_detail::parallel_ranges(visible.size(), kStrokesPerChunk, threads, [&](int c, std::size_t k0, std::size_t k1) {
    // slot[t]: where tile t's piece of the current stroke is in its list, or −1 (all −1
    // again after each stroke; kept per thread, as a large frame has many tiles).
    thread_local std::vector<int> slot;
    if (slot.size() != tiles) slot.assign(tiles, -1);
    std::vector<Piece>& list = chunk_pieces[static_cast<std::size_t>(c)];
    for (std::size_t k = k0; k < k1; ++k) {
      const std::size_t stroke_first = list.size();
      for (std::size_t g = visible[k].seg_begin; g < visible[k].seg_end; ++g) {
        const Segment& s = segments[g];
        // A box in one band of tile rows, not cut by the frame's top or bottom: that band holds
        // the whole segment, and its span is the box itself (most segments).
        const bool one_band = s.y0 / T == s.y1 / T && s.y0 > 0 && s.y1 < h - 1;
        for (int ty = s.y0 / T; ty <= s.y1 / T; ++ty) {
          const int r0 = std::max(s.y0, ty * T), r1 = std::min(s.y1, ty * T + T - 1);
          std::int64_t c0 = s.x0, c1 = s.x1;
          if (!one_band) {
            double lo, hi;
            if (!band_span(s, segment_reach(s), static_cast<double>(r0 - s.oy) + 0.5, static_cast<double>(r1 - s.oy) + 0.5,
                           lo, hi))
              continue;
            std::int64_t fx, lx;
            centre_range(lo, hi, fx, lx);
            c0 = std::max<std::int64_t>(s.x0, s.ox + fx), c1 = std::min<std::int64_t>(s.x1, s.ox + lx);
          }
          for (std::int64_t tx = c0 / T; c0 <= c1 && tx <= c1 / T; ++tx) {
            const int t = ty * grid.tiles_x + static_cast<int>(tx);
            const int bx0 = static_cast<int>(tx) * T, by0 = ty * T;
            const auto x0 = static_cast<std::uint8_t>(std::max(s.x0, bx0) - bx0);
            const auto x1 = static_cast<std::uint8_t>(std::min(s.x1, bx0 + T - 1) - bx0);
            const auto y0 = static_cast<std::uint8_t>(r0 - by0), y1 = static_cast<std::uint8_t>(r1 - by0);
            // A stroke is composited once per pixel: each tile lists it once, as one piece.
            if (slot[t] < 0) {
              slot[t] = static_cast<int>(list.size());
              list.push_back({static_cast<int>(k), t, static_cast<std::uint32_t>(g), static_cast<std::uint32_t>(g), x0, x1, y0, y1});
              continue;
            }
            Piece& m = list[static_cast<std::size_t>(slot[t])];
            m.seg_last = static_cast<std::uint32_t>(g);  // segments come in order
            m.x0 = std::min(m.x0, x0), m.x1 = std::max(m.x1, x1);
            m.y0 = std::min(m.y0, y0), m.y1 = std::max(m.y1, y1);
          }
        }
      }
      for (std::size_t i = stroke_first; i < list.size(); ++i) slot[list[i].tile] = -1;
    }
  });
  // The pieces laid out tile by tile, each tile's in stroke order (chunks in order, and each
  // chunk's list in stroke order), so that a tile reads its own contiguously.
  draw_detail::TileBins bins;  // first only: the items are the pieces
  bins.first.assign(tiles + 1, 0);
  for (const std::vector<Piece>& list : chunk_pieces)
    for (const Piece& p : list) ++bins.first[static_cast<std::size_t>(p.tile) + 1];
  for (std::size_t t = 0; t + 1 < bins.first.size(); ++t) bins.first[t + 1] += bins.first[t];
  std::vector<Piece> pieces(bins.first.back());
  {
    std::vector<std::size_t> fill(bins.first.begin(), bins.first.end() - 1);
    for (const std::vector<Piece>& list : chunk_pieces)
      for (const Piece& p : list) pieces[fill[static_cast<std::size_t>(p.tile)]++] = p;
  }
  std::vector<std::vector<Piece>>().swap(chunk_pieces);

  // The brightest straight colour of any visible stroke (premultiplied over alpha): with the
  // frame's, it bounds what a closed pixel leaves out (TileLayers::cutoff).
  float brightest_stroke = 0.0f;
  for (const Stroke& v : visible)
    if (v.color[3] > 0.0f)
      for (int ch = 0; ch < 3; ++ch) brightest_stroke = std::max(brightest_stroke, v.color[ch] / v.color[3]);

  // Each tile composites its strokes front to back (the last one first): see TileLayers.
  constexpr std::size_t kPrefetchPieces = 4;
  draw_detail::draw_tiles(frame, grid, bins, threads, blank, [&](int t, int tx0, int tx1, int ty0, int ty1) {
    TileLayers tile(tx0, tx1, ty0, ty1, blank ? &frame : nullptr);
    // A blank tile is cleared: its brightest value is brightest_in_tile's least, 1.
    tile.cutoff = kUnseen / std::max(brightest_stroke, blank ? 1.0f : brightest_in_tile(frame, tx0, tx1, ty0, ty1));
    const std::size_t begin = bins.first[t];
    for (std::size_t k = bins.first[t + 1]; k > begin && tile.open > 0; --k) {
      const Piece& p = pieces[k - 1];
#if defined(__GNUC__)
      // The segments of a piece a few ahead lie anywhere in the segment buffer (stroke order):
      // ask for them now, as waiting for each miss at its turn costs more than drawing it.
      if (k - 1 >= begin + kPrefetchPieces) {
        const char* ahead = reinterpret_cast<const char*>(segments + pieces[k - 1 - kPrefetchPieces].seg_first);
        __builtin_prefetch(ahead);
        __builtin_prefetch(ahead + sizeof(Segment) - 1);
      }
#endif
      const int rx0 = tx0 + p.x0, rx1 = tx0 + p.x1, ry0 = ty0 + p.y0, ry1 = ty0 + p.y1;  // its box in the tile
      if (tile.hidden(rx0, rx1, ry0, ry1)) continue;
      for (std::size_t g = p.seg_first; g <= p.seg_last; ++g)
        segment_coverage(segments[g], tx0, tx1, ty0, ty1, tile.through.data(), tile.rows.data(), tile.cov.data(),
                         tile.touched.data(), tile.full.data());
      tile.gather(visible[static_cast<std::size_t>(p.stroke)].color, ry0, ry1);
    }
    tile.composite_over(frame);
  });
}

}  // namespace livecanvas

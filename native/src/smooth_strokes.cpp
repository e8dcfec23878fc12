#include "livecanvas/smooth_strokes.h"

#include "livecanvas/thread_limit.h"
#include "parallel_tiles.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace livecanvas {

namespace {

constexpr long long kMaxOutputPoints = 50'000'000;
// Strokes per run of the threads: a PAINTERLY frame's 18k strokes in some dozens of runs.
constexpr std::size_t kStrokesPerRun = 512;

void check(const Eigen::Ref<const Points2>& points, const Eigen::Ref<const Eigen::VectorXd>& widths,
           const std::vector<int>& first, int k, int threads) {
  if (k < 1 || k > 10000)
    throw std::invalid_argument("smooth_strokes: samples_per_segment must be in [1, 10000], got " + std::to_string(k));
  if (threads < 0)
    throw std::invalid_argument("smooth_strokes: threads must be >= 0 (0 = all cores), got " + std::to_string(threads));
  if (widths.size() != points.rows())
    throw std::invalid_argument("smooth_strokes: " + std::to_string(widths.size()) + " widths for " +
                                std::to_string(points.rows()) + " points");
  if (first.empty() || first.front() != 0 || first.back() != points.rows())
    throw std::invalid_argument("smooth_strokes: offsets must run from 0 to the number of points (" +
                                std::to_string(points.rows()) + ")");
  long long out = 0;
  for (std::size_t s = 0; s + 1 < first.size(); ++s) {
    const int n = first[s + 1] - first[s];
    if (n < 0) throw std::invalid_argument("smooth_strokes: offsets decrease at stroke " + std::to_string(s));
    if (n > 0) out += static_cast<long long>(n - 1) * k + 1;
  }
  if (out > kMaxOutputPoints)
    throw std::invalid_argument("smooth_strokes: " + std::to_string(out) + " output points (at most 50000000)");
  if (!points.allFinite() || !widths.allFinite())
    throw std::invalid_argument("smooth_strokes: points and widths must be finite");
}

}  // namespace

SmoothedStrokes smooth_strokes(const Eigen::Ref<const Points2>& points, const Eigen::Ref<const Eigen::VectorXd>& widths,
                               const std::vector<int>& first, int samples_per_segment, int threads) {
  const int k = samples_per_segment;
  check(points, widths, first, k, threads);
  SmoothedStrokes out;
  out.first.resize(first.size());
  out.first[0] = 0;
  for (std::size_t s = 0; s + 1 < first.size(); ++s) {
    const int n = first[s + 1] - first[s];
    out.first[s + 1] = out.first[s] + (n > 0 ? (n - 1) * k + 1 : 0);
  }
  out.points.resize(out.first.back(), 2);
  out.widths.resize(out.first.back());
  // Each stroke writes its own rows of the output: runs of strokes on any thread give the same bits.
  const std::size_t strokes = first.size() - 1;
  draw_detail::parallel_ranges(strokes, kStrokesPerRun, threads_for(threads), [&](int, std::size_t s0, std::size_t s1) {
    for (std::size_t s = s0; s < s1; ++s) {
      const int begin = first[s], last = first[s + 1] - 1;
      if (last < begin) continue;
      int q = out.first[s];
      for (int i = begin; i < last; ++i) {
        const int i0 = std::max(i - 1, begin), i2 = i + 1, i3 = std::min(i + 2, last);
        for (int c = 0; c < 2; ++c) {
          const double a = points(i0, c), b = points(i, c), cc = points(i2, c), d = points(i3, c);
          // The terms in core/strokes.py's order, so the two agree to rounding.
          const double c1 = cc - a, c2 = 2 * a - 5 * b + 4 * cc - d, c3 = 3 * b - a - 3 * cc + d;
          for (int m = 0; m < k; ++m) {
            const double t = static_cast<double>(m) / k;
            // At t = 0 this is exactly b (0.5 · 2b): the curve passes through the control points.
            out.points(q + m, c) = 0.5 * (2 * b + c1 * t + c2 * (t * t) + c3 * (t * t * t));
          }
        }
        for (int m = 0; m < k; ++m) {
          const double t = static_cast<double>(m) / k;
          out.widths(q + m) = widths(i) * (1 - t) + widths(i2) * t;
        }
        q += k;
      }
      out.points.row(q) = points.row(last);
      out.widths(q) = widths(last);
    }
  });
  return out;
}

}  // namespace livecanvas

#include "livecanvas/trace_alpha_contours.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>
#include <vector>

namespace livecanvas {
namespace {

// Grid with a border of empty pixels so that every contour closes.
struct Padded {
  const AlphaImage& a;
  int h, w;
  float at(int r, int c) const {  // r, c in padded coordinates
    if (r <= 0 || c <= 0 || r > h || c > w) return 0.0f;
    return a(r - 1, c - 1);
  }
};

}  // namespace

Region trace_alpha_contours(const AlphaImage& alpha, float threshold) {
  if (!(threshold > 0.0f && threshold <= 1.0f)) throw std::invalid_argument("alpha threshold must be in (0, 1]");
  if (alpha.rows() == 0 || alpha.cols() == 0) throw std::invalid_argument("the image has no pixels");
  for (Eigen::Index k = 0; k < alpha.size(); ++k)
    if (!std::isfinite(alpha.data()[k])) throw std::invalid_argument("the image's alpha has non-finite values");
  const Padded g{alpha, static_cast<int>(alpha.rows()), static_cast<int>(alpha.cols())};
  const int rows = g.h + 2, cols = g.w + 2;  // padded pixel grid
  // Crossing points live on grid edges between two pixel centres; key them by edge id:
  // horizontal edge (r, c)-(r, c+1) → 2 * (r * cols + c), vertical (r, c)-(r+1, c) → that + 1.
  auto hkey = [&](int r, int c) { return 2LL * (static_cast<long long>(r) * cols + c); };
  auto vkey = [&](int r, int c) { return 2LL * (static_cast<long long>(r) * cols + c) + 1; };
  auto crossing = [&](long long key) {
    const long long cell = key / 2;
    const int r = static_cast<int>(cell / cols), c = static_cast<int>(cell % cols);
    const int r2 = (key & 1) ? r + 1 : r, c2 = (key & 1) ? c : c + 1;
    const float v0 = g.at(r, c), v1 = g.at(r2, c2);
    double t = (threshold - v0) / static_cast<double>(v1 - v0);
    t = std::min(std::max(t, 1e-4), 1.0 - 1e-4);  // never exactly on a pixel centre
    // Padded pixel (r, c) is centred at (c - 0.5, r - 0.5) in image pixel units.
    return Eigen::RowVector2d(c - 0.5 + t * (c2 - c), r - 0.5 + t * (r2 - r));
  };
  std::unordered_map<long long, long long> next;  // segment from crossing → crossing
  for (int r = 0; r + 1 < rows; ++r) {
    for (int c = 0; c + 1 < cols; ++c) {
      const float v00 = g.at(r, c), v01 = g.at(r, c + 1), v11 = g.at(r + 1, c + 1), v10 = g.at(r + 1, c);
      const int code = (v00 >= threshold) | (v01 >= threshold) << 1 | (v11 >= threshold) << 2 | (v10 >= threshold) << 3;
      if (code == 0 || code == 15) continue;
      // Cell edges: bottom (r row, 00–01), right (01–11), top (r+1 row, 10–11), left (00–10).
      const long long B = hkey(r, c), R = vkey(r, c + 1), T = hkey(r + 1, c), L = vkey(r, c);
      // Every segment keeps the inside on its right; what matters is that all cases agree.
      auto link = [&](long long from, long long to) { next[from] = to; };
      const bool centre_in = (v00 + v01 + v11 + v10) * 0.25f >= threshold;
      switch (code) {
        case 1: link(L, B); break;
        case 2: link(B, R); break;
        case 3: link(L, R); break;
        case 4: link(R, T); break;
        case 5:
          if (centre_in) { link(L, T); link(R, B); } else { link(L, B); link(R, T); }
          break;
        case 6: link(B, T); break;
        case 7: link(L, T); break;
        case 8: link(T, L); break;
        case 9: link(T, B); break;
        case 10:
          if (centre_in) { link(B, L); link(T, R); } else { link(B, R); link(T, L); }
          break;
        case 11: link(T, R); break;
        case 12: link(R, L); break;
        case 13: link(R, B); break;
        case 14: link(B, L); break;
      }
    }
  }
  // Chain segments into loops, starting from the smallest unused key for determinism.
  std::vector<long long> keys;
  keys.reserve(next.size());
  for (const auto& kv : next) keys.push_back(kv.first);
  std::sort(keys.begin(), keys.end());
  std::unordered_map<long long, bool> used;
  Region loops;
  for (long long start : keys) {
    if (used[start]) continue;
    std::vector<Eigen::RowVector2d> pts;
    long long k = start;
    do {
      used[k] = true;
      pts.push_back(crossing(k));
      k = next.at(k);
    } while (k != start);
    Loop loop(static_cast<Eigen::Index>(pts.size()), 2);
    for (std::size_t i = 0; i < pts.size(); ++i) loop.row(i) = pts[i];
    loops.push_back(std::move(loop));
  }
  return loops;
}

namespace {

void douglas_peucker(const Loop& loop, Eigen::Index first, Eigen::Index last, double tol2, std::vector<char>& keep) {
  const Eigen::Index n = loop.rows();
  const Eigen::RowVector2d a = loop.row(first % n), b = loop.row(last % n);
  const Eigen::RowVector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  double worst = -1.0;
  Eigen::Index worst_i = -1;
  for (Eigen::Index i = first + 1; i < last; ++i) {
    const Eigen::RowVector2d p = loop.row(i % n);
    double d2;
    if (len2 == 0.0) {
      d2 = (p - a).squaredNorm();
    } else {
      const double t = std::min(1.0, std::max(0.0, (p - a).dot(ab) / len2));
      d2 = (p - (a + t * ab)).squaredNorm();
    }
    if (d2 > worst) {
      worst = d2;
      worst_i = i;
    }
  }
  if (worst_i < 0 || worst <= tol2) return;
  keep[worst_i % n] = 1;
  douglas_peucker(loop, first, worst_i, tol2, keep);
  douglas_peucker(loop, worst_i, last, tol2, keep);
}

}  // namespace

Loop simplify_loop(const Loop& loop, double tolerance) {
  if (!(tolerance >= 0.0) || !std::isfinite(tolerance)) throw std::invalid_argument("simplify tolerance must be >= 0");
  const Eigen::Index n = loop.rows();
  if (n <= 3) return loop;
  // Anchor the loop at point 0 and the point farthest from it, then simplify both halves.
  Eigen::Index far = 0;
  (loop.rowwise() - loop.row(0)).rowwise().squaredNorm().maxCoeff(&far);
  std::vector<char> keep(n, 0);
  keep[0] = keep[far] = 1;
  douglas_peucker(loop, 0, far, tolerance * tolerance, keep);
  douglas_peucker(loop, far, n, tolerance * tolerance, keep);
  Eigen::Index count = 0;
  for (char k : keep) count += k;
  Loop out(count, 2);
  for (Eigen::Index i = 0, j = 0; i < n; ++i)
    if (keep[i]) out.row(j++) = loop.row(i);
  return out;
}

}  // namespace livecanvas

#include "livecanvas/resample_loop.h"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace livecanvas {

Loop resample_loop(const Loop& loop, double max_edge_length) {
  if (!(max_edge_length > 0.0) || !std::isfinite(max_edge_length)) {
    throw std::invalid_argument("resample_loop: max_edge_length must be positive and finite");
  }
  const Eigen::Index n = loop.rows();
  std::vector<double> xs, ys;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index j = (i + 1) % n;
    const double dx = loop(j, 0) - loop(i, 0), dy = loop(j, 1) - loop(i, 1);
    const double length = std::hypot(dx, dy);
    const long pieces = std::max(1L, static_cast<long>(std::ceil(length / max_edge_length - 1e-9)));
    for (long k = 0; k < pieces; ++k) {
      const double t = static_cast<double>(k) / static_cast<double>(pieces);
      xs.push_back(loop(i, 0) + t * dx);
      ys.push_back(loop(i, 1) + t * dy);
    }
  }
  Loop out(static_cast<Eigen::Index>(xs.size()), 2);
  for (std::size_t k = 0; k < xs.size(); ++k) out.row(k) << xs[k], ys[k];
  return out;
}

Loop resample_loop_uniform(const Loop& loop, double edge_length, double corner_degrees) {
  if (!(edge_length > 0.0) || !std::isfinite(edge_length)) {
    throw std::invalid_argument("resample_loop_uniform: edge_length must be positive and finite");
  }
  const Eigen::Index n = loop.rows();
  const double cos_limit = std::cos(corner_degrees * M_PI / 180.0);
  std::vector<Eigen::Index> corners;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::RowVector2d in = loop.row(i) - loop.row((i + n - 1) % n);
    const Eigen::RowVector2d out = loop.row((i + 1) % n) - loop.row(i);
    if (in.dot(out) < cos_limit * in.norm() * out.norm()) corners.push_back(i);
  }
  if (corners.empty()) corners.push_back(0);  // a smooth loop: start anywhere, deterministically
  std::vector<double> xs, ys;
  for (std::size_t c = 0; c < corners.size(); ++c) {
    // The chain from this corner to the next (wrapping; a single corner spans the whole loop).
    const Eigen::Index first = corners[c];
    const Eigen::Index count = ((corners[(c + 1) % corners.size()] - first + n - 1) % n) + 1;
    std::vector<double> along{0.0};
    for (Eigen::Index k = 0; k < count; ++k)
      along.push_back(along.back() + (loop.row((first + k + 1) % n) - loop.row((first + k) % n)).norm());
    long pieces = std::max(1L, std::lround(along.back() / edge_length));
    if (corners.size() == 1) pieces = std::max(3L, pieces);
    if (corners.size() == 2) pieces = std::max(2L, pieces);
    Eigen::Index k = 0;
    for (long p = 0; p < pieces; ++p) {
      const double target = along.back() * static_cast<double>(p) / static_cast<double>(pieces);
      while (k + 1 < count && along[k + 1] <= target) ++k;
      const Eigen::RowVector2d a = loop.row((first + k) % n), b = loop.row((first + k + 1) % n);
      const double span = along[k + 1] - along[k];
      const double t = span > 0.0 ? (target - along[k]) / span : 0.0;
      const Eigen::RowVector2d q = p == 0 ? a : Eigen::RowVector2d(a + t * (b - a));
      xs.push_back(q(0));
      ys.push_back(q(1));
    }
  }
  Loop out(static_cast<Eigen::Index>(xs.size()), 2);
  for (std::size_t k = 0; k < xs.size(); ++k) out.row(k) << xs[k], ys[k];
  return out;
}

}  // namespace livecanvas

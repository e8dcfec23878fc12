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

}  // namespace livecanvas

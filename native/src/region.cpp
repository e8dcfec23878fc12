#include "livecanvas/region.h"

namespace livecanvas {

double signed_area(const Loop& loop) {
  const Eigen::Index n = loop.rows();
  if (n < 3) return 0.0;
  // Relative to the first point: keeps precision for regions far from the origin.
  const double ox = loop(0, 0), oy = loop(0, 1);
  double twice = 0.0;
  for (Eigen::Index i = 1; i + 1 < n; ++i) {
    twice += (loop(i, 0) - ox) * (loop(i + 1, 1) - oy) - (loop(i + 1, 0) - ox) * (loop(i, 1) - oy);
  }
  return 0.5 * twice;
}

}  // namespace livecanvas

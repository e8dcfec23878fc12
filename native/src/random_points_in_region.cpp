#include "livecanvas/random_points_in_region.h"

#include "constrained_triangles_inside.h"
#include "livecanvas/deterministic_random.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace livecanvas {

Loop random_points_in_region(const Region& region, std::int64_t count, std::uint64_t seed) {
  if (count < 0) throw std::invalid_argument("random_points_in_region: count must be >= 0");
  // Step 1: triangulate the polygon's own points (constrained, so holes stay empty).
  Eigen::Index total = 0;
  for (const Loop& loop : region) total += loop.rows();
  Points2 points(total, 2);
  Segments segments(total, 2);
  Eigen::Index row = 0;
  for (const Loop& loop : region) {
    for (Eigen::Index i = 0; i < loop.rows(); ++i) {
      points.row(row + i) = loop.row(i);
      segments.row(row + i) << static_cast<int>(row + i), static_cast<int>(row + (i + 1) % loop.rows());
    }
    row += loop.rows();
  }
  const Triangles tris = constrained_triangles_inside(points, segments);
  if (tris.rows() == 0) throw std::invalid_argument("random_points_in_region: the region has no area");
  // Step 2–3: cumulative areas A_i.
  std::vector<double> cumulative(tris.rows());
  double sum = 0.0;
  for (Eigen::Index t = 0; t < tris.rows(); ++t) {
    const Eigen::RowVector2d a = points.row(tris(t, 0)), b = points.row(tris(t, 1)), c = points.row(tris(t, 2));
    sum += 0.5 * std::abs((b - a)(0) * (c - a)(1) - (b - a)(1) * (c - a)(0));
    cumulative[t] = sum;
  }
  // Steps 4–7: pick a triangle by area, then a point in it by eq. 3.1–3.2.
  DeterministicRandom random(seed);
  Loop out(count, 2);
  for (std::int64_t i = 0; i < count; ++i) {
    const double n = random.uniform() * sum;
    const auto j = std::min<std::ptrdiff_t>(
        std::lower_bound(cumulative.begin(), cumulative.end(), n) - cumulative.begin(),
        static_cast<std::ptrdiff_t>(cumulative.size()) - 1);
    double u = random.uniform(), v = random.uniform();
    if (u + v > 1.0) {
      u = 1.0 - u;
      v = 1.0 - v;
    }
    const Eigen::RowVector2d v0 = points.row(tris(j, 0)), v1 = points.row(tris(j, 1)), v2 = points.row(tris(j, 2));
    out.row(i) = v0 + u * (v1 - v0) + v * (v2 - v0);
  }
  return out;
}

}  // namespace livecanvas

#include "livecanvas/oriented_region.h"

namespace livecanvas {
namespace {

// Even-odd point-in-polygon test; the point is known not to lie on the loop.
bool inside(const Loop& loop, double x, double y) {
  bool in = false;
  const Eigen::Index n = loop.rows();
  for (Eigen::Index i = 0, j = n - 1; i < n; j = i++) {
    const double xi = loop(i, 0), yi = loop(i, 1), xj = loop(j, 0), yj = loop(j, 1);
    if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) in = !in;
  }
  return in;
}

}  // namespace

Region oriented_region(const Region& region, std::vector<int>* depth_out) {
  Region oriented = region;
  std::vector<int> depth(region.size(), 0);
  for (std::size_t a = 0; a < region.size(); ++a) {
    // Loops are disjoint, so any one point of a tells whether a lies inside b.
    for (std::size_t b = 0; b < region.size(); ++b) {
      if (a != b && inside(region[b], region[a](0, 0), region[a](0, 1))) ++depth[a];
    }
    const bool hole = depth[a] % 2 == 1;
    const double area = signed_area(region[a]);
    if ((area > 0) == hole) oriented[a] = region[a].colwise().reverse();
  }
  if (depth_out) *depth_out = depth;
  return oriented;
}

double region_area(const Region& region) {
  double area = 0.0;
  for (const Loop& loop : oriented_region(region)) area += signed_area(loop);
  return area;
}

}  // namespace livecanvas

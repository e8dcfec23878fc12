#include "livecanvas/triangle_quality.h"

#include <algorithm>
#include <cmath>

namespace livecanvas {

double min_angle_degrees(const Points2& V,
                         const Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>& F) {
  double smallest = 180.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::RowVector2d p = V.row(F(f, k));
      const Eigen::RowVector2d u = V.row(F(f, (k + 1) % 3)) - p, w = V.row(F(f, (k + 2) % 3)) - p;
      // atan2 of |cross| and dot is accurate for tiny and near-straight angles alike.
      const double angle = std::atan2(std::abs(u(0) * w(1) - u(1) * w(0)), u.dot(w));
      smallest = std::min(smallest, angle * 180.0 / M_PI);
    }
  }
  return F.rows() ? smallest : 0.0;
}

double total_area(const Points2& V,
                  const Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>& F) {
  double area = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::RowVector2d a = V.row(F(f, 0));
    const Eigen::RowVector2d u = V.row(F(f, 1)) - a, w = V.row(F(f, 2)) - a;
    area += 0.5 * std::abs(u(0) * w(1) - u(1) * w(0));
  }
  return area;
}

}  // namespace livecanvas

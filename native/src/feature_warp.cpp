#include "livecanvas/feature_warp.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace livecanvas {

void feature_warp_precompute(const Points2& V, const Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>& lines,
                             const FeatureWarpParameters& parameters, FeatureWarpData& data) {
  if (lines.rows() == 0) throw std::invalid_argument("feature warp: no feature lines");
  if (!(parameters.a > 0.0) || !std::isfinite(parameters.b) || !std::isfinite(parameters.p) || parameters.b < 0.0) {
    throw std::invalid_argument("feature warp: need a > 0, b >= 0 and a finite p");
  }
  for (Eigen::Index l = 0; l < lines.rows(); ++l) {
    if (!lines.row(l).allFinite()) throw std::invalid_argument("feature line " + std::to_string(l) + " is not finite");
    if (lines(l, 0) == lines(l, 2) && lines(l, 1) == lines(l, 3))
      throw std::invalid_argument("feature line " + std::to_string(l) + " has zero length (its two handles coincide)");
  }
  data.rest = V;
  data.lines = lines;
  data.parameters = parameters;
}

void feature_warp_solve(const FeatureWarpData& data, const Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>& targets,
                        Points2& U) {
  const Eigen::Index L = data.lines.rows();
  if (targets.rows() != L) throw std::invalid_argument("feature warp: need " + std::to_string(L) + " target lines");
  if (!targets.allFinite()) throw std::invalid_argument("feature warp: a target line is not finite");
  const auto perp = [](const Eigen::RowVector2d& v) { return Eigen::RowVector2d(-v(1), v(0)); };
  const double a = data.parameters.a, b = data.parameters.b, p = data.parameters.p;
  U.resize(data.rest.rows(), 2);
  for (Eigen::Index i = 0; i < data.rest.rows(); ++i) {
    const Eigen::RowVector2d xs = data.rest.row(i);
    Eigen::RowVector2d dsum(0.0, 0.0);
    double wsum = 0.0;
    for (Eigen::Index l = 0; l < L; ++l) {
      const Eigen::RowVector2d ps = data.lines.block<1, 2>(l, 0), qs = data.lines.block<1, 2>(l, 2);
      const Eigen::RowVector2d pd = targets.block<1, 2>(l, 0), qd = targets.block<1, 2>(l, 2);
      const Eigen::RowVector2d es = qs - ps, ed = qd - pd;
      const double length2 = es.squaredNorm();
      const double u = (xs - ps).dot(es) / length2;            // eq. 3.7
      const double v = (xs - ps).dot(perp(es)) / std::sqrt(length2);
      const double ed_length = ed.norm();
      const double across = data.parameters.uniform_scale ? v / std::sqrt(length2) : v / ed_length;
      const Eigen::RowVector2d xd = ed_length > 0.0 ? Eigen::RowVector2d(pd + u * ed + across * perp(ed)) : pd;  // eq. 3.6
      const double dist = u < 0.0 ? (xs - ps).norm() : u > 1.0 ? (xs - qs).norm() : std::abs(v);
      const double weight = std::pow(std::pow(std::sqrt(length2), p) / (a + dist), b);  // eq. 3.8
      dsum += weight * (xd - xs);
      wsum += weight;
    }
    U.row(i) = xs + dsum / wsum;
  }
}

}  // namespace livecanvas

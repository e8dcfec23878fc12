#include "livecanvas/inverted_triangles.h"

#include "check_mesh.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace livecanvas {
namespace {

double twice_signed_area(const Points2& P, const Triangles3& F, Eigen::Index t) {
  const double ax = P(F(t, 0), 0), ay = P(F(t, 0), 1);
  return (P(F(t, 1), 0) - ax) * (P(F(t, 2), 1) - ay) - (P(F(t, 1), 1) - ay) * (P(F(t, 2), 0) - ax);
}

void check_sizes(const Points2& V, const Points2& U) {
  if (V.rows() != U.rows())
    throw std::invalid_argument("inverted triangles: " + std::to_string(V.rows()) + " rest vertices but " +
                                std::to_string(U.rows()) + " deformed ones");
}

// Calls visit(t, ratio) for every triangle of non-zero rest area.
template <typename Visit>
void for_each_ratio(const RestAreas& rest, const Points2& U, const Triangles3& F, Visit visit) {
  if (U.rows() != rest.vertex_count || F.rows() != rest.twice.size())
    throw std::invalid_argument("inverted triangles: the deformed mesh (" + std::to_string(U.rows()) + " vertices, " +
                                std::to_string(F.rows()) + " triangles) is not the rest mesh (" +
                                std::to_string(rest.vertex_count) + ", " + std::to_string(rest.twice.size()) + ")");
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    if (rest.twice(t) != 0.0) visit(t, twice_signed_area(U, F, t) / rest.twice(t));
}

template <typename Visit>
void for_each_ratio(const Points2& V, const Points2& U, const Triangles3& F, Visit visit) {
  check_sizes(V, U);
  for_each_ratio(rest_areas(V, F), U, F, visit);
}

void check_fraction(double min_fraction) {
  if (!(min_fraction < 1.0))  // also refuses NaN
    throw std::invalid_argument("inverted triangles: min_fraction must be below 1 (the rest area ratio)");
}

}  // namespace

RestAreas rest_areas(const Points2& V, const Triangles3& F) {
  mesh_detail::check_triangles(V.rows(), F, "inverted triangles");
  RestAreas out;
  out.vertex_count = V.rows();
  out.twice = Eigen::VectorXd::Zero(F.rows());
  if (V.rows() == 0) return out;
  // Zero is judged relative to the mesh's size, so that a rest sliver of rounding noise is not
  // given an orientation (as arap_precompute judges it).
  const double extent = (V.colwise().maxCoeff() - V.colwise().minCoeff()).maxCoeff();
  const double zero = 1e-14 * extent * extent;
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const double twice = twice_signed_area(V, F, t);
    if (std::abs(twice) > zero) out.twice(t) = twice;
  }
  return out;
}

int count_inverted_triangles(const RestAreas& rest, const Points2& U, const Triangles3& F, double min_fraction) {
  check_fraction(min_fraction);
  int count = 0;
  for_each_ratio(rest, U, F, [&](Eigen::Index, double ratio) { count += !(ratio > min_fraction); });
  return count;
}

std::vector<int> inverted_triangles(const Points2& V, const Points2& U, const Triangles3& F, double min_fraction) {
  check_fraction(min_fraction);
  std::vector<int> out;
  for_each_ratio(V, U, F, [&](Eigen::Index t, double ratio) {
    // !(ratio > ·) also counts a NaN position: a broken solve is not a good triangle.
    if (!(ratio > min_fraction)) out.push_back(static_cast<int>(t));
  });
  return out;
}

int count_inverted_triangles(const Points2& V, const Points2& U, const Triangles3& F, double min_fraction) {
  check_fraction(min_fraction);
  check_sizes(V, U);
  return count_inverted_triangles(rest_areas(V, F), U, F, min_fraction);
}

double smallest_area_ratio(const Points2& V, const Points2& U, const Triangles3& F) {
  double smallest = 1.0;
  bool any = false;
  for_each_ratio(V, U, F, [&](Eigen::Index, double ratio) {
    smallest = any ? std::min(smallest, ratio) : ratio;
    any = true;
  });
  return smallest;
}

}  // namespace livecanvas

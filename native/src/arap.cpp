#include "livecanvas/arap.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace livecanvas {
namespace {

using Sparse = Eigen::SparseMatrix<double>;
using Triplet = Eigen::Triplet<double>;

// Relative coordinates of v2 in the frame of edge v0 → v1 (eq. 3.9), ⊥ = 90° anti-clockwise.
Eigen::Vector2d relative(const Eigen::Vector2d& v0, const Eigen::Vector2d& v1, const Eigen::Vector2d& v2) {
  const Eigen::Vector2d e = v1 - v0, d = v2 - v0, perp(-e(1), e(0));
  return Eigen::Vector2d(d.dot(e), d.dot(perp)) / e.squaredNorm();
}

void factor(const Sparse& m, std::shared_ptr<Eigen::SimplicialLDLT<Sparse>>& out, const char* step) {
  out = std::make_shared<Eigen::SimplicialLDLT<Sparse>>(m);
  bool ok = out->info() == Eigen::Success;
  if (ok) {
    // A semi-definite G' factors "successfully" with zero pivots; those mean a part of the mesh
    // that no handle holds in place.
    const Eigen::VectorXd d = out->vectorD();
    ok = d.size() == 0 || d.minCoeff() > 1e-12 * std::max(1.0, d.cwiseAbs().maxCoeff());
  }
  if (!ok) {
    throw std::invalid_argument(std::string("ARAP ") + step +
                                ": part of the mesh is not held by any handle (each separate piece of the mesh "
                                "needs a handle, and a piece needs two handle vertices to fix its rotation)");
  }
}

}  // namespace

void arap_precompute(const Vertices2& V, const Triangles3& F, const std::vector<int>& constrained, ArapData& data) {
  const int n = static_cast<int>(V.rows());
  if (!V.allFinite()) throw std::invalid_argument("ARAP: a rest vertex is not finite");
  for (Eigen::Index i = 0; i < F.size(); ++i)
    if (F.data()[i] < 0 || F.data()[i] >= n) throw std::invalid_argument("ARAP: a triangle names a vertex out of range");
  data = ArapData();
  data.vertex_count = n;
  data.constrained = constrained;
  data.free_of.assign(n, 0);
  for (int c : constrained) data.free_of[c] = -1;
  int m = 0;
  for (int i = 0; i < n; ++i)
    if (data.free_of[i] >= 0) data.free_of[i] = m++;
  std::vector<int> constrained_of(n, -1);
  for (std::size_t k = 0; k < constrained.size(); ++k) constrained_of[constrained[k]] = static_cast<int>(k);
  const int c = static_cast<int>(constrained.size());

  // Keep triangles with area; zero-area ones have no shape to preserve.
  const double extent = (V.colwise().maxCoeff() - V.colwise().minCoeff()).maxCoeff();
  std::vector<int> kept;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector2d a = V.row(F(f, 0)), b = V.row(F(f, 1)), d = V.row(F(f, 2));
    const double cross = (b - a)(0) * (d - a)(1) - (b - a)(1) * (d - a)(0);
    if (std::abs(cross) > 1e-14 * extent * extent) kept.push_back(static_cast<int>(f));
  }
  data.skipped_degenerate = static_cast<int>(F.rows()) - static_cast<int>(kept.size());
  data.triangles.resize(kept.size(), 3);
  for (std::size_t k = 0; k < kept.size(); ++k) data.triangles.row(k) = F.row(kept[k]);
  const Triangles3& T = data.triangles;
  const int t_count = static_cast<int>(T.rows());

  // Step 1. Each (triangle, corner) gives a 2-row residual r = v2 − (1−x01)v0 − x01 v1 − y01⊥(v1 − v0),
  // linear in the interleaved coordinates; split into free (A_f) and constrained (A_c) columns.
  std::vector<Triplet> af, ac;
  int row = 0;
  auto put = [&](int r, int vertex, int axis, double value) {
    if (data.free_of[vertex] >= 0) af.emplace_back(r, 2 * data.free_of[vertex] + axis, value);
    else ac.emplace_back(r, 2 * constrained_of[vertex] + axis, value);
  };
  for (int t = 0; t < t_count; ++t) {
    for (int k = 0; k < 3; ++k) {
      const int i0 = T(t, k), i1 = T(t, (k + 1) % 3), i2 = T(t, (k + 2) % 3);
      const Eigen::Vector2d r = relative(V.row(i0), V.row(i1), V.row(i2));
      const double x = r(0), y = r(1);
      // x row: v2x − (1−x)v0x − x v1x + y v1y − y v0y
      put(row, i2, 0, 1.0);
      put(row, i0, 0, -(1.0 - x));
      put(row, i1, 0, -x);
      put(row, i1, 1, y);
      put(row, i0, 1, -y);
      // y row: v2y − (1−x)v0y − x v1y − y v1x + y v0x
      put(row + 1, i2, 1, 1.0);
      put(row + 1, i0, 1, -(1.0 - x));
      put(row + 1, i1, 1, -x);
      put(row + 1, i1, 0, -y);
      put(row + 1, i0, 0, y);
      row += 2;
    }
  }
  Sparse A_f(row, 2 * m), A_c(row, 2 * c);
  A_f.setFromTriplets(af.begin(), af.end());
  A_c.setFromTriplets(ac.begin(), ac.end());
  const Sparse A_ft = A_f.transpose();
  factor(Sparse(A_ft * A_f), data.step1, "step 1");
  data.step1_b = A_ft * A_c;

  // Step 2a. The fit (eq. 3.19–3.21): v0f = w0..1, v1f = w2..3, v2f = (1−x)v0f + x v1f + y⊥(v1f − v0f).
  data.fit.resize(t_count);
  data.rel.resize(t_count, 2);
  data.rest_length.resize(t_count);
  for (int t = 0; t < t_count; ++t) {
    const Eigen::Vector2d r = relative(V.row(T(t, 0)), V.row(T(t, 1)), V.row(T(t, 2)));
    const double x = r(0), y = r(1);
    Eigen::Matrix<double, 6, 4> M;
    M << 1, 0, 0, 0,
         0, 1, 0, 0,
         0, 0, 1, 0,
         0, 0, 0, 1,
         1 - x, y, x, -y,
         -y, 1 - x, y, x;
    const Eigen::Matrix4d normal = M.transpose() * M;
    data.fit[t] = normal.inverse() * M.transpose();
    data.rel.row(t) << x, y;
    data.rest_length(t) = (V.row(T(t, 1)) - V.row(T(t, 0))).norm();
  }

  // Step 2b. Edge-vector least squares (eq. 3.22–3.26), one scalar system for x and for y.
  std::vector<Triplet> lf, lc;
  for (int t = 0; t < t_count; ++t) {
    for (int k = 0; k < 3; ++k) {
      const int r = 3 * t + k, i = T(t, k), j = T(t, (k + 1) % 3);
      for (auto [vertex, sign] : {std::pair<int, double>{i, 1.0}, {j, -1.0}}) {
        if (data.free_of[vertex] >= 0) lf.emplace_back(r, data.free_of[vertex], sign);
        else lc.emplace_back(r, constrained_of[vertex], sign);
      }
    }
  }
  Sparse L_f(3 * t_count, m), L_c(3 * t_count, c);
  L_f.setFromTriplets(lf.begin(), lf.end());
  L_c.setFromTriplets(lc.begin(), lc.end());
  data.edge_free_t = L_f.transpose();
  factor(Sparse(data.edge_free_t * L_f), data.step2, "step 2");
  data.edge_constrained_t_d = data.edge_free_t * L_c;
}

void arap_solve_scale_free(const ArapData& data, const Vertices2& targets, Vertices2& U) {
  if (targets.rows() != static_cast<Eigen::Index>(data.constrained.size()))
    throw std::invalid_argument("ARAP: need " + std::to_string(data.constrained.size()) + " targets, got " + std::to_string(targets.rows()));
  if (!targets.allFinite()) throw std::invalid_argument("ARAP: a target is not finite");
  const Eigen::Map<const Eigen::VectorXd> cvec(targets.data(), targets.size());  // interleaved x, y
  const Eigen::VectorXd f = data.step1->solve(-(data.step1_b * cvec));
  U.resize(data.vertex_count, 2);
  for (int i = 0; i < data.vertex_count; ++i) {
    const int k = data.free_of[i];
    if (k >= 0) U.row(i) << f(2 * k), f(2 * k + 1);
  }
  for (std::size_t k = 0; k < data.constrained.size(); ++k) U.row(data.constrained[k]) = targets.row(k);
}

void arap_solve(const ArapData& data, const Vertices2& targets, Vertices2& U) {
  Vertices2 mid;
  arap_solve_scale_free(data, targets, mid);
  const Triangles3& T = data.triangles;
  const Eigen::Index t_count = T.rows();
  Eigen::MatrixXd edges(3 * t_count, 2);  // fitted, rescaled edge vectors
  for (Eigen::Index t = 0; t < t_count; ++t) {
    Eigen::Matrix<double, 6, 1> v;
    v << mid(T(t, 0), 0), mid(T(t, 0), 1), mid(T(t, 1), 0), mid(T(t, 1), 1), mid(T(t, 2), 0), mid(T(t, 2), 1);
    const Eigen::Vector4d w = data.fit[t] * v;
    const double x = data.rel(t, 0), y = data.rel(t, 1);
    Eigen::Vector2d p[3];
    p[0] << w(0), w(1);
    p[1] << w(2), w(3);
    const Eigen::Vector2d e = p[1] - p[0];
    p[2] = p[0] + x * e + y * Eigen::Vector2d(-e(1), e(0));
    // Congruent to the rest triangle: scale about the centroid to the rest edge length.
    const double length = e.norm();
    const double s = length > 0.0 ? data.rest_length(t) / length : 1.0;
    for (int k = 0; k < 3; ++k) edges.row(3 * t + k) = (s * (p[k] - p[(k + 1) % 3])).transpose();
  }
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>> c(targets.data(), targets.rows(), 2);
  U = mid;
  for (int axis = 0; axis < 2; ++axis) {
    const Eigen::VectorXd rhs = data.edge_free_t * edges.col(axis) - data.edge_constrained_t_d * c.col(axis);
    const Eigen::VectorXd f = data.step2->solve(rhs);
    for (int i = 0; i < data.vertex_count; ++i)
      if (data.free_of[i] >= 0) U(i, axis) = f(data.free_of[i]);
  }
}

}  // namespace livecanvas

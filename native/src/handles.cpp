#include "livecanvas/handles.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <string>

namespace livecanvas {

HandleLayout layout_handles(const Points2& V, const HandleSets& handles) {
  if (handles.empty()) throw std::invalid_argument("no handles");
  HandleLayout layout;
  std::vector<int> owner(V.rows(), -1);
  layout.first.push_back(0);
  for (int h = 0; h < static_cast<int>(handles.size()); ++h) {
    if (handles[h].empty()) throw std::invalid_argument("handle " + std::to_string(h) + " has no vertices");
    for (int v : handles[h]) {
      if (v < 0 || v >= V.rows()) {
        throw std::invalid_argument("handle " + std::to_string(h) + " names vertex " + std::to_string(v) +
                                    ", but the mesh has " + std::to_string(V.rows()) + " vertices");
      }
      if (owner[v] != -1) {
        throw std::invalid_argument(owner[v] == h ? "handle " + std::to_string(h) + " lists vertex " + std::to_string(v) + " twice"
                                                  : "vertex " + std::to_string(v) + " is in two handles (" +
                                                        std::to_string(owner[v]) + " and " + std::to_string(h) + ")");
      }
      owner[v] = h;
      layout.constrained.push_back(v);
      layout.handle_of.push_back(h);
    }
    layout.first.push_back(static_cast<int>(layout.constrained.size()));
  }
  if (handles.size() > 1) {
    bool all_same = true;
    const Eigen::RowVector2d p0 = V.row(layout.constrained[0]);
    for (int v : layout.constrained) all_same = all_same && (V.row(v) - p0).norm() == 0.0;
    if (all_same) throw std::invalid_argument("all handles are at the same point; move them apart");
  }
  return layout;
}

Points2 handle_targets(const Points2& V, const HandleLayout& layout, const HandleTransforms& transforms) {
  const int h_count = static_cast<int>(layout.first.size()) - 1;
  if (transforms.rows() != 2 * h_count) {
    throw std::invalid_argument("need one 2x3 transform per handle (" + std::to_string(h_count) + "), got " +
                                std::to_string(transforms.rows() / 2));
  }
  if (!transforms.allFinite()) throw std::invalid_argument("a handle transform is not finite");
  Points2 targets(layout.constrained.size(), 2);
  for (std::size_t k = 0; k < layout.constrained.size(); ++k) {
    const auto T = transforms.middleRows<2>(2 * layout.handle_of[k]);
    const Eigen::Vector2d p = V.row(layout.constrained[k]).transpose();
    targets.row(k) = (T.leftCols<2>() * p + T.col(2)).transpose();
  }
  return targets;
}

Eigen::Matrix<double, 2, 3> fit_affine(const Points2& rest, const Points2& targets) {
  Eigen::Matrix<double, 2, 3> T = Eigen::Matrix<double, 2, 3>::Zero();
  const Eigen::RowVector2d xm = rest.colwise().mean(), ym = targets.colwise().mean();
  const Points2 x = rest.rowwise() - xm, y = targets.rowwise() - ym;
  const Eigen::Matrix2d xx = x.transpose() * x;
  Eigen::Matrix2d A = Eigen::Matrix2d::Identity();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(xx);
  const double big = eig.eigenvalues()(1), small = eig.eigenvalues()(0);
  if (rest.rows() >= 3 && small > 1e-12 * big) {
    A = (y.transpose() * x) * xx.inverse();  // full affine
  } else if (big > 0.0) {
    // Similarity, as a complex number z = Σ conj(x) y / Σ |x|²: rotation and uniform scale.
    double re = 0.0, im = 0.0;
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      re += x(i, 0) * y(i, 0) + x(i, 1) * y(i, 1);
      im += x(i, 0) * y(i, 1) - x(i, 1) * y(i, 0);
    }
    const double n = x.squaredNorm();
    A << re / n, -im / n, im / n, re / n;
  }
  T.leftCols<2>() = A;
  T.col(2) = ym.transpose() - A * xm.transpose();
  return T;
}

}  // namespace livecanvas

#include "livecanvas/thin_plate_spline.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <string>

namespace livecanvas {
namespace {

// U(r) = r² log r, written with r² to skip a square root; U(0) = 0.
inline double kernel(double r2) { return r2 > 0.0 ? 0.5 * r2 * std::log(r2) : 0.0; }

constexpr double kMaxEvaluationEntries = 1.0e7;  // 80 MB of doubles

}  // namespace

void tps_precompute(const Points2& V, const Points2& controls, double regularization, TpsData& data) {
  if (!(regularization >= 0.0) || !std::isfinite(regularization)) throw std::invalid_argument("TPS: regularization must be >= 0");
  if (!V.allFinite() || !controls.allFinite()) throw std::invalid_argument("TPS: a position is not finite");
  const Eigen::Index c = controls.rows();
  // The affine part needs three control points that are not on one line.
  bool spread = false;
  if (c >= 3) {
    const Points2 x = controls.rowwise() - controls.colwise().mean();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(x.transpose() * x);
    spread = eig.eigenvalues()(0) > 1e-12 * eig.eigenvalues()(1);
  }
  if (!spread) {
    throw std::invalid_argument("TPS needs at least 3 control points that are not on one line (got " + std::to_string(c) +
                                (c >= 3 ? ", all collinear)" : ")") + "; add handles or use ARAP");
  }
  // Work in coordinates centred on the controls and scaled to unit size: the same spline (the
  // r² log s term a scaling adds is cancelled by the side conditions Σw = Σw·x = 0), but a
  // far better conditioned system.
  data.centre = controls.colwise().mean();
  const double extent = (controls.colwise().maxCoeff() - controls.colwise().minCoeff()).maxCoeff();
  data.scale = 1.0 / extent;
  const Points2 xc = (controls.rowwise() - data.centre) * data.scale;
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(c + 3, c + 3);
  for (Eigen::Index i = 0; i < c; ++i) {
    for (Eigen::Index j = 0; j < c; ++j) L(i, j) = kernel((xc.row(i) - xc.row(j)).squaredNorm());
    L(i, i) += regularization * data.scale * data.scale;  // λ keeps its meaning in local units²
    L(i, c) = L(c, i) = 1.0;
    L(i, c + 1) = L(c + 1, i) = xc(i, 0);
    L(i, c + 2) = L(c + 2, i) = xc(i, 1);
  }
  data.controls = xc;
  data.rest = (V.rowwise() - data.centre) * data.scale;
  const Points2& Vn = data.rest;
  data.lu = Eigen::PartialPivLU<Eigen::MatrixXd>(L);
  data.evaluation.resize(0, 0);
  if (static_cast<double>(V.rows()) * static_cast<double>(c) <= kMaxEvaluationEntries) {
    // E = [U P] · L⁻¹[:, :C], so that a frame is one #V by #C product.
    Eigen::MatrixXd basis(V.rows(), c + 3);
    for (Eigen::Index v = 0; v < V.rows(); ++v) {
      for (Eigen::Index i = 0; i < c; ++i) basis(v, i) = kernel((Vn.row(v) - xc.row(i)).squaredNorm());
      basis(v, c) = 1.0;
      basis(v, c + 1) = Vn(v, 0);
      basis(v, c + 2) = Vn(v, 1);
    }
    const Eigen::MatrixXd inverse_cols = data.lu.solve(Eigen::MatrixXd::Identity(c + 3, c + 3)).leftCols(c);
    data.evaluation = basis * inverse_cols;
  }
}

void tps_solve(const TpsData& data, const Points2& targets, Points2& U) {
  const Eigen::Index c = data.controls.rows();
  if (targets.rows() != c) throw std::invalid_argument("TPS: need " + std::to_string(c) + " targets, got " + std::to_string(targets.rows()));
  if (!targets.allFinite()) throw std::invalid_argument("TPS: a target is not finite");
  if (data.evaluation.size()) {
    const Eigen::MatrixXd t = targets;  // column-major: the product streams E's columns
    U = data.evaluation * t;
    return;
  }
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(c + 3, 2);
  rhs.topRows(c) = targets;
  const Eigen::MatrixXd wa = data.lu.solve(rhs);
  U.resize(data.rest.rows(), 2);
  for (Eigen::Index v = 0; v < data.rest.rows(); ++v) {
    Eigen::RowVector2d p = wa.row(c) + data.rest(v, 0) * wa.row(c + 1) + data.rest(v, 1) * wa.row(c + 2);
    for (Eigen::Index i = 0; i < c; ++i) p += kernel((data.rest.row(v) - data.controls.row(i)).squaredNorm()) * wa.row(i);
    U.row(v) = p;
  }
}

}  // namespace livecanvas

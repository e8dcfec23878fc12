#include "livecanvas/thin_plate_spline.h"

#include "parallel_tiles.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace livecanvas {
namespace {

// U(r) = r² log r, written with r² to skip a square root; U(0) = 0.
inline double kernel(double r2) { return r2 > 0.0 ? 0.5 * r2 * std::log(r2) : 0.0; }

constexpr double kMaxEvaluationEntries = 1.0e7;  // 80 MB of doubles

// out.row(v) = the spline with coefficients W ((#C + 3) by k: the controls' kernel weights,
// then the affine part's 1, x, y) at normalised rest vertex v, for every vertex. Each row on
// its own, in the same order of operations whichever thread makes it, and written in place
// (nothing allocated inside the parallel work, which must not throw).
template <class Out>
void evaluate_rows(const TpsData& data, const Eigen::MatrixXd& W, int threads, Out& out) {
  const Eigen::Index c = data.controls.rows();
  const Points2& Vn = data.rest;
  out.resize(Vn.rows(), W.cols());
  DrawSettings settings;
  settings.threads = threads;
  draw_detail::parallel_ranges(static_cast<std::size_t>(Vn.rows()), 256, draw_detail::thread_count(settings),
                               [&](int, std::size_t begin, std::size_t end) {
                                 for (auto v = static_cast<Eigen::Index>(begin); v < static_cast<Eigen::Index>(end); ++v) {
                                   auto r = out.row(v);
                                   r = W.row(c) + Vn(v, 0) * W.row(c + 1) + Vn(v, 1) * W.row(c + 2);
                                   for (Eigen::Index i = 0; i < c; ++i) r += kernel((Vn.row(v) - data.controls.row(i)).squaredNorm()) * W.row(i);
                                 }
                               });
}

// E = [U P] · L⁻¹[:, :C]: the #V by #C map from targets to positions.
Eigen::MatrixXd make_target_map(const TpsData& data) {
  const Eigen::Index c = data.controls.rows();
  const Points2& Vn = data.rest;
  Eigen::MatrixXd basis(Vn.rows(), c + 3);
  for (Eigen::Index v = 0; v < Vn.rows(); ++v) {
    for (Eigen::Index i = 0; i < c; ++i) basis(v, i) = kernel((Vn.row(v) - data.controls.row(i)).squaredNorm());
    basis(v, c) = 1.0;
    basis(v, c + 1) = Vn(v, 0);
    basis(v, c + 2) = Vn(v, 1);
  }
  const Eigen::MatrixXd inverse_cols = data.lu.solve(Eigen::MatrixXd::Identity(c + 3, c + 3)).leftCols(c);
  return basis * inverse_cols;
}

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
  data.lu = Eigen::PartialPivLU<Eigen::MatrixXd>(L);
  data.target_map = std::make_shared<TpsData::TargetMap>();
  data.group_first.clear();
  data.affine_response.resize(0, 0);
}

void tps_solve(const TpsData& data, const Points2& targets, Points2& U) {
  const Eigen::Index c = data.controls.rows();
  if (targets.rows() != c) throw std::invalid_argument("TPS: need " + std::to_string(c) + " targets, got " + std::to_string(targets.rows()));
  if (!targets.allFinite()) throw std::invalid_argument("TPS: a target is not finite");
  TpsData::TargetMap& map = *data.target_map;
  std::call_once(map.made, [&] {
    if (static_cast<double>(data.rest.rows()) * static_cast<double>(c) <= kMaxEvaluationEntries) map.matrix = make_target_map(data);
  });
  if (map.matrix.size()) {
    const Eigen::MatrixXd t = targets;  // column-major: the product streams E's columns
    U = map.matrix * t;
    return;
  }
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(c + 3, 2);
  rhs.topRows(c) = targets;
  evaluate_rows(data, data.lu.solve(rhs), 0, U);
}

void tps_precompute_affine_response(const Points2& controls, const std::vector<int>& first, int threads, TpsData& data) {
  const Eigen::Index c = data.controls.rows();
  // The same arithmetic as tps_precompute's, so the same controls give the same bits.
  if (controls.rows() != c || ((controls.rowwise() - data.centre) * data.scale) != data.controls)
    throw std::invalid_argument("TPS: the controls do not match the precompute");
  if (first.size() < 2 || first.front() != 0 || first.back() != static_cast<int>(c) || !std::is_sorted(first.begin(), first.end()))
    throw std::invalid_argument("TPS: group offsets must run from 0 to the control count, non-decreasing");
  if (threads < 0) throw std::invalid_argument("TPS: threads must be >= 0");
  data.group_first.clear();
  data.affine_response.resize(0, 0);
  const Eigen::Index columns = 3 * static_cast<Eigen::Index>(first.size() - 1);
  if (columns >= c || static_cast<double>(data.rest.rows()) * static_cast<double>(columns) > kMaxEvaluationEntries) return;
  // The spline's coefficients for each group coordinate on its own (its controls' x, y or 1,
  // the others' 0): a map's targets are these columns weighted by the map's entries.
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(c + 3, columns);
  for (std::size_t g = 0; g + 1 < first.size(); ++g)
    for (int k = first[g]; k < first[g + 1]; ++k) {
      X(k, 3 * g) = controls(k, 0);
      X(k, 3 * g + 1) = controls(k, 1);
      X(k, 3 * g + 2) = 1.0;
    }
  evaluate_rows(data, data.lu.solve(X), threads, data.affine_response);  // X's columns' splines
  data.group_first = first;
}

void tps_solve_affine(const TpsData& data, const HandleTransforms& transforms, const Points2& targets, Points2& U) {
  if (data.group_first.empty()) {
    tps_solve(data, targets, U);
    return;
  }
  const Eigen::Index groups = static_cast<Eigen::Index>(data.group_first.size()) - 1;
  if (transforms.rows() != 2 * groups)
    throw std::invalid_argument("TPS: need " + std::to_string(groups) + " group maps, got " + std::to_string(transforms.rows() / 2));
  if (!transforms.allFinite()) throw std::invalid_argument("TPS: a group map is not finite");
  // Column 3g + b of the response, weighted by entry b of each output row of group g's map.
  Eigen::Matrix<double, Eigen::Dynamic, 2> weights(3 * groups, 2);
  for (Eigen::Index g = 0; g < groups; ++g)
    for (int b = 0; b < 3; ++b) weights.row(3 * g + b) << transforms(2 * g, b), transforms(2 * g + 1, b);
  U.noalias() = data.affine_response * weights;
}

}  // namespace livecanvas

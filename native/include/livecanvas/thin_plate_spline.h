#pragma once
// Thin-plate spline warp, thesis §3.3.1 (eq. 3.3–3.5): f(x) = a0 + a·x + Σ w_i U(|x − x_i|),
// U(r) = r² log r, through the control points, optionally regularised (K + λI).
#include "livecanvas/handles.h"

#include <Eigen/Dense>

namespace livecanvas {

struct TpsData {
  Eigen::RowVector2d centre{0.0, 0.0};      // normalisation: x_n = (x − centre) · scale
  double scale = 1.0;
  Points2 controls;                      // #C by 2 normalised rest positions of the controls
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;  // of [K + λI, P; Pᵀ, 0]
  // #V by #C map from control targets to vertex positions, when it fits in memory.
  Eigen::MatrixXd evaluation;
  Points2 rest;                           // #V by 2 normalised, for evaluating on the fly otherwise
};

// Inputs:
//   V               #V by 2 rest positions
//   controls        #C by 2 rest positions of the control points
//   regularization  λ >= 0
// Throws std::invalid_argument with fewer than 3 non-collinear control points.
void tps_precompute(const Points2& V, const Points2& controls, double regularization, TpsData& data);

// Inputs:
//   targets  #C by 2 destinations of the control points
// Output:
//   U        #V by 2
void tps_solve(const TpsData& data, const Points2& targets, Points2& U);

}  // namespace livecanvas

#pragma once
// Thin-plate spline warp, thesis §3.3.1 (eq. 3.3–3.5): f(x) = a0 + a·x + Σ w_i U(|x − x_i|),
// U(r) = r² log r, through the control points, optionally regularised (K + λI).
#include "livecanvas/handles.h"

#include <Eigen/Dense>

#include <memory>
#include <mutex>
#include <vector>

namespace livecanvas {

struct TpsData {
  Eigen::RowVector2d centre{0.0, 0.0};      // normalisation: x_n = (x − centre) · scale
  double scale = 1.0;
  Points2 controls;                      // #C by 2 normalised rest positions of the controls
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;  // of [K + λI, P; Pᵀ, 0]
  Points2 rest;                           // #V by 2 normalised
  // The #V by #C map from control targets to vertex positions, made by the first tps_solve
  // (where it fits in memory: otherwise tps_solve evaluates the spline on the fly), so that
  // later ones are one product; shared by copies of this data.
  struct TargetMap {
    std::once_flag made;
    Eigen::MatrixXd matrix;
  };
  std::shared_ptr<TargetMap> target_map = std::make_shared<TargetMap>();
  // Optional (tps_precompute_affine_response): the positions as a linear function of the
  // control groups' affine maps, #V by 3·#G (entry (v, 3g + b) is vertex v's response to
  // coordinate b of group g's points, b = 2 the constant 1). Empty when not precomputed.
  std::vector<int> group_first;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> affine_response;
};

// Inputs:
//   V               #V by 2 rest positions
//   controls        #C by 2 rest positions of the control points
//   regularization  λ >= 0
// Throws std::invalid_argument with fewer than 3 non-collinear control points.
void tps_precompute(const Points2& V, const Points2& controls, double regularization, TpsData& data);

// The first call makes data.target_map (#V by #C products of kernels: ~0.6 s at 10k
// vertices and 500 controls), later calls are one product.
// Inputs:
//   targets  #C by 2 destinations of the control points
// Output:
//   U        #V by 2
void tps_solve(const TpsData& data, const Points2& targets, Points2& U);

// Precomputes the spline's response to affine maps of groups of controls (handles moved,
// turned, scaled or sheared as a whole), so that such a frame costs #V by 3·#G multiply-adds
// instead of #V by #C. Skipped (tps_solve_affine then falls back to tps_solve) where it would
// not be cheaper (3·#G >= #C) or would not fit in memory (#V·3·#G > 10^7).
// Inputs:
//   controls  #C by 2 rest positions of the controls, exactly as given to tps_precompute
//   first     #G+1 offsets: group g is controls[first[g] .. first[g+1])
//   threads   for the rows (0: all cores); the result does not depend on it
void tps_precompute_affine_response(const Points2& controls, const std::vector<int>& first, int threads, TpsData& data);

// tps_solve for targets that are the groups' affine maps applied to their rest controls.
// Inputs:
//   transforms  #G*2 by 3 stacked [A | t], the groups of tps_precompute_affine_response
//   targets     #C by 2, the same maps applied to the controls (used where nothing was
//               precomputed)
// Output:
//   U           #V by 2
void tps_solve_affine(const TpsData& data, const HandleTransforms& transforms, const Points2& targets, Points2& U);

}  // namespace livecanvas

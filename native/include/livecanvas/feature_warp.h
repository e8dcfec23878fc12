#pragma once
// Beier–Neely feature-line warp, thesis §3.3.2 (eq. 3.6–3.8, Algorithm 5).
#include "livecanvas/handles.h"

namespace livecanvas {

struct FeatureWarpParameters {
  double a = 0.05;  // smoothness: larger a lessens the effect of distance (local units)
  double b = 2.0;   // how fast a line's influence falls off with distance
  double p = 0.5;   // how much a line's length adds to its weight (0 = all lines equal)
  // Beier–Neely (and eq. 3.6) keep a point's distance from the line when the line stretches,
  // so one line gives a similarity only if its length is kept. With uniform_scale the distance
  // scales with the line too, and one line always gives the similarity transform.
  bool uniform_scale = false;
};

struct FeatureWarpData {
  Points2 rest;                  // #V by 2
  Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> lines;  // #L by 4: ps, qs
  FeatureWarpParameters parameters;
};

// Inputs:
//   V      #V by 2 rest positions
//   lines  #L by 4 rest feature lines (ps.x, ps.y, qs.x, qs.y), each of non-zero length
void feature_warp_precompute(const Points2& V, const Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>& lines,
                             const FeatureWarpParameters& parameters, FeatureWarpData& data);

// Inputs:
//   targets  #L by 4 destination lines (pd, qd)
// Output:
//   U        #V by 2
void feature_warp_solve(const FeatureWarpData& data, const Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>& targets,
                        Points2& U);

}  // namespace livecanvas

#pragma once
// Catmull–Rom curves through the control points of many strokes at once, k samples per
// control segment, widths interpolated linearly: what the PAINTERLY and CONTOUR styles draw
// each frame from control points that ride the mesh. The ends are clamped (the first and last
// control points stand in for their missing neighbours), unlike smooth_stroke's reflection.
// core/strokes.py smooth_strokes is the same curve in numpy (the reference it is tested
// against, to rounding).
#include "livecanvas/points.h"

#include <Eigen/Core>
#include <vector>

namespace livecanvas {

struct SmoothedStrokes {
  Points2 points;          // #Q by 2
  Eigen::VectorXd widths;  // #Q
  std::vector<int> first;  // #S + 1 offsets into points: stroke s has (n_s − 1)·k + 1 points, 0 if n_s = 0
};

// Inputs:
//   points   #P by 2 control points of all strokes (finite)
//   widths   #P width at each control point (finite)
//   first    #S + 1 offsets into points, from 0 to #P, non-decreasing
//   samples_per_segment  k in [1, 10000]
//   threads  >= 0, 0 for all cores (thread_limit.h); the curves do not depend on it
// Output: the sampled curves; control point i of a stroke is output point i·k of it, exactly.
// Throws std::invalid_argument for mismatched sizes, bad offsets, non-finite values, k out of
//   range, more than 50M output points, or a negative thread count.
SmoothedStrokes smooth_strokes(const Eigen::Ref<const Points2>& points, const Eigen::Ref<const Eigen::VectorXd>& widths,
                               const std::vector<int>& first, int samples_per_segment, int threads = 0);

}  // namespace livecanvas

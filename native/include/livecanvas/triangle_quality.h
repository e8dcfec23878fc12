#pragma once
// Angle and area measures of a triangle mesh, used to report mesh quality.
#include "livecanvas/points.h"

#include <Eigen/Core>

namespace livecanvas {

// Smallest interior angle, in degrees, over all triangles.
// Inputs:
//   V  #V by 2 vertex positions
//   F  #F by 3 vertex indices
double min_angle_degrees(const Points2& V,
                         const Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>& F);

// Sum of the (unsigned) triangle areas.
double total_area(const Points2& V,
                  const Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>& F);

}  // namespace livecanvas

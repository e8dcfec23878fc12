#pragma once
// The library's one type for 2D point sets: vertex positions, loops, particles, stipples,
// stroke points, tile centres.
#include <Eigen/Core>

namespace livecanvas {

// #N by 2 doubles, one point (x, y) per row. Row-major, so that a C-contiguous (N, 2) numpy
// array maps onto it without a copy.
using Points2 = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;

}  // namespace livecanvas

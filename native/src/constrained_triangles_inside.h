#pragma once
// Internal: constrained Delaunay triangulation of points and segments, keeping the triangles
// that lie inside the region the segments bound (odd nesting level, i.e. even-odd filling).
#include "livecanvas/points.h"

#include <Eigen/Core>

namespace livecanvas {

using Segments = Eigen::Matrix<int, Eigen::Dynamic, 2, Eigen::RowMajor>;
using Triangles = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

// Inputs:
//   points    #N by 2 vertex positions (coincident points are merged into the first)
//   segments  #S by 2 indices into points: the region's boundary edges, as constraints
// Returns #F by 3 counter-clockwise triangles (indices into points) inside the region.
Triangles constrained_triangles_inside(const Points2& points, const Segments& segments);

}  // namespace livecanvas

#pragma once
// Control handles (thesis §3.1 "control points"): each handle is a set of mesh vertices that
// its handle object moves rigidly. Shared by every deformer.
#include "livecanvas/points.h"

#include <Eigen/Core>
#include <vector>

namespace livecanvas {

using Triangles3 = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
using HandleSets = std::vector<std::vector<int>>;
// Per handle, a 2D affine map rest → current as a 2 by 3 matrix [A | t], stacked: #H*2 by 3.
using HandleTransforms = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct HandleLayout {
  std::vector<int> constrained;    // all handle vertices, handle by handle (the order of targets)
  std::vector<int> handle_of;      // for each constrained vertex, its handle
  std::vector<int> first;          // #H+1 offsets into constrained
};

// Checks handle sets against a mesh of vertex_count vertices and lays them out. Throws
// std::invalid_argument for a handle with no vertices, an index out of range, a vertex listed
// twice or in two handles, or (with more than one handle) all handle vertices coincident.
// Inputs:
//   V        #V by 2 rest positions
//   handles  #H vertex index lists
HandleLayout layout_handles(const Points2& V, const HandleSets& handles);

// Targets of the constrained vertices: each handle's affine map applied to its rest vertices.
// Inputs:
//   V           #V by 2 rest positions
//   layout      from layout_handles
//   transforms  #H*2 by 3 stacked [A | t]
// Returns #C by 2 targets, in layout.constrained order.
Points2 handle_targets(const Points2& V, const HandleLayout& layout, const HandleTransforms& transforms);

// Least-squares affine map from rest points to targets (translation for 1 point, similarity
// for 2 or collinear points), as a 2 by 3 [A | t].
Eigen::Matrix<double, 2, 3> fit_affine(const Points2& rest, const Points2& targets);

}  // namespace livecanvas

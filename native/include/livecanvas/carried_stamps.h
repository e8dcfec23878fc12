#pragma once
// Where a frame's stamps lie: each particle's centre mapped through its triangle and its
// rest-space rectangle carried by the triangle's linear map, in one pass (BRUSH and its
// kind: what changes while only the mesh moves).
#include "livecanvas/particles.h"
#include "livecanvas/points.h"

#include <Eigen/Core>

namespace livecanvas {

using StampAxes = Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>;
using Barycentric = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

// Inputs:
//   V            #V by 2 vertex positions in this frame (pixels)
//   F            #F by 3 triangles, indices into V
//   J            #F by 4 each triangle's linear map rest → V as (a00, a01, a10, a11)
//                (triangle_jacobians)
//   triangle     #K the triangle each stamp rides, an index into F
//   barycentric  #K by 3 the stamp centre's barycentric coordinates in that triangle
//   rest         #K by 4 the stamp's rest-space rectangle (cos·length, sin·length, cos·width,
//                sin·width) (strokes.rest_rectangles)
// Outputs:
//   centers      #K by 2 the barycentric images of the centres in V: the numbers
//                map_particles gives
//   axes         #K by 4 (ux, uy, vx, vy): u = J·(cos, sin)·length along the stroke,
//                v = J·(−sin, cos)·width across it, each sum of products rounded as
//                (a·b) + (c·d), as numpy computes the same sums (no fused multiply-add)
// Throws std::invalid_argument for mismatched row counts, an index out of range or a
//   non-finite vertex; the outputs are untouched then.
void carried_stamps(const Points2& V, const Triangles3& F, const StampAxes& J,
                    const Eigen::Ref<const Eigen::VectorXi>& triangle, const Eigen::Ref<const Barycentric>& barycentric,
                    const Eigen::Ref<const StampAxes>& rest, Points2& centers, StampAxes& axes);

}  // namespace livecanvas

#pragma once
// Internal: the mesh checks at the native entry points, in one wording.
#include "livecanvas/handles.h"  // Triangles3
#include "livecanvas/points.h"   // Points2

namespace livecanvas {
namespace mesh_detail {

// Throws std::invalid_argument, its message starting with `what`, unless every index of F
// (#F by 3) names one of vertex_count vertices.
void check_triangles(Eigen::Index vertex_count, const Triangles3& F, const char* what);

// Throws std::invalid_argument, its message starting with `what` and naming the first such
// row as `noun` N, unless every vertex of V (#V by 2) is finite.
void check_vertices(const Points2& V, const char* what, const char* noun = "vertex");

// check_vertices(V, what) and check_triangles(V.rows(), F, what).
void check_mesh(const Points2& V, const Triangles3& F, const char* what);

}  // namespace mesh_detail
}  // namespace livecanvas

#pragma once
// Triangles that a deformation has turned inside out (or squashed nearly flat): the check to
// run after every solve. A triangle is compared with itself at rest, so that a mesh whose
// triangles are wound either way is judged triangle by triangle.
#include "livecanvas/handles.h"

#include <vector>

namespace livecanvas {

// The triangles whose signed area in U, divided by their signed area in V, is at most
// min_fraction: with the default 0, those turned inside out or collapsed to a line; with 0.1,
// also those squashed below a tenth of their rest area. Triangles of zero rest area are
// never counted (they have no orientation to keep).
// Inputs:
//   V             #V by 2 rest positions
//   U             #V by 2 deformed positions
//   F             #F by 3 triangles
//   min_fraction  area ratio at or below which a triangle counts (less than 1)
// Returns the indices into F of those triangles, increasing.
// Throws std::invalid_argument when V and U differ in size, a triangle names a vertex out of
// range, or min_fraction is not below 1.
std::vector<int> inverted_triangles(const Points2& V, const Points2& U, const Triangles3& F, double min_fraction = 0.0);

// How many triangles inverted_triangles would return, without building the list.
int count_inverted_triangles(const Points2& V, const Points2& U, const Triangles3& F, double min_fraction = 0.0);

// What count_inverted_triangles needs of the rest pose, for counting many poses of one mesh
// (a deformer's every frame): each triangle's twice signed rest area, 0 for those of no area.
struct RestAreas {
  Eigen::VectorXd twice;          // #F
  Eigen::Index vertex_count = 0;  // #V
};

// Inputs:
//   V  #V by 2 rest positions
//   F  #F by 3 triangles
// Throws std::invalid_argument when a triangle names a vertex out of range.
RestAreas rest_areas(const Points2& V, const Triangles3& F);

// count_inverted_triangles(V, U, F, min_fraction), the same count, for the V and F that
// `rest` was made from (F is not checked again).
// Throws std::invalid_argument when U or F does not match `rest` in size, or min_fraction is
// not below 1.
int count_inverted_triangles(const RestAreas& rest, const Points2& U, const Triangles3& F, double min_fraction = 0.0);

// The smallest ratio of deformed to rest signed area over the triangles of non-zero rest
// area: negative when some triangle is inside out (−5.5: inverted, 5.5 times its rest area).
// 1 for an empty mesh.
double smallest_area_ratio(const Points2& V, const Points2& U, const Triangles3& F);

}  // namespace livecanvas

#pragma once
// Thesis fig. 4.3: Join, Intersect and Subtract of two regions, with exact arithmetic (CGAL 2D
// Boolean set operations on an exact kernel), unlike the prototype's integer-precision areas.
#include "livecanvas/region.h"

namespace livecanvas {

enum class BooleanOperation { Union, Intersection, Difference };

// Inputs:
//   a, b  valid regions (loops #P by 2, even-odd nesting for holes)
//   op    Union (a ∪ b), Intersection (a ∩ b) or Difference (a − b)
// Returns the result's loops: outer boundaries counter-clockwise, holes clockwise; empty when
//   the result has no area. Throws std::invalid_argument when a or b is not a valid region.
Region region_boolean(const Region& a, const Region& b, BooleanOperation op);

}  // namespace livecanvas

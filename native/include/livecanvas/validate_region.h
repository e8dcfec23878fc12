#pragma once
// Checks that a region can be meshed, and says exactly what is wrong when it cannot.
#include "livecanvas/region.h"

namespace livecanvas {

// Throws std::invalid_argument naming the loop, the point and the problem when the region
//   is empty, has a non-finite coordinate, a loop with fewer than 3 distinct points,
//   duplicate consecutive points, a loop of zero area, or any loop crossing, touching or
//   doubling back on itself or another loop.
// Inputs:
//   region  loops, each #P by 2
void validate_region(const Region& region);

// Removes what is safe to remove without changing the shape: consecutive duplicate points
//   (including a last point that repeats the first) and loops left with fewer than 3 points
//   or zero area. Crossings are not repaired; validate_region still reports them.
// Inputs:
//   region  loops, each #P by 2
// Returns the cleaned region.
Region repair_region(const Region& region);

}  // namespace livecanvas

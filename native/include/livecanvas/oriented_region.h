#pragma once
// Orients a valid region: outer boundaries counter-clockwise, holes clockwise.
#include "livecanvas/region.h"

namespace livecanvas {

// Inputs:
//   region  a region that passes validate_region
// Outputs:
//   depth   (optional) for each loop, how many other loops enclose it (even = outer, odd = hole)
// Returns the loops in input order, each reversed where needed so that its signed area is
//   positive for outer boundaries and negative for holes.
Region oriented_region(const Region& region, std::vector<int>* depth = nullptr);

// Area enclosed by a region (even-odd), i.e. the sum of signed areas of the oriented loops.
double region_area(const Region& region);

}  // namespace livecanvas

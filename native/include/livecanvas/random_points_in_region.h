#pragma once
// Thesis Algorithm 3: uniformly distributed random points inside a region, by choosing a
// triangle of the region's triangulation with probability proportional to its area and a
// point inside it by eq. 3.1–3.2.
#include "livecanvas/region.h"
#include <cstdint>

namespace livecanvas {

// Inputs:
//   region  oriented, valid region (loops #P by 2)
//   count   number of points to generate
//   seed    random seed: the same seed gives the same points, bit for bit, on every platform
// Returns #count by 2 points inside the region (not inside holes).
Loop random_points_in_region(const Region& region, std::int64_t count, std::uint64_t seed);

}  // namespace livecanvas

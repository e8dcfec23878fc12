#pragma once
// Boundary resampling that keeps the shape exactly (every input point stays, new points lie on
// the input edges), so the meshed area equals the region's area.
#include "livecanvas/region.h"

namespace livecanvas {

// Inputs:
//   loop             #P by 2 closed loop
//   max_edge_length  > 0: every edge longer than this is split into equal pieces no longer
//                    than it
// Returns the resampled #Q by 2 loop, Q >= P.
Loop resample_loop(const Loop& loop, double max_edge_length);

}  // namespace livecanvas

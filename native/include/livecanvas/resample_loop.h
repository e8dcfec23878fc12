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

// Uniform resampling: points evenly spaced by arc length between the loop's corners, so that a
// finely sampled outline (a flattened Bézier curve) gets boundary edges as long as the mesh's
// interior edges. Corners (turns sharper than corner_degrees) are kept exactly; other input
// points are not, so a curved outline's area changes by about edge_length² × curvature / 8 per
// edge. New points lie on the input polyline.
// Inputs:
//   loop            #P by 2 closed loop
//   edge_length     > 0: target spacing
//   corner_degrees  turning angle above which an input point is kept as a corner
// Returns the resampled #Q by 2 loop, Q >= 3.
Loop resample_loop_uniform(const Loop& loop, double edge_length, double corner_degrees = 30.0);

}  // namespace livecanvas

#pragma once
// The outline of an image's opaque part (its alpha silhouette) as closed loops, by marching
// squares on the pixel centres, so that the loops can be meshed as a region.
#include "livecanvas/region.h"

namespace livecanvas {

using AlphaImage = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Inputs:
//   alpha      #H by #W alpha values; row r, column c is the pixel centred at (c + 0.5, r + 0.5)
//   threshold  a pixel is inside when alpha >= threshold; must be in (0, 1]
// Returns loops (each #P by 2, in pixel units) that separate inside from outside; they never
//   cross or touch. Saddle cells are resolved by the cell's mean value.
Region trace_alpha_contours(const AlphaImage& alpha, float threshold);

// Douglas–Peucker simplification of a closed loop.
// Inputs:
//   loop       #P by 2
//   tolerance  largest allowed distance of a removed point from the simplified loop (>= 0)
// Returns the simplified loop (its points are a subset of loop's, in order).
Loop simplify_loop(const Loop& loop, double tolerance);

}  // namespace livecanvas

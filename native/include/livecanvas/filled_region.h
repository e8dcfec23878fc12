#pragma once
// The area that loops enclose under a fill rule, as a valid region: what a lasso that crosses
// itself means to an animator. validate_region refuses loops that cross or touch; this turns
// any loops into simple, disjoint ones that mesh_region accepts.
#include "livecanvas/region.h"

namespace livecanvas {

enum class FillRule {
  NonZero,  // inside where the loops wind around the point at least once (either direction)
  EvenOdd,  // inside where a ray from the point crosses the loops an odd number of times
};

// Inputs:
//   loops  any loops, each #P by 2 (the closing edge last → first is implicit), possibly crossing
//          themselves and each other, touching, doubling back, or repeating points
//   rule   NonZero or EvenOdd
//   tolerance  >= 0: with > 0, each loop of the result is simplified (Douglas–Peucker) within
//          this distance and pieces of smaller area than tolerance² dropped, unless that would
//          make the region invalid. Hand-drawn lassos cross themselves at shallow angles where a
//          stroke overshoots its start, leaving crossing points a hair from the drawn ones;
//          those tiny edges make poor meshes.
// Returns the filled area's boundary: outer loops counter-clockwise, holes clockwise, no two
//   crossing or touching, so validate_region accepts it; empty when nothing is filled. Where
//   the filled area pinches to a point (a figure eight, a hole touching its outline) each side
//   gets its own loop, and the shared point is moved into each side by a thousandth of the
//   shorter adjacent edge (at most 1e-6 of the region's extent), so the result is a valid region
//   whose area differs from the exact one by far less than a pixel.
// Throws std::invalid_argument when a coordinate is not finite or beyond ±kMaxRegionCoordinate
// (1e12), or tolerance is negative.
Region filled_region(const Region& loops, FillRule rule, double tolerance = 0.0);

}  // namespace livecanvas

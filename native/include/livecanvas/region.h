#pragma once
// A region is the area enclosed by one or more closed boundary loops (thesis §3.1 item 2).
// Loops are filled even-odd: a loop nested inside an odd number of other loops is a hole.
#include "livecanvas/points.h"

#include <Eigen/Core>
#include <vector>

namespace livecanvas {

// One closed loop: #P by 2 points, the closing edge (last → first) is implicit. The same type
// as Points2; the name says that the order of the points and the closing edge matter.
using Loop = Points2;

// All loops of one region, in any orientation and any order.
using Region = std::vector<Loop>;

// Coordinates of region points must lie within ±kMaxRegionCoordinate: far beyond any drawing
// (in pixels or scene units), and small enough that the exact predicates' floating-point
// filters never overflow (CGAL's arrangements misbehave on coordinates near 1e300).
constexpr double kMaxRegionCoordinate = 1e12;

// Signed area of a loop by the shoelace formula: positive for counter-clockwise loops.
double signed_area(const Loop& loop);

}  // namespace livecanvas

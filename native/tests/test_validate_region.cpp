#include "livecanvas/oriented_region.h"
#include "livecanvas/validate_region.h"
#include "invalid_argument.h"
#include "shapes.h"

#include <gtest/gtest.h>
#include <limits>

using namespace livecanvas;
using namespace livecanvas::test;

namespace {

::testing::AssertionResult refused(const Region& r, std::string_view part) {
  return refused_with([&] { validate_region(r); }, {part});
}

}  // namespace

TEST(ValidateRegion, AcceptsSquareWithHole) {
  EXPECT_NO_THROW(validate_region({rectangle(0, 0, 4, 4), rectangle(1, 1, 2, 2)}));
}

TEST(ValidateRegion, RejectsEmptyRegion) { EXPECT_TRUE(refused({}, "no boundary loops")); }

TEST(ValidateRegion, RejectsNonFiniteCoordinates) {
  Loop l = rectangle(0, 0, 1, 1);
  l(2, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(refused({l}, "point 2 has a non-finite coordinate"));
  l(2, 1) = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(refused({l}, "non-finite"));
}

TEST(ValidateRegion, RejectsCoordinatesBeyondTheLimit) {
  // Found by fuzz_regions: points near 1e300 sent CGAL's arrangement code into undefined
  // behaviour (UBSan: unreachable code reached in its segment intersection).
  Loop l = rectangle(0, 0, 1, 1);
  l(1, 0) = 1e300;
  EXPECT_TRUE(refused({l}, "point 1 lies farther than 1e12 from the origin"));
  l(1, 0) = -2e12;
  EXPECT_TRUE(refused({l}, "within ±1e12"));
  l(1, 0) = 1e11;  // large, but a drawing's
  EXPECT_NO_THROW(validate_region({l}));
}

TEST(ValidateRegion, RejectsTooFewPoints) {
  Loop l(2, 2);
  l << 0, 0, 1, 0;
  EXPECT_TRUE(refused({l}, "needs at least 3"));
}

TEST(ValidateRegion, RejectsDuplicateConsecutivePoints) {
  Loop l(5, 2);
  l << 0, 0, 1, 0, 1, 0, 1, 1, 0, 1;
  EXPECT_TRUE(refused({l}, "points 1 and 2 are the same point"));
}

TEST(ValidateRegion, RepairDropsDuplicatesIncludingClosingPoint) {
  Loop l(6, 2);
  l << 0, 0, 1, 0, 1, 0, 1, 1, 0, 1, 0, 0;
  const Region r = repair_region({l});
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].rows(), 4);
  EXPECT_NO_THROW(validate_region(r));
}

TEST(ValidateRegion, RejectsZeroArea) {
  Loop l(3, 2);
  l << 0, 0, 1, 1, 2, 2;  // collinear: the closing edge runs back over the others
  EXPECT_TRUE(refused({l}, "doubles back"));
  Loop tiny(3, 2);
  tiny << 0, 0, 1, 0, 0.5, 1e-14;  // a sliver whose area is lost in rounding
  EXPECT_TRUE(refused({tiny}, "zero area"));
}

TEST(ValidateRegion, RejectsBowtie) {
  Loop l(4, 2);
  l << 0, 0, 1, 1, 1, 0, 0, 1;
  EXPECT_TRUE(refused({l}, "crosses itself"));
}

TEST(ValidateRegion, RejectsLoopDoublingBack) {
  Loop l(5, 2);
  l << 0, 0, 2, 0, 1, 0, 1, 1, 0, 1;  // 0,0 → 2,0 → back to 1,0
  EXPECT_TRUE(refused({l}, "doubles back"));
}

TEST(ValidateRegion, RejectsOverlappingLoops) {
  EXPECT_TRUE(refused({rectangle(0, 0, 2, 2), rectangle(1, 1, 3, 3)}, "loops 0 and 1 cross"));
}

TEST(OrientedRegion, OuterCounterClockwiseHoleClockwiseAndArea) {
  std::vector<int> depth;
  const Region r = oriented_region({rectangle(1, 1, 2, 2), circle(0, 0, 10, 64, true)}, &depth);
  EXPECT_EQ(depth, (std::vector<int>{1, 0}));
  EXPECT_LT(signed_area(r[0]), 0.0);
  EXPECT_GT(signed_area(r[1]), 0.0);
  EXPECT_NEAR(region_area({rectangle(1, 1, 2, 2), circle(0, 0, 10, 64, true)}), polygon_area(10, 64) - 1.0, 1e-9);
}

#include "livecanvas/oriented_region.h"
#include "livecanvas/validate_region.h"
#include "shapes.h"

#include <gtest/gtest.h>
#include <limits>

using namespace livecanvas;
using namespace livecanvas::test;

namespace {

std::string error_of(const Region& r) {
  try {
    validate_region(r);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ValidateRegion, AcceptsSquareWithHole) {
  EXPECT_EQ(error_of({rectangle(0, 0, 4, 4), rectangle(1, 1, 2, 2)}), "");
}

TEST(ValidateRegion, RejectsEmptyRegion) { EXPECT_NE(error_of({}).find("no boundary loops"), std::string::npos); }

TEST(ValidateRegion, RejectsNonFiniteCoordinates) {
  Loop l = rectangle(0, 0, 1, 1);
  l(2, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(error_of({l}).find("point 2 has a non-finite coordinate"), std::string::npos);
  l(2, 1) = std::numeric_limits<double>::infinity();
  EXPECT_NE(error_of({l}).find("non-finite"), std::string::npos);
}

TEST(ValidateRegion, RejectsCoordinatesBeyondTheLimit) {
  // Found by fuzz_regions: points near 1e300 sent CGAL's arrangement code into undefined
  // behaviour (UBSan: unreachable code reached in its segment intersection).
  Loop l = rectangle(0, 0, 1, 1);
  l(1, 0) = 1e300;
  EXPECT_NE(error_of({l}).find("point 1 lies farther than 1e12 from the origin"), std::string::npos) << error_of({l});
  l(1, 0) = -2e12;
  EXPECT_NE(error_of({l}).find("within ±1e12"), std::string::npos);
  l(1, 0) = 1e11;  // large, but a drawing's
  EXPECT_EQ(error_of({l}), "");
}

TEST(ValidateRegion, RejectsTooFewPoints) {
  Loop l(2, 2);
  l << 0, 0, 1, 0;
  EXPECT_NE(error_of({l}).find("needs at least 3"), std::string::npos);
}

TEST(ValidateRegion, RejectsDuplicateConsecutivePoints) {
  Loop l(5, 2);
  l << 0, 0, 1, 0, 1, 0, 1, 1, 0, 1;
  const std::string e = error_of({l});
  EXPECT_NE(e.find("points 1 and 2 are the same point"), std::string::npos) << e;
}

TEST(ValidateRegion, RepairDropsDuplicatesIncludingClosingPoint) {
  Loop l(6, 2);
  l << 0, 0, 1, 0, 1, 0, 1, 1, 0, 1, 0, 0;
  const Region r = repair_region({l});
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].rows(), 4);
  EXPECT_EQ(error_of(r), "");
}

TEST(ValidateRegion, RejectsZeroArea) {
  Loop l(3, 2);
  l << 0, 0, 1, 1, 2, 2;  // collinear: the closing edge runs back over the others
  EXPECT_NE(error_of({l}).find("doubles back"), std::string::npos) << error_of({l});
  Loop tiny(3, 2);
  tiny << 0, 0, 1, 0, 0.5, 1e-14;  // a sliver whose area is lost in rounding
  EXPECT_NE(error_of({tiny}).find("zero area"), std::string::npos) << error_of({tiny});
}

TEST(ValidateRegion, RejectsBowtie) {
  Loop l(4, 2);
  l << 0, 0, 1, 1, 1, 0, 0, 1;
  const std::string e = error_of({l});
  EXPECT_NE(e.find("crosses itself"), std::string::npos) << e;
}

TEST(ValidateRegion, RejectsLoopDoublingBack) {
  Loop l(5, 2);
  l << 0, 0, 2, 0, 1, 0, 1, 1, 0, 1;  // 0,0 → 2,0 → back to 1,0
  const std::string e = error_of({l});
  EXPECT_NE(e.find("doubles back"), std::string::npos) << e;
}

TEST(ValidateRegion, RejectsOverlappingLoops) {
  const std::string e = error_of({rectangle(0, 0, 2, 2), rectangle(1, 1, 3, 3)});
  EXPECT_NE(e.find("loops 0 and 1 cross"), std::string::npos) << e;
}

TEST(OrientedRegion, OuterCounterClockwiseHoleClockwiseAndArea) {
  std::vector<int> depth;
  const Region r = oriented_region({rectangle(1, 1, 2, 2), circle(0, 0, 10, 64, true)}, &depth);
  EXPECT_EQ(depth, (std::vector<int>{1, 0}));
  EXPECT_LT(signed_area(r[0]), 0.0);
  EXPECT_GT(signed_area(r[1]), 0.0);
  EXPECT_NEAR(region_area({rectangle(1, 1, 2, 2), circle(0, 0, 10, 64, true)}), polygon_area(10, 64) - 1.0, 1e-9);
}

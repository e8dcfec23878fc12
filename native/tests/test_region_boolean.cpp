#include "livecanvas/oriented_region.h"
#include "livecanvas/region_boolean.h"
#include "invalid_argument.h"
#include "shapes.h"

#include <gtest/gtest.h>

using namespace livecanvas;
using namespace livecanvas::test;

TEST(RegionBoolean, OverlappingSquares) {
  const Region a = {rectangle(0, 0, 2, 2)}, b = {rectangle(1, 1, 3, 3)};
  EXPECT_DOUBLE_EQ(area_of(region_boolean(a, b, BooleanOperation::Union)), 7.0);
  EXPECT_DOUBLE_EQ(area_of(region_boolean(a, b, BooleanOperation::Intersection)), 1.0);
  EXPECT_DOUBLE_EQ(area_of(region_boolean(a, b, BooleanOperation::Difference)), 3.0);
}

TEST(RegionBoolean, SubtractingAnInnerDiscMakesAHole) {
  const Region a = {rectangle(0, 0, 10, 10)}, b = {circle(5, 5, 2, 32)};
  const Region d = region_boolean(a, b, BooleanOperation::Difference);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_GT(signed_area(d[0]), 0.0);
  EXPECT_LT(signed_area(d[1]), 0.0);
  EXPECT_NEAR(area_of(d), 100.0 - polygon_area(2, 32), 1e-12);
  // The result is itself a valid region with the same area.
  EXPECT_NEAR(region_area(d), 100.0 - polygon_area(2, 32), 1e-12);
}

TEST(RegionBoolean, HolesInInputsAreRespected) {
  const Region ring = {rectangle(0, 0, 10, 10), rectangle(3, 3, 7, 7)};
  const Region bar = {rectangle(-1, 4, 11, 6)};
  EXPECT_NEAR(area_of(region_boolean(ring, bar, BooleanOperation::Intersection)), 2 * 10 - 2 * 4, 1e-12);
  EXPECT_NEAR(area_of(region_boolean(ring, bar, BooleanOperation::Union)), 84 + 4 + 8, 1e-9);
}

TEST(RegionBoolean, DisjointIntersectionIsEmpty) {
  EXPECT_TRUE(region_boolean({rectangle(0, 0, 1, 1)}, {rectangle(5, 5, 6, 6)}, BooleanOperation::Intersection).empty());
}

TEST(RegionBoolean, InvalidInputNamesTheRegion) {
  Loop bowtie(4, 2);
  bowtie << 0, 0, 1, 1, 1, 0, 0, 1;
  EXPECT_TRUE(refused_with([&] { region_boolean({rectangle(0, 0, 1, 1)}, {bowtie}, BooleanOperation::Union); },
                           {"second region: loop 0 crosses itself"}));
}

#include "livecanvas/region.h"
#include "shapes.h"

#include <gtest/gtest.h>

using namespace livecanvas;
using namespace livecanvas::test;

TEST(Region, SignedAreaIsPositiveCounterClockwiseAndNegativeClockwise) {
  EXPECT_DOUBLE_EQ(signed_area(rectangle(0, 0, 3, 2)), 6.0);
  Loop clockwise = rectangle(0, 0, 3, 2).colwise().reverse();
  EXPECT_DOUBLE_EQ(signed_area(clockwise), -6.0);
}

TEST(Region, SignedAreaOfARegularPolygonIsExact) {
  EXPECT_NEAR(signed_area(circle(5, -2, 3, 64)), polygon_area(3, 64), 1e-12);
  EXPECT_NEAR(signed_area(circle(5, -2, 3, 64, true)), -polygon_area(3, 64), 1e-12);
}

TEST(Region, SignedAreaDoesNotDependOnWhereTheLoopIs) {
  // Far from the origin the shoelace terms are large; the area must still come out right.
  EXPECT_NEAR(signed_area(rectangle(1e6, 1e6, 1e6 + 2, 1e6 + 0.5)), 1.0, 1e-6);
}

TEST(Region, DegenerateLoopsHaveZeroArea) {
  Loop line(3, 2);
  line << 0, 0, 1, 1, 2, 2;
  EXPECT_EQ(signed_area(line), 0.0);
  EXPECT_EQ(signed_area(Loop(0, 2)), 0.0);
}

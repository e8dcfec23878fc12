#include "livecanvas/random_points_in_region.h"
#include "livecanvas/oriented_region.h"
#include "shapes.h"

#include <gtest/gtest.h>

#include <stdexcept>

using namespace livecanvas;
using namespace livecanvas::test;

namespace {

// A 10 by 10 square with a 4 by 4 hole in its middle: area 84.
Region ring() { return oriented_region({rectangle(0, 0, 10, 10), rectangle(3, 3, 7, 7)}); }

bool in_hole(double x, double y) { return x > 3 && x < 7 && y > 3 && y < 7; }

}  // namespace

TEST(RandomPointsInRegion, PointsLieInsideAndNeverInHoles) {
  const Loop p = random_points_in_region(ring(), 5000, 11);
  ASSERT_EQ(p.rows(), 5000);
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    ASSERT_TRUE(p(i, 0) >= 0 && p(i, 0) <= 10 && p(i, 1) >= 0 && p(i, 1) <= 10) << i;
    ASSERT_FALSE(in_hole(p(i, 0), p(i, 1))) << i;
  }
}

TEST(RandomPointsInRegion, UniformByArea) {
  // The strip x < 3 holds 30 of the ring's 84 units of area.
  const Loop p = random_points_in_region(ring(), 20000, 5);
  int left = 0;
  for (Eigen::Index i = 0; i < p.rows(); ++i) left += p(i, 0) < 3.0;
  EXPECT_NEAR(left / 20000.0, 30.0 / 84.0, 0.015);  // about 4 σ
}

TEST(RandomPointsInRegion, SameSeedSameBits) {
  const Loop a = random_points_in_region(ring(), 100, 3), b = random_points_in_region(ring(), 100, 3);
  const Loop c = random_points_in_region(ring(), 100, 4);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(RandomPointsInRegion, CountZeroAndBadCounts) {
  EXPECT_EQ(random_points_in_region(ring(), 0, 1).rows(), 0);
  EXPECT_THROW(random_points_in_region(ring(), -1, 1), std::invalid_argument);
}

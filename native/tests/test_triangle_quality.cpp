#include "livecanvas/triangle_quality.h"
#include "livecanvas/points.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace livecanvas;

namespace {
using Tris = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
}

TEST(TriangleQuality, EquilateralTriangleHasSixtyDegrees) {
  Points2 V(3, 2);
  V << 0, 0, 2, 0, 1, std::sqrt(3.0);
  Tris F(1, 3);
  F << 0, 1, 2;
  EXPECT_NEAR(min_angle_degrees(V, F), 60.0, 1e-12);
  EXPECT_NEAR(total_area(V, F), std::sqrt(3.0), 1e-12);
}

TEST(TriangleQuality, SmallestAngleOverTheMeshAndUnsignedAreas) {
  // A unit square cut in two right isosceles triangles, one wound clockwise, plus a sliver.
  Points2 V(5, 2);
  V << 0, 0, 1, 0, 1, 1, 0, 1, 10, 0;
  Tris F(2, 3);
  F << 0, 1, 2, 0, 3, 2;
  EXPECT_NEAR(min_angle_degrees(V, F), 45.0, 1e-12);
  EXPECT_DOUBLE_EQ(total_area(V, F), 1.0);
  Tris G(3, 3);
  G << 0, 1, 2, 0, 3, 2, 1, 4, 2;  // (1,0), (10,0), (1,1): the angle at (10, 0) is atan(1/9)
  EXPECT_NEAR(min_angle_degrees(V, G), std::atan(1.0 / 9.0) * 180.0 / M_PI, 1e-12);
  EXPECT_DOUBLE_EQ(total_area(V, G), 1.0 + 4.5);
}

TEST(TriangleQuality, EmptyMeshGivesZero) {
  EXPECT_EQ(min_angle_degrees(Points2(0, 2), Tris(0, 3)), 0.0);
  EXPECT_EQ(total_area(Points2(0, 2), Tris(0, 3)), 0.0);
}

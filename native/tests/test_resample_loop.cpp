#include "livecanvas/resample_loop.h"
#include "shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

using namespace livecanvas;
using namespace livecanvas::test;

namespace {

double longest_edge(const Loop& loop) {
  double longest = 0.0;
  for (Eigen::Index i = 0; i < loop.rows(); ++i) longest = std::max(longest, (loop.row((i + 1) % loop.rows()) - loop.row(i)).norm());
  return longest;
}

bool has_point(const Loop& loop, double x, double y) {
  for (Eigen::Index i = 0; i < loop.rows(); ++i)
    if (loop(i, 0) == x && loop(i, 1) == y) return true;
  return false;
}

}  // namespace

TEST(ResampleLoop, SplitsLongEdgesIntoEqualPiecesAndKeepsTheShape) {
  const Loop square = rectangle(0, 0, 10, 10);
  const Loop out = resample_loop(square, 3.0);
  EXPECT_EQ(out.rows(), 16);  // each side of 10 in ceil(10 / 3) = 4 pieces of 2.5
  EXPECT_LE(longest_edge(out), 3.0);
  EXPECT_NEAR(longest_edge(out), 2.5, 1e-12);
  for (Eigen::Index i = 0; i < square.rows(); ++i) EXPECT_TRUE(has_point(out, square(i, 0), square(i, 1)));
  EXPECT_DOUBLE_EQ(signed_area(out), 100.0);
}

TEST(ResampleLoop, ShortEdgesAreLeftAlone) {
  const Loop loop = circle(0, 0, 1, 40);
  const Loop out = resample_loop(loop, 1.0);
  EXPECT_EQ(out, loop);
}

TEST(ResampleLoop, RejectsANonPositiveEdgeLength) {
  EXPECT_THROW(resample_loop(rectangle(0, 0, 1, 1), 0.0), std::invalid_argument);
  EXPECT_THROW(resample_loop_uniform(rectangle(0, 0, 1, 1), -1.0), std::invalid_argument);
}

TEST(ResampleLoopUniform, KeepsCornersAndSpacesPointsEvenly) {
  // A square outline sampled unevenly: 1 and 9 along the bottom side.
  Loop loop(5, 2);
  loop << 0, 0, 1, 0, 10, 0, 10, 10, 0, 10;
  const Loop out = resample_loop_uniform(loop, 2.5);
  EXPECT_EQ(out.rows(), 16);
  for (double x : {0.0, 10.0})
    for (double y : {0.0, 10.0}) EXPECT_TRUE(has_point(out, x, y)) << x << ", " << y;
  EXPECT_FALSE(has_point(out, 1, 0));  // not a corner: not kept
  EXPECT_NEAR(longest_edge(out), 2.5, 1e-9);
  EXPECT_NEAR(signed_area(out), 100.0, 1e-9);
}

TEST(ResampleLoopUniform, AFinelySampledCircleGetsEdgesOfTheTargetLength) {
  const Loop loop = circle(0, 0, 10, 2000);
  const Loop out = resample_loop_uniform(loop, 1.0);
  // Perimeter ≈ 62.8: about 63 edges, each close to 1.
  EXPECT_NEAR(static_cast<double>(out.rows()), 63.0, 1.0);
  for (Eigen::Index i = 0; i < out.rows(); ++i) {
    const double edge = (out.row((i + 1) % out.rows()) - out.row(i)).norm();
    EXPECT_NEAR(edge, 1.0, 0.02);
  }
  // The chords cut the curve: about (2/3)·edge·sagitta = 1/120 per edge lost, 0.5 in all.
  EXPECT_LT(signed_area(out), polygon_area(10, 2000));
  EXPECT_GT(signed_area(out), polygon_area(10, 2000) - 1.0);
}

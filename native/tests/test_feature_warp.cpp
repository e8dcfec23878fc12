#include "livecanvas/feature_warp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace livecanvas;

namespace {

using Lines = Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>;

Points2 points() {
  Points2 V(5, 2);
  V << 0, 0, 3, 1, -2, 4, 5, -3, 1, 1;
  return V;
}

}  // namespace

TEST(FeatureWarp, LinesThatStayPutMoveNothing) {
  Lines L(2, 4);
  L << 0, 0, 4, 0, 0, 2, 0, 6;
  FeatureWarpData d;
  feature_warp_precompute(points(), L, {}, d);
  Points2 U;
  feature_warp_solve(d, L, U);
  EXPECT_LT((U - points()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(FeatureWarp, MovingEveryLineTheSameWayMovesEveryPointSo) {
  Lines L(2, 4);
  L << 0, 0, 4, 0, 0, 2, 0, 6;
  Lines moved = L;
  moved.col(0).array() += 2.5;
  moved.col(2).array() += 2.5;
  moved.col(1).array() -= 1.0;
  moved.col(3).array() -= 1.0;
  FeatureWarpData d;
  feature_warp_precompute(points(), L, {}, d);
  Points2 U;
  feature_warp_solve(d, moved, U);
  const Points2 expected = points().rowwise() + Eigen::RowVector2d(2.5, -1.0);
  EXPECT_LT((U - expected).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(FeatureWarp, OneLineTurnedAndStretchedGivesASimilarityWithUniformScale) {
  Lines L(1, 4);
  L << 0, 0, 1, 0;
  Lines target(1, 4);
  target << 1, 1, 1, 3;  // turned a quarter, twice as long, its start moved to (1, 1)
  FeatureWarpParameters p;
  p.uniform_scale = true;
  FeatureWarpData d;
  feature_warp_precompute(points(), L, p, d);
  Points2 U;
  feature_warp_solve(d, target, U);
  for (Eigen::Index i = 0; i < U.rows(); ++i) {
    const double x = points()(i, 0), y = points()(i, 1);
    EXPECT_NEAR(U(i, 0), 1 - 2 * y, 1e-12) << i;
    EXPECT_NEAR(U(i, 1), 1 + 2 * x, 1e-12) << i;
  }
  // Without uniform_scale the distance from the line is kept, not doubled (Beier–Neely).
  feature_warp_precompute(points(), L, {}, d);
  feature_warp_solve(d, target, U);
  EXPECT_NEAR(U(1, 0), 1 - 1.0, 1e-12);  // (3, 1): 1 from the line, stays 1 from it
  EXPECT_NEAR(U(1, 1), 1 + 6.0, 1e-12);
}

TEST(FeatureWarp, RejectsZeroLengthAndMissingLines) {
  FeatureWarpData d;
  Lines zero(1, 4);
  zero << 1, 1, 1, 1;
  EXPECT_THROW(feature_warp_precompute(points(), zero, {}, d), std::invalid_argument);
  EXPECT_THROW(feature_warp_precompute(points(), Lines(0, 4), {}, d), std::invalid_argument);
  Lines L(1, 4);
  L << 0, 0, 1, 0;
  feature_warp_precompute(points(), L, {}, d);
  Points2 U;
  EXPECT_THROW(feature_warp_solve(d, Lines(2, 4), U), std::invalid_argument);
}

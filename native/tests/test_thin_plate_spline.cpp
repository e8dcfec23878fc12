#include "livecanvas/thin_plate_spline.h"

#include <gtest/gtest.h>

#include <stdexcept>

using namespace livecanvas;

namespace {

// A 9 by 9 grid over [0, 8]² and five controls among its vertices.
Points2 grid() {
  Points2 V(81, 2);
  for (int j = 0; j < 9; ++j)
    for (int i = 0; i < 9; ++i) V.row(9 * j + i) << i, j;
  return V;
}

Points2 controls() {
  Points2 C(5, 2);
  C << 0, 0, 8, 0, 8, 8, 0, 8, 4, 4;
  return C;
}

}  // namespace

TEST(ThinPlateSpline, InterpolatesTheControlsExactly) {
  TpsData d;
  tps_precompute(grid(), controls(), 0.0, d);
  Points2 targets = controls();
  targets.row(4) << 5, 3;  // pull the middle
  Points2 U;
  tps_solve(d, targets, U);
  ASSERT_EQ(U.rows(), 81);
  const int at[] = {0, 8, 80, 72, 40};  // the controls' vertices in the grid
  for (int c = 0; c < 5; ++c) EXPECT_LT((U.row(at[c]) - targets.row(c)).norm(), 1e-9) << c;
  // Vertices near the pulled control move most, those near the fixed corners least.
  EXPECT_GT((U.row(41) - grid().row(41)).norm(), 0.8);
  EXPECT_LT((U.row(1) - grid().row(1)).norm(), 0.5);
}

TEST(ThinPlateSpline, ReproducesAffineMapsEverywhere) {
  TpsData d;
  tps_precompute(grid(), controls(), 0.0, d);
  Eigen::Matrix2d A;
  A << 1.2, -0.4, 0.3, 0.9;
  const Eigen::RowVector2d t(-3, 7);
  const Points2 targets = (controls() * A.transpose()).rowwise() + t;
  Points2 U;
  tps_solve(d, targets, U);
  const Points2 expected = (grid() * A.transpose()).rowwise() + t;
  EXPECT_LT((U - expected).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(ThinPlateSpline, RegularizationTradesExactnessForSmoothness) {
  TpsData exact, smooth;
  tps_precompute(grid(), controls(), 0.0, exact);
  tps_precompute(grid(), controls(), 10.0, smooth);
  Points2 targets = controls();
  targets.row(4) << 6, 4;
  Points2 U, W;
  tps_solve(exact, targets, U);
  tps_solve(smooth, targets, W);
  const double miss = (W.row(40) - targets.row(4)).norm();
  EXPECT_LT((U.row(40) - targets.row(4)).norm(), 1e-9);
  EXPECT_GT(miss, 0.1);  // the regularised spline no longer reaches the pulled control
  EXPECT_LT(miss, 2.0);
}

TEST(ThinPlateSpline, NeedsThreeControlsOffOneLine) {
  TpsData d;
  Points2 line(3, 2);
  line << 0, 0, 1, 1, 2, 2;
  EXPECT_THROW(tps_precompute(grid(), line, 0.0, d), std::invalid_argument);
  EXPECT_THROW(tps_precompute(grid(), controls(), -1.0, d), std::invalid_argument);
  tps_precompute(grid(), controls(), 0.0, d);
  Points2 U;
  EXPECT_THROW(tps_solve(d, Points2(4, 2), U), std::invalid_argument);
}

#include "livecanvas/thin_plate_spline.h"

#include "invalid_argument.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

using namespace livecanvas;
using livecanvas::test::refused_with;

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

namespace {

// A 17 by 17 grid over [0, 16]² with three handles' worth of controls: the left and right
// columns and a square in the middle.
struct Groups {
  Points2 V, controls;
  std::vector<int> first;
  HandleTransforms maps;
};

Groups groups() {
  Groups g;
  g.V.resize(17 * 17, 2);
  for (int j = 0; j < 17; ++j)
    for (int i = 0; i < 17; ++i) g.V.row(17 * j + i) << i, j;
  g.controls.resize(22, 2);
  for (int j = 0; j < 9; ++j) g.controls.row(j) << 0, 2 * j;
  for (int j = 0; j < 9; ++j) g.controls.row(9 + j) << 16, 2 * j;
  g.controls.row(18) << 7, 7;
  g.controls.row(19) << 9, 7;
  g.controls.row(20) << 9, 9;
  g.controls.row(21) << 7, 9;
  g.first = {0, 9, 18, 22};
  const double a = 0.6, c = std::cos(a), s = std::sin(a);
  g.maps.resize(6, 3);
  g.maps << 1, 0, 0, 0, 1, 0,                          // left: still
      c, -s, 3, s, c, -2,                               // right: turned and moved
      1.3, 0.4, -1, 0, 0.8, 2.5;                        // middle: sheared and scaled
  return g;
}

Points2 mapped_controls(const Groups& g) {
  Points2 targets(g.controls.rows(), 2);
  for (std::size_t h = 0; h + 1 < g.first.size(); ++h)
    for (int k = g.first[h]; k < g.first[h + 1]; ++k) {
      const auto T = g.maps.middleRows<2>(2 * h);
      targets.row(k) = (T.leftCols<2>() * g.controls.row(k).transpose() + T.col(2)).transpose();
    }
  return targets;
}

}  // namespace

TEST(ThinPlateSpline, AffineResponseGivesTheSplineThroughTheMappedControls) {
  const Groups g = groups();
  TpsData d;
  tps_precompute(g.V, g.controls, 0.0, d);
  tps_precompute_affine_response(g.controls, g.first, 0, d);
  ASSERT_EQ(d.affine_response.cols(), 9) << "3 groups of 22 controls: the response is the cheaper frame";
  const Points2 targets = mapped_controls(g);
  Points2 expected, U;
  tps_solve(d, targets, expected);
  tps_solve_affine(d, g.maps, targets, U);
  ASSERT_EQ(U.rows(), g.V.rows());
  EXPECT_LT((U - expected).cwiseAbs().maxCoeff(), 1e-9) << (U - expected).cwiseAbs().maxCoeff();
  // And through the controls themselves, as the spline must.
  EXPECT_LT((U.row(17 * 7 + 7) - targets.row(18)).norm(), 1e-9);
  EXPECT_LT((U.row(16) - targets.row(9)).norm(), 1e-9);
}

TEST(ThinPlateSpline, AffineResponseIsTheSameForAnyThreadCount) {
  // 4,900 vertices: 20 runs of rows, shared out differently by each thread count.
  Groups g = groups();
  g.V.resize(70 * 70, 2);
  for (int j = 0; j < 70; ++j)
    for (int i = 0; i < 70; ++i) g.V.row(70 * j + i) << 16.0 * i / 69.0, 16.0 * j / 69.0;
  const Points2 targets = mapped_controls(g);
  Points2 reference;
  for (const int threads : {1, 2, 3, 7, 0}) {
    TpsData d;
    tps_precompute(g.V, g.controls, 0.5, d);
    tps_precompute_affine_response(g.controls, g.first, threads, d);
    Points2 U;
    tps_solve_affine(d, g.maps, targets, U);
    if (reference.size() == 0) reference = U;
    EXPECT_TRUE(U == reference) << threads << " threads";
  }
}

TEST(ThinPlateSpline, AffineResponseKeepsTheRegularisedSpline) {
  const Groups g = groups();
  const Points2 targets = mapped_controls(g);
  for (const double lambda : {0.5, 10.0}) {
    TpsData d;
    tps_precompute(g.V, g.controls, lambda, d);
    tps_precompute_affine_response(g.controls, g.first, 0, d);
    Points2 expected, U;
    tps_solve(d, targets, expected);
    tps_solve_affine(d, g.maps, targets, U);
    EXPECT_LT((U - expected).cwiseAbs().maxCoeff(), 1e-9) << "lambda " << lambda;
    // Regularised, the spline no longer passes through the turned handle's controls.
    EXPECT_GT((U.row(16) - targets.row(9)).norm(), 1e-3) << "lambda " << lambda;
  }
}

TEST(ThinPlateSpline, ReusedDataForgetsTheEarlierResponseAndMap) {
  const Groups g = groups();
  TpsData d;
  tps_precompute(g.V, g.controls, 0.0, d);
  tps_precompute_affine_response(g.controls, g.first, 0, d);
  Points2 U;
  tps_solve(d, mapped_controls(g), U);  // makes the #V by #C map
  ASSERT_EQ(d.target_map->matrix.rows(), g.V.rows());
  // The same data for another mesh and controls: nothing of the first may be used.
  tps_precompute(grid(), controls(), 0.0, d);
  EXPECT_TRUE(d.group_first.empty());
  EXPECT_EQ(d.affine_response.size(), 0);
  EXPECT_EQ(d.target_map->matrix.size(), 0);
  Points2 targets = controls();
  targets.row(4) << 5, 3;
  tps_solve(d, targets, U);
  ASSERT_EQ(U.rows(), 81);
  EXPECT_LT((U.row(40) - targets.row(4)).norm(), 1e-9);
}

TEST(ThinPlateSpline, AffineResponseIsSkippedWhereTheMapIsCheaper) {
  // Five groups of one control: 15 response columns against the map's 5.
  TpsData d;
  tps_precompute(grid(), controls(), 0.0, d);
  tps_precompute_affine_response(controls(), {0, 1, 2, 3, 4, 5}, 0, d);
  EXPECT_EQ(d.affine_response.size(), 0);
  HandleTransforms maps = HandleTransforms::Zero(10, 3);
  for (int h = 0; h < 5; ++h) maps.middleRows<2>(2 * h) << 1, 0, 0.1 * h, 0, 1, -0.2 * h;
  Points2 targets = controls();
  for (int h = 0; h < 5; ++h) targets.row(h) += Eigen::RowVector2d(0.1 * h, -0.2 * h);
  Points2 expected, U;
  tps_solve(d, targets, expected);
  tps_solve_affine(d, maps, targets, U);
  EXPECT_TRUE(U == expected);
}

TEST(ThinPlateSpline, AffineResponseChecksItsInputs) {
  const Groups g = groups();
  TpsData d;
  tps_precompute(g.V, g.controls, 0.0, d);
  EXPECT_THROW(tps_precompute_affine_response(g.controls, {0, 9, 21}, 0, d), std::invalid_argument);
  EXPECT_THROW(tps_precompute_affine_response(g.controls, {0, 12, 9, 22}, 0, d), std::invalid_argument);
  EXPECT_THROW(tps_precompute_affine_response(g.controls.topRows(21), {0, 9, 18, 21}, 0, d), std::invalid_argument);
  EXPECT_THROW(tps_precompute_affine_response(g.controls, g.first, -1, d), std::invalid_argument);
  // Other controls of the same count: their spline would give wrong poses.
  EXPECT_THROW(tps_precompute_affine_response(2.0 * g.controls, g.first, 0, d), std::invalid_argument);
  tps_precompute_affine_response(g.controls, g.first, 0, d);
  const Points2 targets = mapped_controls(g);
  Points2 U;
  EXPECT_THROW(tps_solve_affine(d, g.maps.topRows(4), targets, U), std::invalid_argument);
  HandleTransforms bad = g.maps;
  bad(3, 2) = std::nan("");
  EXPECT_TRUE(refused_with([&] { tps_solve_affine(d, bad, targets, U); }, {"not finite"}));
}

#include "livecanvas/arap.h"

#include "invalid_argument.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace livecanvas;

namespace {

// An n by m grid of unit squares, each cut in two triangles: vertex (i, j) is i + (n + 1)·j.
struct Grid {
  Points2 V;
  Triangles3 F;
};

Grid grid(int n, int m) {
  Grid g;
  g.V.resize((n + 1) * (m + 1), 2);
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i <= n; ++i) g.V.row(i + (n + 1) * j) << i, j;
  g.F.resize(2 * n * m, 3);
  int f = 0;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = i + (n + 1) * j, b = a + 1, c = a + n + 1, d = c + 1;
      g.F.row(f++) << a, b, d;
      g.F.row(f++) << a, d, c;
    }
  return g;
}

Points2 rotated(const Points2& P, double angle, double tx, double ty) {
  Points2 out(P.rows(), 2);
  const double c = std::cos(angle), s = std::sin(angle);
  for (Eigen::Index i = 0; i < P.rows(); ++i) out.row(i) << c * P(i, 0) - s * P(i, 1) + tx, s * P(i, 0) + c * P(i, 1) + ty;
  return out;
}

// The deformed grid with the constrained vertices at their targets.
Points2 deform(const Grid& g, const std::vector<int>& constrained, const Points2& targets) {
  ArapData d;
  arap_precompute(g.V, g.F, constrained, d);
  Points2 U;
  arap_solve(d, targets, U);
  return U;
}

}  // namespace

TEST(Arap, RigidMotionOfTheConstraintsMovesTheMeshRigidly) {
  const Grid g = grid(6, 2);
  const std::vector<int> constrained = {0, 6, 14, 20};  // the four corners
  const Points2 moved = rotated(g.V, 0.7, 3.0, -1.0);
  Points2 targets(4, 2);
  for (int k = 0; k < 4; ++k) targets.row(k) = moved.row(constrained[k]);
  const Points2 U = deform(g, constrained, targets);
  EXPECT_LT((U - moved).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Arap, ConstrainedVerticesReachTheirTargetsAndTheRestBendsWithoutStretching) {
  // A 10 by 1 bar, its left end fixed, its right end lifted by 3: the bar bends.
  const Grid g = grid(10, 1);
  const std::vector<int> constrained = {0, 11, 10, 21};
  Points2 targets(4, 2);
  targets << 0, 0, 0, 1, 10, 3, 10, 4;
  const Points2 U = deform(g, constrained, targets);
  for (int k = 0; k < 4; ++k) EXPECT_LT((U.row(constrained[k]) - targets.row(k)).norm(), 1e-12) << k;
  // The middle moved up, between the ends.
  EXPECT_GT(U(5, 1), 0.5);
  EXPECT_LT(U(5, 1), 2.5);
  // As rigid as possible: the bottom edges keep about their rest length 1 (a stretch-free
  // bend of a bar of length 10 to span sqrt(10² + 3²) shortens nothing by more than a bit).
  for (int i = 0; i < 10; ++i) EXPECT_NEAR((U.row(i + 1) - U.row(i)).norm(), 1.0, 0.15) << i;
}

TEST(Arap, ScaleFreeStepRotatesAndScalesButTheFullSolveKeepsSize) {
  // Pull the two ends of a bar apart to twice its length: step 1 (similarity-invariant)
  // scales every triangle by about 2, step 2 brings them back to rest size.
  const Grid g = grid(8, 1);
  const std::vector<int> constrained = {0, 9, 8, 17};
  ArapData d;
  arap_precompute(g.V, g.F, constrained, d);
  Points2 targets(4, 2);
  targets << 0, 0, 0, 2, 16, 0, 16, 2;
  Points2 scale_free, full;
  arap_solve_scale_free(d, targets, scale_free);
  arap_solve(d, targets, full);
  EXPECT_NEAR(scale_free(13, 1) - scale_free(4, 1), 2.0, 1e-6);  // the middle column, doubled
  EXPECT_LT(full(13, 1) - full(4, 1), 1.6);                         // nearer its rest height 1
}

TEST(Arap, RefusesMalformedInputs) {
  const Grid g = grid(2, 2);
  ArapData d;
  Points2 bad = g.V;
  bad(3, 0) = std::nan("");
  EXPECT_TRUE(livecanvas::test::refused_with([&] { arap_precompute(bad, g.F, {0, 8}, d); }, {"ARAP: vertex 3 is not finite"}));
  Triangles3 out_of_range = g.F;
  out_of_range(0, 0) = 99;
  EXPECT_TRUE(livecanvas::test::refused_with([&] { arap_precompute(g.V, out_of_range, {0, 8}, d); },
                                             {"ARAP: triangle 0 names vertex 99 of 9"}));
  arap_precompute(g.V, g.F, {0, 8}, d);
  Points2 U;
  EXPECT_THROW(arap_solve(d, Points2(3, 2), U), std::invalid_argument);
}

TEST(Arap, ClosedFormFitIsTheTriangleItself) {
  // A step-1 triangle that already has the rest shape fits itself exactly.
  const double x = 0.3, y = 0.8;  // v2 = v0 + x (v1 − v0) + y (v1 − v0)⊥
  Eigen::Matrix<double, 6, 1> v;
  const double v0x = 1, v0y = 2, v1x = 4, v1y = 3;
  const double ex = v1x - v0x, ey = v1y - v0y;
  v << v0x, v0y, v1x, v1y, v0x + x * ex - y * ey, v0y + x * ey + y * ex;
  const double shrink = 1.0 / (1.0 + (1 - x) * (1 - x) + x * x + 2 * y * y);
  const Eigen::Vector4d w = arap_fit_triangle(x, y, shrink, v);
  EXPECT_TRUE(w.isApprox(v.head<4>(), 1e-12)) << w.transpose();
}

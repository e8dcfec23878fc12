#include "livecanvas/handles.h"

#include "invalid_argument.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

using namespace livecanvas;

namespace {

Points2 square() {
  Points2 V(4, 2);
  V << 0, 0, 1, 0, 1, 1, 0, 1;
  return V;
}

std::string error_of(const Points2& V, const HandleSets& h) {
  return test::invalid_argument_message([&] { layout_handles(V, h); });
}

}  // namespace

TEST(Handles, LayoutListsVerticesHandleByHandle) {
  const HandleLayout l = layout_handles(square(), {{2, 0}, {3}});
  EXPECT_EQ(l.constrained, (std::vector<int>{2, 0, 3}));
  EXPECT_EQ(l.handle_of, (std::vector<int>{0, 0, 1}));
  EXPECT_EQ(l.first, (std::vector<int>{0, 2, 3}));
}

TEST(Handles, LayoutSaysWhatIsWrong) {
  const Points2 V = square();
  EXPECT_EQ(error_of(V, {}), "no handles");
  EXPECT_EQ(error_of(V, {{0}, {}}), "handle 1 has no vertices");
  EXPECT_EQ(error_of(V, {{0, 4}}), "handle 0 names vertex 4, but the mesh has 4 vertices");
  EXPECT_EQ(error_of(V, {{1, 1}}), "handle 0 lists vertex 1 twice");
  EXPECT_EQ(error_of(V, {{1}, {2, 1}}), "vertex 1 is in two handles (0 and 1)");
  Points2 same = V;
  same.row(1) = same.row(0);
  EXPECT_EQ(error_of(same, {{0}, {1}}), "all handles are at the same point; move them apart");
}

TEST(Handles, TargetsApplyEachHandlesMap) {
  const Points2 V = square();
  const HandleLayout l = layout_handles(V, {{1, 2}, {3}});
  HandleTransforms T(4, 3);
  T << 0, -1, 5,  // handle 0: a quarter turn, then up 5 and right... (x, y) → (5 − y, x + 1)
      1, 0, 1,    //
      2, 0, 0,    // handle 1: x doubled
      0, 1, 0;
  const Points2 targets = handle_targets(V, l, T);
  Points2 expected(3, 2);
  expected << 5, 2, 4, 2, 0, 1;
  EXPECT_EQ(targets, expected);
  EXPECT_THROW(handle_targets(V, l, HandleTransforms(2, 3)), std::invalid_argument);
}

TEST(Handles, FitAffineFromThreeTwoAndOnePoints) {
  Eigen::Matrix<double, 2, 3> A;
  A << 2, 0.5, 3, -1, 1.5, -2;
  const Points2 rest = square();
  Points2 moved(4, 2);
  for (int i = 0; i < 4; ++i) moved.row(i) = (A.leftCols<2>() * rest.row(i).transpose() + A.col(2)).transpose();
  EXPECT_TRUE(fit_affine(rest, moved).isApprox(A, 1e-12));

  // Two points: the similarity through them (here a quarter turn, scale 2, shift).
  Points2 two(2, 2), two_moved(2, 2);
  two << 0, 0, 1, 0;
  two_moved << 3, 3, 3, 5;
  Eigen::Matrix<double, 2, 3> S;
  S << 0, -2, 3, 2, 0, 3;
  EXPECT_TRUE(fit_affine(two, two_moved).isApprox(S, 1e-12));

  // One point: a translation.
  Points2 one(1, 2), one_moved(1, 2);
  one << 4, 4;
  one_moved << 1, 6;
  Eigen::Matrix<double, 2, 3> T;
  T << 1, 0, -3, 0, 1, 2;
  EXPECT_TRUE(fit_affine(one, one_moved).isApprox(T, 1e-12));
}

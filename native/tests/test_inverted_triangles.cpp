#include "livecanvas/inverted_triangles.h"

#include "invalid_argument.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace livecanvas;

namespace {

// A unit square cut in two: triangle 0 is wound anti-clockwise, triangle 1 clockwise, so that
// the check is seen to judge each triangle against its own rest orientation.
struct Square {
  Points2 V;
  Triangles3 F;
};

Square square() {
  Square s;
  s.V.resize(4, 2);
  s.V << 0, 0, 1, 0, 1, 1, 0, 1;
  s.F.resize(2, 3);
  s.F << 0, 1, 2, 0, 3, 2;
  return s;
}

}  // namespace

TEST(InvertedTriangles, NoneAtRestOrUnderARigidMotionWhateverTheWinding) {
  const Square s = square();
  EXPECT_TRUE(inverted_triangles(s.V, s.V, s.F).empty());
  Points2 U(4, 2);
  const double c = std::cos(2.0), n = std::sin(2.0);
  for (int i = 0; i < 4; ++i) U.row(i) << c * s.V(i, 0) - n * s.V(i, 1) + 5, n * s.V(i, 0) + c * s.V(i, 1) - 1;
  EXPECT_EQ(count_inverted_triangles(s.V, U, s.F), 0);
  EXPECT_NEAR(smallest_area_ratio(s.V, U, s.F), 1.0, 1e-12);
}

TEST(InvertedTriangles, AMirrorInvertsEveryTriangle) {
  const Square s = square();
  Points2 U = s.V;
  U.col(0) *= -1.0;
  EXPECT_EQ(inverted_triangles(s.V, U, s.F), (std::vector<int>{0, 1}));
  EXPECT_NEAR(smallest_area_ratio(s.V, U, s.F), -1.0, 1e-12);
}

TEST(InvertedTriangles, AVertexPushedAcrossTheDiagonalFlipsOnlyItsTriangle) {
  const Square s = square();
  Points2 U = s.V;
  U.row(1) << 0.8, 1.6;  // vertex 1 past the diagonal 0–2: triangle 0 turns over, 1 is untouched
  EXPECT_EQ(inverted_triangles(s.V, U, s.F), (std::vector<int>{0}));
  EXPECT_EQ(count_inverted_triangles(s.V, U, s.F), 1);
  // Signed area of (0,0), (0.8,1.6), (1,1) is (0.8 − 1.6)/2 = −0.4 against +0.5 at rest.
  EXPECT_NEAR(smallest_area_ratio(s.V, U, s.F), -0.8, 1e-12);
}

TEST(InvertedTriangles, AFractionAlsoCountsSquashedAndCollapsedTriangles) {
  const Square s = square();
  Points2 U = s.V;
  U.row(1) << 0.5, 0.5;   // on the diagonal: triangle 0 collapsed to a line
  EXPECT_EQ(inverted_triangles(s.V, U, s.F), (std::vector<int>{0}));
  U.row(1) << 0.6, 0.5;  // a tenth of its rest area left (0.05 of 0.5)
  EXPECT_EQ(count_inverted_triangles(s.V, U, s.F), 0);
  EXPECT_EQ(count_inverted_triangles(s.V, U, s.F, 0.2), 1);
  EXPECT_EQ(count_inverted_triangles(s.V, U, s.F, 0.05), 0);
}

TEST(InvertedTriangles, ZeroAreaRestTrianglesAndBrokenPositions) {
  Square s = square();
  s.F.conservativeResize(3, 3);
  s.F.row(2) << 0, 1, 1;  // no rest area: no orientation, never counted
  Points2 U = s.V;
  EXPECT_EQ(count_inverted_triangles(s.V, U, s.F), 0);
  U(2, 0) = std::nan("");  // a failed solve is not a good triangle
  EXPECT_EQ(inverted_triangles(s.V, U, s.F), (std::vector<int>{0, 1}));
}

TEST(InvertedTriangles, RefusesMalformedInputs) {
  const Square s = square();
  EXPECT_THROW(inverted_triangles(s.V, Points2(3, 2), s.F), std::invalid_argument);
  Triangles3 bad = s.F;
  bad(1, 2) = 4;
  EXPECT_TRUE(livecanvas::test::refused_with([&] { count_inverted_triangles(s.V, s.V, bad); },
                                             {"inverted triangles: triangle 1 names vertex 4 of 4"}));
  EXPECT_TRUE(livecanvas::test::refused_with([&] { inverted_triangles(s.V, s.V, s.F, 1.0); },
                                             {"inverted triangles: min_fraction must be below 1"}));
  EXPECT_THROW(inverted_triangles(s.V, s.V, s.F, std::nan("")), std::invalid_argument);
}

TEST(InvertedTriangles, RestAreasMadeOnceCountTheSameForEveryPose) {
  Square s = square();
  s.F.conservativeResize(3, 3);
  s.F.row(2) << 0, 1, 1;  // of no rest area
  const RestAreas rest = rest_areas(s.V, s.F);
  EXPECT_EQ(rest.vertex_count, 4);
  EXPECT_EQ(rest.twice(2), 0.0);
  Points2 U = s.V;
  const double poses[][2] = {{1, 0}, {0.8, 1.6}, {0.5, 0.5}, {0.6, 0.5}, {-3, 2}};
  for (const auto& p : poses) {
    U.row(1) << p[0], p[1];
    for (const double fraction : {0.0, 0.05, 0.2, -1.0})
      EXPECT_EQ(count_inverted_triangles(rest, U, s.F, fraction), count_inverted_triangles(s.V, U, s.F, fraction))
          << p[0] << ", " << p[1] << " at " << fraction;
  }
  U(2, 0) = std::nan("");
  EXPECT_EQ(count_inverted_triangles(rest, U, s.F), 2);
  EXPECT_THROW(count_inverted_triangles(rest, Points2(3, 2), s.F), std::invalid_argument);
  EXPECT_THROW(count_inverted_triangles(rest, U, square().F), std::invalid_argument);
  EXPECT_THROW(count_inverted_triangles(rest, U, s.F, 1.0), std::invalid_argument);
  Triangles3 bad = s.F;
  bad(1, 2) = 4;
  EXPECT_THROW(rest_areas(s.V, bad), std::invalid_argument);
}

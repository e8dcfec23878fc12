#include "livecanvas/filled_region.h"
#include "livecanvas/oriented_region.h"
#include "livecanvas/validate_region.h"
#include "invalid_argument.h"
#include "shapes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace livecanvas;
using namespace livecanvas::test;

namespace {

Loop loop_of(std::initializer_list<std::pair<double, double>> points) {
  Loop loop(static_cast<Eigen::Index>(points.size()), 2);
  Eigen::Index i = 0;
  for (const auto& p : points) loop.row(i++) << p.first, p.second;
  return loop;
}

// A pentagram: each tip winds once, the pentagon in the middle twice.
Loop pentagram(double r) {
  Loop loop(5, 2);
  for (int i = 0; i < 5; ++i) {
    const double t = M_PI / 2 + 4.0 * M_PI * i / 5;
    loop.row(i) << r * std::cos(t), r * std::sin(t);
  }
  return loop;
}

}  // namespace

TEST(FilledRegion, SimpleLoopIsUnchangedInAreaAndOrientedCounterClockwise) {
  const Region r = filled_region({circle(0, 0, 1, 64, /*clockwise=*/true)}, FillRule::NonZero);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].rows(), 64);
  EXPECT_GT(signed_area(r[0]), 0.0);
  EXPECT_NEAR(area_of(r), polygon_area(1, 64), 1e-12);
}

TEST(FilledRegion, BowtieBecomesTwoTrianglesThatDoNotTouch) {
  // Crosses itself at (1, 1): two triangles of area 1 each, wound in opposite directions.
  const Region r = filled_region({loop_of({{0, 0}, {2, 2}, {2, 0}, {0, 2}})}, FillRule::NonZero);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_NEAR(area_of(r), 2.0, 1e-5);
  EXPECT_NO_THROW(validate_region(r));
}

TEST(FilledRegion, PentagramNonZeroFillsTheMiddleEvenOddDoesNot) {
  const Loop star = pentagram(1.0);
  const Region nonzero = filled_region({star}, FillRule::NonZero);
  const Region even_odd = filled_region({star}, FillRule::EvenOdd);
  // The inner pentagon's circumradius is r·cos(72°)/cos(36°).
  const double inner = polygon_area(std::cos(2 * M_PI / 5) / std::cos(M_PI / 5), 5);
  ASSERT_EQ(nonzero.size(), 1u);  // one outline of ten corners
  EXPECT_EQ(nonzero[0].rows(), 10);
  EXPECT_NEAR(area_of(nonzero) - area_of(even_odd), inner, 1e-5);
  EXPECT_NO_THROW(validate_region(nonzero));
  EXPECT_NO_THROW(validate_region(even_odd));
}

TEST(FilledRegion, LassoThatOverlapsItselfCoversItsArea) {
  // A lasso that goes round a square twice winds twice inside: still the square.
  Loop twice(8, 2);
  twice << 0, 0, 1, 0, 1, 1, 0, 1, 0, 0, 1, 0, 1, 1, 0, 1;
  const Region r = filled_region({twice}, FillRule::NonZero);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_NEAR(area_of(r), 1.0, 1e-12);
  EXPECT_TRUE(filled_region({twice}, FillRule::EvenOdd).empty());
}

TEST(FilledRegion, LassoWithALoopInItsOutline) {
  // A square whose right side makes a small curl out and back across itself.
  const Loop curl = loop_of({{0, 0}, {4, 0}, {4, 2}, {5, 3}, {5, 2}, {4, 3}, {4, 4}, {0, 4}});
  const Region r = filled_region({curl}, FillRule::NonZero);
  EXPECT_NO_THROW(validate_region(r));
  // The square (16), the bulge from (4, 2) to the crossing at (4.5, 2.5) and back to (4, 3)
  // (0.25), and the curl beyond the crossing, (4.5, 2.5), (5, 3), (5, 2) (0.25).
  EXPECT_NEAR(area_of(r), 16.0 + 0.25 + 0.25, 1e-5);
  EXPECT_EQ(r.size(), 2u);  // the curl meets the rest only at the crossing
}

TEST(FilledRegion, LoopsThatTouchAtAPointBecomeSeparateValidLoops) {
  // A figure eight drawn as one loop through (1, 1) twice.
  const Loop eight = loop_of({{0, 0}, {1, 1}, {2, 0}, {3, 1}, {2, 2}, {1, 1}, {0, 2}, {-1, 1}});
  EXPECT_THROW(validate_region({eight}), std::invalid_argument);
  const Region r = filled_region({eight}, FillRule::NonZero);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_NO_THROW(validate_region(r));
  EXPECT_NEAR(area_of(r), 4.0, 1e-5);
}

TEST(FilledRegion, HoleTouchingItsOutlineStaysAHole) {
  // Two loops, even-odd: a square and a triangle inside it touching the square's bottom side.
  const Region input = {rectangle(0, 0, 4, 4), loop_of({{2, 0}, {3, 2}, {1, 2}})};
  EXPECT_THROW(validate_region(input), std::invalid_argument);
  const Region r = filled_region(input, FillRule::EvenOdd);
  EXPECT_NO_THROW(validate_region(r));
  EXPECT_NEAR(area_of(r), 16.0 - 2.0, 1e-5);
}

TEST(FilledRegion, CrossingLoopsEvenOddIsTheirSymmetricDifference) {
  const Region r = filled_region({rectangle(0, 0, 2, 2), rectangle(1, 1, 3, 3)}, FillRule::EvenOdd);
  EXPECT_NO_THROW(validate_region(r));
  EXPECT_NEAR(area_of(r), 6.0, 1e-5);
  EXPECT_NEAR(area_of(filled_region({rectangle(0, 0, 2, 2), rectangle(1, 1, 3, 3)}, FillRule::NonZero)), 7.0, 1e-5);
}

TEST(FilledRegion, NestedSameDirectionLoopsNonZeroFillsTheHole) {
  const Region loops = {rectangle(0, 0, 10, 10), rectangle(3, 3, 7, 7)};
  EXPECT_NEAR(area_of(filled_region(loops, FillRule::NonZero)), 100.0, 1e-12);
  EXPECT_NEAR(area_of(filled_region(loops, FillRule::EvenOdd)), 84.0, 1e-12);
}

TEST(FilledRegion, DegenerateInputsGiveNothing) {
  EXPECT_TRUE(filled_region({}, FillRule::NonZero).empty());
  EXPECT_TRUE(filled_region({loop_of({{1, 1}, {1, 1}, {1, 1}})}, FillRule::NonZero).empty());
  EXPECT_TRUE(filled_region({loop_of({{0, 0}, {1, 1}, {2, 2}})}, FillRule::NonZero).empty());  // collinear
}

TEST(FilledRegion, NonFiniteCoordinateIsNamed) {
  EXPECT_EQ(invalid_argument_message([] { filled_region({loop_of({{0, 0}, {1, NAN}, {1, 1}})}, FillRule::NonZero); }),
            "loop 0 point 1 has a coordinate that is not finite");
}

TEST(FilledRegion, Deterministic) {
  const Region a = filled_region({pentagram(3.0), circle(0.5, 0.2, 1.3, 40)}, FillRule::EvenOdd);
  const Region b = filled_region({pentagram(3.0), circle(0.5, 0.2, 1.3, 40)}, FillRule::EvenOdd);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(a[i] == b[i]);
}

TEST(FilledRegion, ToleranceRemovesTheHairlineEdgesOfAnOvershootingLasso) {
  // A wobbly closed stroke that runs 6 % past its start: the overshoot nearly retraces the
  // first part, crossing it at shallow angles a hair from the drawn points.
  const int n = 48;
  Loop lasso(n, 2);
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * M_PI * 1.06 * i / (n - 1);
    const double r = 1.0 + 0.08 * std::sin(3 * t) + 0.04 * std::cos(7 * t);
    lasso.row(i) << 1.3 * r * std::cos(t), r * std::sin(t);
  }
  const Region exact = filled_region({lasso}, FillRule::NonZero);
  const Region clean = filled_region({lasso}, FillRule::NonZero, 1e-3);
  ASSERT_EQ(clean.size(), 1u);
  EXPECT_NO_THROW(validate_region(clean));
  EXPECT_NEAR(area_of(clean), area_of(exact), 1e-3 * area_of(exact));
  double shortest = INFINITY;
  for (Eigen::Index i = 0; i < clean[0].rows(); ++i)
    shortest = std::min(shortest, (clean[0].row((i + 1) % clean[0].rows()) - clean[0].row(i)).norm());
  EXPECT_GT(shortest, 5e-3);  // exact: 1.1e-3, where the overshoot crosses next to a drawn point
}

TEST(FilledRegion, CoordinatesBeyondTheLimitAreRefused) {
  // The fuzz_regions input that reached undefined behaviour inside CGAL: a lasso with a point
  // at 1e300 among ordinary ones.
  Loop lasso(7, 2);
  lasso << 10.875, 1e300, -16, -16, -16, -16, -16, -16, -16, -16, -16, -16, -16, -16;
  EXPECT_TRUE(refused_with([&] { filled_region({lasso}, FillRule::NonZero); },
                           {"loop 0 point 0 lies farther than 1e12 from the origin"}));
}

TEST(FilledRegion, NegativeToleranceIsRefused) {
  EXPECT_THROW(filled_region({rectangle(0, 0, 1, 1)}, FillRule::NonZero, -1.0), std::invalid_argument);
}

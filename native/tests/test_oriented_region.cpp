#include "livecanvas/oriented_region.h"
#include "shapes.h"

#include <gtest/gtest.h>

using namespace livecanvas;
using namespace livecanvas::test;

TEST(OrientedRegion, OuterLoopsCounterClockwiseHolesClockwise) {
  // An outer square given clockwise, a hole given counter-clockwise, an island in the hole.
  const Loop outer = rectangle(0, 0, 10, 10).colwise().reverse();
  const Loop hole = rectangle(2, 2, 8, 8);
  const Loop island = rectangle(4, 4, 6, 6);
  std::vector<int> depth;
  const Region r = oriented_region({hole, outer, island}, &depth);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(depth, (std::vector<int>{1, 0, 2}));
  EXPECT_DOUBLE_EQ(signed_area(r[0]), -36.0);  // the hole, in input order
  EXPECT_DOUBLE_EQ(signed_area(r[1]), 100.0);
  EXPECT_DOUBLE_EQ(signed_area(r[2]), 4.0);
  // Reversed where needed, otherwise the same points.
  EXPECT_EQ(r[1], Loop(outer.colwise().reverse()));
  EXPECT_EQ(r[2], island);
}

TEST(OrientedRegion, RegionAreaSubtractsHolesAndAddsIslands) {
  const Region r = {rectangle(0, 0, 10, 10), rectangle(2, 2, 8, 8), rectangle(4, 4, 6, 6)};
  EXPECT_DOUBLE_EQ(region_area(r), 100.0 - 36.0 + 4.0);
  // Orientation of the input does not matter.
  const Region flipped = {Loop(rectangle(0, 0, 10, 10).colwise().reverse()), rectangle(2, 2, 8, 8),
                          Loop(rectangle(4, 4, 6, 6).colwise().reverse())};
  EXPECT_DOUBLE_EQ(region_area(flipped), 68.0);
}

TEST(OrientedRegion, SeparateLoopsAreAllOuter) {
  std::vector<int> depth;
  const Region r = oriented_region({circle(0, 0, 1, 32, true), circle(5, 0, 1, 32, true)}, &depth);
  EXPECT_EQ(depth, (std::vector<int>{0, 0}));
  EXPECT_GT(signed_area(r[0]), 0.0);
  EXPECT_GT(signed_area(r[1]), 0.0);
  EXPECT_NEAR(region_area(r), 2 * polygon_area(1, 32), 1e-12);
}

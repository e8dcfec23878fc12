#include "livecanvas/points.h"

#include <gtest/gtest.h>

using namespace livecanvas;

// The bindings map C-contiguous (N, 2) arrays onto Points2 without a copy: that needs
// x0, y0, x1, y1, … in memory, i.e. row-major storage of two columns.
TEST(Points, RowMajorTwoColumnsMapsAnInterleavedBuffer) {
  static_assert(Points2::ColsAtCompileTime == 2, "two columns, x and y");
  static_assert(Points2::IsRowMajor, "row-major, like a C-contiguous (N, 2) array");
  const double xy[] = {1.0, 2.0, 3.0, 4.0, 5.0, 6.0};
  const Eigen::Map<const Points2> p(xy, 3, 2);
  EXPECT_EQ(p(0, 0), 1.0);
  EXPECT_EQ(p(0, 1), 2.0);
  EXPECT_EQ(p(2, 0), 5.0);
  EXPECT_EQ(p(2, 1), 6.0);
  Points2 copy = p;
  EXPECT_EQ(copy.data()[3], 4.0);  // y of point 1, where numpy has it
}

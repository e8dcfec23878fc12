#include "livecanvas/bilinear_samples.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "invalid_argument.h"

using namespace livecanvas;

TEST(BilinearSamples, CentresGiveThePixelsAndMidpointsTheMeanAndTheEdgesExtend) {
  // A 2 x 2 image, row 0 at the bottom: red, green / blue, white.
  const std::vector<float> rgba = {1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 1, 1, 1, 1, 1};
  Points2 uv(5, 2);
  uv << 0.25, 0.25,  // the bottom-left pixel's centre
      0.75, 0.75,    // the top-right one's
      0.5, 0.25,     // halfway along the bottom row
      0.5, 0.5,      // the middle: the mean of all four
      -3.0, std::numeric_limits<double>::infinity();  // past the top-left corner: that pixel
  for (const int threads : {1, 2, 7}) {
    const Samples4 s = bilinear_samples(rgba.data(), 2, 2, uv, threads);
    ASSERT_EQ(s.rows(), 5);
    EXPECT_EQ(s.row(0), Eigen::RowVector4f(1, 0, 0, 1));
    EXPECT_EQ(s.row(1), Eigen::RowVector4f(1, 1, 1, 1));
    EXPECT_EQ(s.row(2), Eigen::RowVector4f(0.5f, 0.5f, 0, 1));
    EXPECT_EQ(s.row(3), Eigen::RowVector4f(0.5f, 0.5f, 0.5f, 1));
    EXPECT_EQ(s.row(4), Eigen::RowVector4f(0, 0, 1, 1));
  }
  EXPECT_EQ(bilinear_samples(rgba.data(), 2, 2, Points2(0, 2), 0).rows(), 0);
}

TEST(BilinearSamples, BadInputThrowsClearly) {
  const std::vector<float> rgba(16, 0.5f);
  Points2 uv(3, 2);
  uv << 0.5, 0.5, 0.1, 0.2, 0.3, std::nan("");
  EXPECT_TRUE(test::refused_with([&] { bilinear_samples(rgba.data(), 2, 2, uv, 1); }, {"texture coordinate 2 is not a number"}));
  const Points2 fine = Points2::Constant(1, 2, 0.5);
  EXPECT_TRUE(test::refused_with([&] { bilinear_samples(nullptr, 2, 2, fine, 1); }, {"bilinear samples: the image is null"}));
  EXPECT_TRUE(test::refused_with([&] { bilinear_samples(rgba.data(), 0, 2, fine, 1); }, {"got 0 by 2"}));
  EXPECT_TRUE(test::refused_with([&] { bilinear_samples(rgba.data(), 2, 2, fine, -1); }, {"thread count must be >= 0"}));
}

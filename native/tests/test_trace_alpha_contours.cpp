#include "livecanvas/mesh_region.h"
#include "livecanvas/oriented_region.h"
#include "livecanvas/trace_alpha_contours.h"
#include "livecanvas/validate_region.h"

#include <gtest/gtest.h>

using namespace livecanvas;

TEST(TraceAlphaContours, DiscOutlineEnclosesTheDiscArea) {
  const int n = 128;
  AlphaImage a(n, n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) a(r, c) = std::hypot(c + 0.5 - 64, r + 0.5 - 64) <= 40 ? 1.0f : 0.0f;
  const Region loops = trace_alpha_contours(a, 0.5f);
  ASSERT_EQ(loops.size(), 1u);
  validate_region(loops);
  EXPECT_NEAR(region_area(loops), M_PI * 40 * 40, 0.01 * M_PI * 40 * 40);
  const Loop simple = simplify_loop(loops[0], 0.5);
  EXPECT_LT(simple.rows(), loops[0].rows() / 2);
  EXPECT_NEAR(std::abs(signed_area(simple)), M_PI * 40 * 40, 0.02 * M_PI * 40 * 40);
}

TEST(TraceAlphaContours, RingGivesOuterAndHoleThatMesh) {
  const int n = 100;
  AlphaImage a(n, n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const double d = std::hypot(c + 0.5 - 50, r + 0.5 - 50);
      a(r, c) = (d <= 40 && d >= 20) ? 1.0f : 0.0f;
    }
  const Region loops = trace_alpha_contours(a, 0.5f);
  ASSERT_EQ(loops.size(), 2u);
  MeshRegionSettings s;
  s.vertex_budget = 1500;
  const RegionMesh m = mesh_region(loops, s);
  EXPECT_NEAR(m.mesh_area, M_PI * (1600 - 400), 0.02 * M_PI * 1200);
}

TEST(TraceAlphaContours, DiagonalSaddlePixelsGiveValidLoops) {
  AlphaImage a = AlphaImage::Zero(4, 4);
  a(1, 1) = 0.9f;
  a(2, 2) = 0.9f;  // touching only at a corner: a saddle cell between them, mean 0.45
  const Region apart = trace_alpha_contours(a, 0.5f);
  EXPECT_NO_THROW(validate_region(apart));
  EXPECT_EQ(apart.size(), 2u);
  const Region joined = trace_alpha_contours(a, 0.4f);  // mean above threshold: one shape
  EXPECT_NO_THROW(validate_region(joined));
  EXPECT_EQ(joined.size(), 1u);
}

TEST(TraceAlphaContours, RejectsBadThreshold) {
  AlphaImage a = AlphaImage::Ones(2, 2);
  EXPECT_THROW(trace_alpha_contours(a, 0.0f), std::invalid_argument);
}

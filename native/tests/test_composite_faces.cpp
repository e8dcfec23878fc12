#include "livecanvas/composite_faces.h"
#include "livecanvas/mesh_region.h"

#include "invalid_argument.h"

#include <gtest/gtest.h>
#include <vector>

using namespace livecanvas;
using F3 = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
using C4 = Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor>;

namespace {
C4 solid(Eigen::Index n, float r, float g, float b, float a = 1.0f) {
  C4 c(n, 4);
  for (Eigen::Index i = 0; i < n; ++i) c.row(i) << r * a, g * a, b * a, a;
  return c;
}
}  // namespace

TEST(CompositeFaces, SquareOfTwoTrianglesHasNoSeamAndExactCoverage) {
  std::vector<float> px(16 * 16 * 4, 0.0f);
  Frame frame{16, 16, px.data()};
  Points2 v(4, 2);
  v << 2.3, 2.7, 13.1, 3.2, 12.6, 12.9, 1.9, 13.4;  // a skewed quad, diagonal 0–2
  F3 f(2, 3);
  f << 0, 1, 2, 0, 2, 3;
  composite_faces(v, f, solid(2, 1, 0.5f, 0.25f), 8, frame);
  double coverage = 0.0;
  for (int i = 0; i < 16 * 16; ++i) {
    EXPECT_LE(px[i * 4 + 3], 1.0f + 1e-6f) << "pixel " << i << " covered twice";
    coverage += px[i * 4 + 3];
  }
  // Quad area by the shoelace formula; 64 samples per pixel resolve it closely.
  const double area = 0.5 * std::abs((13.1 - 2.3) * (12.9 - 2.7) - (12.6 - 2.3) * (3.2 - 2.7)) +
                      0.5 * std::abs((12.6 - 2.3) * (13.4 - 2.7) - (1.9 - 2.3) * (12.9 - 2.7));
  EXPECT_NEAR(coverage, area, 0.01 * area);
  // Pixels deep inside along the shared diagonal are fully covered: no seam.
  for (int k = 4; k < 12; ++k) {
    const float a = px[(k * 16 + k) * 4 + 3];
    EXPECT_FLOAT_EQ(a, 1.0f) << "seam at pixel " << k;
    EXPECT_FLOAT_EQ(px[(k * 16 + k) * 4 + 1], 0.5f);
  }
}

TEST(CompositeFaces, MeshedDiscCoversItsAreaWithoutSeams) {
  const int n = 200;
  Loop disc(128, 2);
  for (int i = 0; i < 128; ++i) disc.row(i) << 100 + 70 * std::cos(2 * M_PI * i / 128), 100 + 70 * std::sin(2 * M_PI * i / 128);
  MeshRegionSettings s;
  s.vertex_budget = 800;
  const RegionMesh m = mesh_region({disc}, s);
  std::vector<float> px(n * n * 4, 0.0f);
  Frame frame{n, n, px.data()};
  composite_faces(m.vertices, m.triangles, solid(m.triangles.rows(), 0.2f, 0.4f, 0.6f), 4, frame);
  double coverage = 0.0;
  int partial_inside = 0;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const float a = px[(y * n + x) * 4 + 3];
      coverage += a;
      if (std::hypot(x + 0.5 - 100, y + 0.5 - 100) < 68 && a != 1.0f) ++partial_inside;
    }
  EXPECT_EQ(partial_inside, 0) << "interior pixels not fully covered: seams between triangles";
  EXPECT_NEAR(coverage, m.mesh_area, 0.005 * m.mesh_area);
}

TEST(CompositeFaces, OverCompositesPremultiplied) {
  std::vector<float> px(4 * 4 * 4, 0.0f);
  for (int i = 0; i < 16; ++i) {
    px[i * 4 + 2] = 1.0f;  // opaque blue background
    px[i * 4 + 3] = 1.0f;
  }
  Frame frame{4, 4, px.data()};
  Points2 v(3, 2);
  v << -10, -10, 30, -10, -10, 30;  // covers the whole frame
  F3 f(1, 3);
  f << 0, 1, 2;
  composite_faces(v, f, solid(1, 1, 0, 0, 0.25f), 4, frame);
  EXPECT_FLOAT_EQ(px[0], 0.25f);
  EXPECT_FLOAT_EQ(px[2], 0.75f);
  EXPECT_FLOAT_EQ(px[3], 1.0f);
}

TEST(CompositeFaces, HugeTrianglesAreClippedNotDropped) {
  std::vector<float> px(8 * 8 * 4, 0.0f);
  Frame frame{8, 8, px.data()};
  Points2 v(3, 2);
  v << -1e7, -1e7, 1e7, -1e7, 0, 1e7;
  F3 f(1, 3);
  f << 0, 1, 2;
  composite_faces(v, f, solid(1, 1, 1, 1), 2, frame);
  for (int i = 0; i < 64; ++i) EXPECT_FLOAT_EQ(px[i * 4 + 3], 1.0f);
}

TEST(CompositeFaces, RejectsNaNAndLeavesFrameUntouched) {
  std::vector<float> px(4 * 4 * 4, 0.5f);
  Frame frame{4, 4, px.data()};
  Points2 v(3, 2);
  v << 0, 0, 1, std::nan(""), 0, 1;
  F3 f(1, 3);
  f << 0, 1, 2;
  EXPECT_TRUE(livecanvas::test::refused_with([&] { composite_faces(v, f, solid(1, 1, 1, 1), 4, frame); },
                                             {"composite faces: vertex 1 is not finite"}));
  v(1, 1) = 0.0;
  f(0, 2) = 3;
  EXPECT_TRUE(livecanvas::test::refused_with([&] { composite_faces(v, f, solid(1, 1, 1, 1), 4, frame); },
                                             {"composite faces: triangle 0 names vertex 3 of 3"}));
  for (float p : px) EXPECT_EQ(p, 0.5f);
}

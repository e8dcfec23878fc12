#include "livecanvas/composite_faces.h"
#include "livecanvas/mesh_region.h"

#include "invalid_argument.h"

#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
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

namespace {

// The definition of the coverage, sample by sample, as a reference for the row runs of
// composite_faces: snap to 1/256 px, test every sample of the triangle's pixel box against the
// three edge functions (top-left rule), add count / samples × colour in triangle order, then
// composite the layer "over" the frame. Triangles must lie within 1024 px of the frame.
void faces_by_every_sample(const Points2& V, const F3& F, const C4& colors, int spa, Frame& frame) {
  const double sub = 256.0, step = sub / spa;
  std::vector<float> layer(static_cast<std::size_t>(frame.width) * frame.height * 4, 0.0f);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    double x[3], y[3];
    for (int i = 0; i < 3; ++i) {
      x[i] = std::nearbyint(V(F(f, i), 0) * sub);
      y[i] = std::nearbyint(V(F(f, i), 1) * sub);
    }
    const double area = (x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0]);
    if (area == 0.0) continue;
    if (area < 0.0) {
      std::swap(x[1], x[2]);
      std::swap(y[1], y[2]);
    }
    const int px0 = std::max(0, static_cast<int>(std::floor(std::min({x[0], x[1], x[2]}) / sub)));
    const int px1 = std::min(frame.width - 1, static_cast<int>(std::floor(std::max({x[0], x[1], x[2]}) / sub)));
    const int py0 = std::max(0, static_cast<int>(std::floor(std::min({y[0], y[1], y[2]}) / sub)));
    const int py1 = std::min(frame.height - 1, static_cast<int>(std::floor(std::max({y[0], y[1], y[2]}) / sub)));
    for (int py = py0; py <= py1; ++py)
      for (int px = px0; px <= px1; ++px) {
        int count = 0;
        for (int sy = 0; sy < spa; ++sy)
          for (int sx = 0; sx < spa; ++sx) {
            const double sxp = px * sub + (sx + 0.5) * step, syp = py * sub + (sy + 0.5) * step;
            bool in = true;
            for (int i = 0; i < 3; ++i) {
              const int j = (i + 1) % 3;
              const double ex = x[j] - x[i], ey = y[j] - y[i];
              const double e = ex * (syp - y[i]) - ey * (sxp - x[i]);
              in = in && (e > 0.0 || (e == 0.0 && (ey < 0.0 || (ey == 0.0 && ex < 0.0))));
            }
            count += in;
          }
        if (!count) continue;
        float* dst = &layer[(static_cast<std::size_t>(py) * frame.width + px) * 4];
        const float w = count * (1.0f / static_cast<float>(spa * spa));
        for (int k = 0; k < 4; ++k) dst[k] += w * colors(f, k);
      }
  }
  for (std::size_t p = 0; p < layer.size(); p += 4) {
    float* src = &layer[p];
    if (src[3] == 0.0f) continue;
    if (src[3] > 1.0f) {
      const float s = 1.0f / src[3];
      for (int k = 0; k < 4; ++k) src[k] *= s;
    }
    const float keep = 1.0f - src[3];
    for (int k = 0; k < 4; ++k) frame.rgba[p + k] = src[k] + frame.rgba[p + k] * keep;
  }
}

// Random triangles over a w × h frame: big and small, slivers, some off the frame's edges,
// vertices often on the 1/16-px lattice so that samples fall exactly on edges and corners,
// and a fan of triangles sharing edges.
void random_faces(int w, int h, unsigned seed, Points2& V, F3& F, C4& colors) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = 60;
  V.resize(3 * n + 9, 2);
  F.resize(n + 8, 3);
  colors.resize(n + 8, 4);
  for (int t = 0; t < n; ++t) {
    const double size = t % 3 == 0 ? 0.5 + 2.0 * u(rng) : 4.0 + 30.0 * u(rng);
    const double cx = -8.0 + (w + 16.0) * u(rng), cy = -8.0 + (h + 16.0) * u(rng);
    for (int i = 0; i < 3; ++i) {
      double x = cx + size * (u(rng) - 0.5), y = cy + size * (u(rng) - 0.5);
      if (t % 2 == 0) x = std::round(x * 16.0) / 16.0, y = std::round(y * 16.0) / 16.0;
      V.row(3 * t + i) << x, y;
    }
    F.row(t) << 3 * t, 3 * t + 1, 3 * t + 2;
  }
  // A fan around a centre on the pixel lattice: eight triangles with shared edges.
  const int c = 3 * n;
  V.row(c) << w / 2.0, h / 2.0;
  for (int i = 0; i < 8; ++i) V.row(c + 1 + i) << w / 2.0 + 9.0 * std::cos(i * M_PI / 4), h / 2.0 + 9.0 * std::sin(i * M_PI / 4);
  for (int i = 0; i < 8; ++i) F.row(n + i) << c, c + 1 + i, c + 1 + (i + 1) % 8;
  for (Eigen::Index t = 0; t < colors.rows(); ++t) {
    const float a = static_cast<float>(0.2 + 0.8 * u(rng));
    colors.row(t) << a * static_cast<float>(u(rng)), a * static_cast<float>(u(rng)), a * static_cast<float>(u(rng)), a;
  }
}

}  // namespace

TEST(CompositeFaces, RowRunsGiveTheBitsOfTestingEverySampleOnAnyThreadCount) {
  const int w = 77, h = 53;  // several bands, the last one short
  for (unsigned seed = 1; seed <= 6; ++seed) {
    Points2 V;
    F3 F;
    C4 colors;
    random_faces(w, h, seed, V, F, colors);
    for (int spa : {1, 2, 4, 8}) {
      std::vector<float> expected(w * h * 4, 0.0f);
      for (int i = 0; i < w * h; ++i) expected[i * 4 + 1] = expected[i * 4 + 3] = 0.5f;  // under a half-transparent green
      std::vector<float> base = expected;
      Frame reference{w, h, expected.data()};
      faces_by_every_sample(V, F, colors, spa, reference);
      for (int threads : {1, 2, 7}) {
        std::vector<float> px = base;
        Frame frame{w, h, px.data()};
        composite_faces(V, F, colors, spa, frame, threads);
        int differ = 0;
        for (std::size_t i = 0; i < px.size(); ++i) differ += std::memcmp(&px[i], &expected[i], sizeof(float)) != 0;
        EXPECT_EQ(differ, 0) << "seed " << seed << ", " << spa << " samples per axis, " << threads << " threads";
      }
    }
  }
}

TEST(CompositeFaces, ClippedTrianglesGiveTheSameBitsOnAnyThreadCount) {
  const int w = 64, h = 40;
  Points2 v(6, 2);
  v << -1e6, -3e5, 2e6, 10.3, -5e5, 4e6, 10.2, 5.7, 50.1, 33.3, 3e5, -2e5;
  F3 f(2, 3);
  f << 0, 1, 2, 3, 4, 5;
  const C4 colors = solid(2, 0.3f, 0.6f, 0.9f, 0.7f);
  std::vector<float> one(w * h * 4, 0.0f);
  Frame first{w, h, one.data()};
  composite_faces(v, f, colors, 4, first, 1);
  for (int threads : {2, 7}) {
    std::vector<float> px(w * h * 4, 0.0f);
    Frame frame{w, h, px.data()};
    composite_faces(v, f, colors, 4, frame, threads);
    EXPECT_EQ(std::memcmp(px.data(), one.data(), px.size() * sizeof(float)), 0) << threads << " threads";
  }
  EXPECT_FLOAT_EQ(one[(20 * w + 30) * 4 + 3], 0.7f);  // the huge triangle covers the middle
}

TEST(CompositeFaces, RejectsANegativeThreadCount) {
  std::vector<float> px(4 * 4 * 4, 0.5f);
  Frame frame{4, 4, px.data()};
  Points2 v(3, 2);
  v << 0, 0, 4, 0, 0, 4;
  F3 f(1, 3);
  f << 0, 1, 2;
  EXPECT_TRUE(livecanvas::test::refused_with([&] { composite_faces(v, f, solid(1, 1, 1, 1), 4, frame, -1); },
                                             {"thread count must be >= 0"}));
  for (float p : px) EXPECT_EQ(p, 0.5f);
}

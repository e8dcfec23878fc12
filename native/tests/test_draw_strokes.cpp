#include "livecanvas/draw_strokes.h"

#include "draw_test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <vector>

using namespace livecanvas;
using namespace livecanvas::test;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Builds Strokes from per-stroke point lists, widths and colours.
struct StrokeBuilder {
  std::vector<double> xy, w;
  std::vector<float> rgba;
  std::vector<int> first{0};
  void add(const std::vector<double>& pts, const std::vector<double>& widths, float r, float g, float b, float a) {
    xy.insert(xy.end(), pts.begin(), pts.end());
    w.insert(w.end(), widths.begin(), widths.end());
    rgba.insert(rgba.end(), {r, g, b, a});
    first.push_back(static_cast<int>(w.size()));
  }
  Strokes build() const {
    Strokes s;
    const auto n = static_cast<Eigen::Index>(w.size());
    s.points.resize(n, 2);
    s.widths.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      s.points(i, 0) = xy[2 * i];
      s.points(i, 1) = xy[2 * i + 1];
      s.widths(i) = w[i];
    }
    s.first = first;
    s.colors.resize(static_cast<Eigen::Index>(first.size()) - 1, 4);
    for (Eigen::Index k = 0; k < s.colors.rows(); ++k)
      for (int c = 0; c < 4; ++c) s.colors(k, c) = rgba[4 * k + c];
    return s;
  }
};

// Random smoothly curving strokes, tapered at both ends, with semi-transparent premultiplied
// colours, scattered over (and a little beyond) a w by h frame.
Strokes random_strokes(int count, int w, int h, std::uint64_t seed) {
  DeterministicRandom rng(seed);
  auto uni = [&](double lo, double hi) { return lo + (hi - lo) * rng.uniform(); };
  StrokeBuilder b;
  for (int k = 0; k < count; ++k) {
    const int n = 1 + static_cast<int>(uni(0, 30));
    double x = uni(-20, w + 20), y = uni(-20, h + 20), heading = uni(0, 2 * kPi);
    const double turn = uni(-0.4, 0.4), step = uni(1.0, 10.0);
    const double width = rng.uniform() < 0.2 ? uni(0.2, 1.0) : uni(1.0, 24.0);
    std::vector<double> pts, ws;
    for (int i = 0; i < n; ++i) {
      pts.push_back(x);
      pts.push_back(y);
      const double t = n == 1 ? 0.5 : static_cast<double>(i) / (n - 1);
      ws.push_back(width * std::sin(kPi * (0.1 + 0.8 * t)));  // tapered ends
      x += step * std::cos(heading);
      y += step * std::sin(heading);
      heading += turn;
    }
    const float a = static_cast<float>(uni(0.1, 1.0));
    b.add(pts, ws, a * static_cast<float>(rng.uniform()), a * static_cast<float>(rng.uniform()),
          a * static_cast<float>(rng.uniform()), a);
  }
  return b.build();
}

}  // namespace

TEST(StrokeCoverage, HorizontalStrokeCoversItsWidthPerColumnAndIsOpaqueInside) {
  for (const double y : {50.5, 50.3, 49.87}) {
    Image img(100, 100);
    Frame f = img.frame();
    StrokeBuilder b;
    b.add({10.2, y, 55.0, y, 90.7, y}, {4.0, 4.0, 4.0}, 0.2f, 0.4f, 0.6f, 1.0f);
    draw_strokes(b.build(), DrawSettings{}, f);
    for (int i = 20; i <= 80; ++i) {
      EXPECT_NEAR(img.column_alpha(i), 4.0, 0.02 * 4.0) << "column " << i << " at y " << y;
      for (int j = 0; j < img.h; ++j) {
        const double d = std::abs(j + 0.5 - y);
        if (d <= 1.5) {  // the pixel is wholly inside the stroke
          ASSERT_EQ(img.alpha(i, j), 1.0f) << i << ", " << j;
          ASSERT_EQ(img.at(i, j)[0], 0.2f);
          ASSERT_EQ(img.at(i, j)[2], 0.6f);
        }
        if (d >= 2.5) {  // wholly outside
          ASSERT_EQ(img.alpha(i, j), 0.0f) << i << ", " << j;
        }
      }
    }
  }
}

TEST(StrokeCoverage, DiagonalStrokeDepositsLengthTimesWidth) {
  Image img(200, 200);
  Frame f = img.frame();
  StrokeBuilder b;
  const double x0 = 30.3, y0 = 40.1, x1 = 170.6, y1 = 130.9, width = 5.0;
  b.add({x0, y0, x1, y1}, {width, width}, 1, 1, 1, 1);
  draw_strokes(b.build(), DrawSettings{}, f);
  // A capsule: the rectangle plus two half discs.
  const double area = std::hypot(x1 - x0, y1 - y0) * width + kPi * 0.25 * width * width;
  EXPECT_NEAR(img.total_alpha(), area, 0.01 * area);
}

TEST(StrokeCoverage, SinglePointIsARoundDot) {
  Image img(40, 40);
  Frame f = img.frame();
  StrokeBuilder b;
  b.add({20.0, 20.0}, {12.0}, 1, 1, 1, 1);
  draw_strokes(b.build(), DrawSettings{}, f);
  EXPECT_NEAR(img.total_alpha(), kPi * 36.0, 0.01 * kPi * 36.0);
  // Centred on a pixel corner: symmetric under both mirrors and the diagonal swap.
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 40; ++i) {
      ASSERT_EQ(img.alpha(i, j), img.alpha(39 - i, j));
      ASSERT_EQ(img.alpha(i, j), img.alpha(i, 39 - j));
      ASSERT_EQ(img.alpha(i, j), img.alpha(j, i));
    }
  EXPECT_EQ(img.alpha(20, 20), 1.0f);
  EXPECT_EQ(img.alpha(20, 27), 0.0f);
}

TEST(StrokeCoverage, ThinStrokesFadeByTheirWidth) {
  for (const double width : {0.1, 0.5, 0.9}) {
    for (const double y : {20.5, 20.0, 20.25}) {
      Image img(60, 40);
      Frame f = img.frame();
      StrokeBuilder b;
      b.add({5.0, y, 55.0, y}, {width, width}, 1, 1, 1, 1);
      draw_strokes(b.build(), DrawSettings{}, f);
      for (int i = 10; i < 50; ++i) EXPECT_NEAR(img.column_alpha(i), width, 1e-6) << width << " at " << y;
    }
  }
}

TEST(StrokeJoints, SharpCornerAndSelfOverlapAreNotDarker) {
  // A half-transparent stroke turning by 90°, then folding back over itself, then crossing
  // its first leg: wherever the segments overlap, coverage is that of their union.
  Image img(100, 100);
  Frame f = img.frame();
  StrokeBuilder b;
  b.add({10.3, 20.6, 60.2, 20.6, 60.2, 80.1, 60.2, 40.0, 30.0, 50.0, 40.0, 5.0}, std::vector<double>(6, 7.0), 0.25f, 0.0f,
        0.0f, 0.5f);
  draw_strokes(b.build(), DrawSettings{}, f);
  float mx = 0.0f;
  for (int j = 0; j < img.h; ++j)
    for (int i = 0; i < img.w; ++i) mx = std::max(mx, img.alpha(i, j));
  EXPECT_EQ(mx, 0.5f);
  EXPECT_EQ(img.alpha(60, 20), 0.5f);  // the corner
  EXPECT_EQ(img.alpha(35, 20), 0.5f);  // the first leg, far from the corner
  EXPECT_EQ(img.alpha(60, 60), 0.5f);  // the doubled-back leg
  EXPECT_EQ(img.at(60, 60)[0], 0.25f);
  // The outer side of the corner is rounded (the round caps), not cut off.
  EXPECT_GT(img.alpha(62, 18), 0.0f);
}

TEST(StrokeTaper, ZeroWidthEndsAreThinnerAndWidthFollowsTheTaper) {
  Image img(100, 40);
  Frame f = img.frame();
  StrokeBuilder b;
  b.add({10.0, 20.5, 50.0, 20.5, 90.0, 20.5}, {0.0, 6.0, 0.0}, 1, 1, 1, 1);
  draw_strokes(b.build(), DrawSettings{}, f);
  double previous = -1.0;
  for (int i = 10; i < 50; ++i) {
    const double sum = img.column_alpha(i);
    const double expected = 6.0 * (i + 0.5 - 10.0) / 40.0;  // the width at the column centre
    EXPECT_NEAR(sum, expected, 0.05) << "column " << i;  // within 1% of the widest
    EXPECT_GT(sum, previous) << "column " << i;  // widens towards the middle
    previous = sum;
    EXPECT_NEAR(img.column_alpha(99 - i), sum, 1e-5) << "column " << i;  // symmetric
  }
  EXPECT_LT(img.column_alpha(11), 0.3);
  EXPECT_EQ(img.column_alpha(9), 0.0);  // nothing before a zero-width tip
  EXPECT_NEAR(img.column_alpha(49), 6.0, 0.1);
}

TEST(StrokeOrder, LaterStrokesAreOnTop) {
  StrokeBuilder b;
  b.add({5.0, 10.5, 25.0, 10.5}, {8.0, 8.0}, 0.5f, 0.0f, 0.0f, 0.5f);   // red
  b.add({15.5, 2.0, 15.5, 25.0}, {8.0, 8.0}, 0.0f, 0.0f, 0.5f, 0.5f);  // blue
  Image img(32, 32);
  Frame f = img.frame();
  draw_strokes(b.build(), DrawSettings{}, f);
  const float* p = img.at(15, 10);  // inside both
  EXPECT_FLOAT_EQ(p[0], 0.25f);    // red under blue: 0.5 · (1 − 0.5)
  EXPECT_FLOAT_EQ(p[1], 0.0f);
  EXPECT_FLOAT_EQ(p[2], 0.5f);
  EXPECT_FLOAT_EQ(p[3], 0.75f);
}

TEST(StrokeThreads, BitIdenticalForAnyThreadCount) {
  const Strokes s = random_strokes(3000, 700, 450, 7);
  Image reference(700, 450, 0.0f);
  Frame f = reference.frame();
  draw_strokes(s, threads(1), f);
  EXPECT_GT(reference.total_alpha(), 1000.0);
  for (const int n : {2, 7}) {
    Image img(700, 450, 0.0f);
    Frame g = img.frame();
    draw_strokes(s, threads(n), g);
    EXPECT_EQ(0, std::memcmp(reference.px.data(), img.px.data(), reference.px.size() * sizeof(float))) << n << " threads";
  }
}

TEST(StrokeTranslation, WholePixelMoveIsExact) {
  const int w = 300, h = 200, dx = 3, dy = 2;
  const Strokes s = random_strokes(400, w, h, 11);
  Strokes moved = s;
  moved.points.col(0).array() += dx;
  moved.points.col(1).array() += dy;
  Image a(w, h), b(w, h);
  Frame fa = a.frame(), fb = b.frame();
  draw_strokes(s, threads(3), fa);
  draw_strokes(moved, threads(2), fb);
  long long compared = 0;
  // The interior: pixels whose source also lies in the frame (strokes beyond the edges may
  // enter or leave the frame when moved).
  for (int j = 0; j + dy < h; ++j)
    for (int i = 0; i + dx < w; ++i) {
      ASSERT_EQ(0, std::memcmp(a.at(i, j), b.at(i + dx, j + dy), 4 * sizeof(float))) << i << ", " << j;
      ++compared;
    }
  EXPECT_GT(compared, 50000);
  EXPECT_GT(a.total_alpha(), 1000.0);
}

TEST(StrokeCulling, OffFrameAndFarAwayStrokesAreSafe) {
  Image img(64, 48);
  Frame f = img.frame();
  StrokeBuilder b;
  b.add({-100.0, -100.0, -50.0, -80.0}, {20.0, 20.0}, 1, 1, 1, 1);       // off the frame
  b.add({1e300, 5.0, -1e300, 5.0}, {1.0, 1.0}, 0, 0, 0, 0);             // invisible colour
  b.add({1e12, 1e12, 2e12, -3e12}, {1e4, 1e4}, 1, 1, 1, 1);            // far away
  b.add({-1e300, 1e300, 1e300, 1e299}, {3.0, 3.0}, 1, 1, 1, 1);        // huge, not crossing
  draw_strokes(b.build(), DrawSettings{}, f);
  EXPECT_EQ(img.total_alpha(), 0.0);

  // A line from far beyond the frame to far beyond on the other side is drawn as usual.
  Image line(64, 48);
  Frame g = line.frame();
  StrokeBuilder c;
  c.add({-1e9, 20.5, 1e9, 20.5}, {4.0, 4.0}, 1, 1, 1, 1);
  c.add({30.5, -1e300, 30.5, 1e300}, {2.0, 2.0}, 1, 1, 1, 1);
  draw_strokes(c.build(), DrawSettings{}, g);
  for (int i = 0; i < 64; ++i)
    if (i < 28 || i > 32) {
      EXPECT_NEAR(line.column_alpha(i), 4.0, 1e-5) << i;
    }
  EXPECT_EQ(line.alpha(30, 0), 1.0f);
  EXPECT_EQ(line.alpha(30, 47), 1.0f);

  // Strokes without points and an empty stroke set draw nothing.
  Strokes none;
  draw_strokes(none, DrawSettings{}, g);
  StrokeBuilder e;
  e.add({}, {}, 1, 1, 1, 1);
  draw_strokes(e.build(), DrawSettings{}, g);
}

TEST(StrokeValidation, BadInputThrowsAndLeavesTheFrameUnchanged) {
  StrokeBuilder b;
  b.add({10.0, 10.0, 20.0, 20.0}, {3.0, 3.0}, 1, 1, 1, 1);
  b.add({30.0, 10.0}, {5.0}, 0.5f, 0.5f, 0.5f, 0.5f);
  const Strokes good = b.build();
  Image img(40, 40, 0.25f);
  const std::vector<float> before = img.px;
  auto expect_throw = [&](const Strokes& s, const DrawSettings& settings, const char* what) {
    Frame f = img.frame();
    EXPECT_THROW(draw_strokes(s, settings, f), std::invalid_argument) << what;
    EXPECT_EQ(img.px, before) << what;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Strokes s = good;
  s.points(1, 0) = nan;
  expect_throw(s, DrawSettings{}, "NaN point");
  s = good;
  s.points(2, 1) = inf;
  expect_throw(s, DrawSettings{}, "infinite point");
  s = good;
  s.widths(0) = -1.0;
  expect_throw(s, DrawSettings{}, "negative width");
  s = good;
  s.widths(1) = nan;
  expect_throw(s, DrawSettings{}, "NaN width");
  s = good;
  s.widths(2) = 1.5e4;
  expect_throw(s, DrawSettings{}, "width above 1e4");
  s = good;
  s.widths.resize(2);
  expect_throw(s, DrawSettings{}, "too few widths");
  s = good;
  s.colors(1, 2) = static_cast<float>(nan);
  expect_throw(s, DrawSettings{}, "NaN colour");
  s = good;
  s.first = {1, 2, 3};
  expect_throw(s, DrawSettings{}, "offsets not starting at 0");
  s = good;
  s.first = {0, 1, 2};
  expect_throw(s, DrawSettings{}, "offsets not ending at #P");
  s = good;
  s.first = {0, 3, 1, 3};
  s.colors.conservativeResize(3, 4);
  s.colors.row(2).setOnes();
  expect_throw(s, DrawSettings{}, "decreasing offsets");
  s = good;
  s.first = {0, 3};
  expect_throw(s, DrawSettings{}, "offsets not matching the colours");
  s = good;
  s.first.clear();
  expect_throw(s, DrawSettings{}, "missing offsets");
  expect_throw(good, threads(-1), "negative thread count");
  {
    Frame empty{0, 0, nullptr};
    EXPECT_THROW(draw_strokes(good, DrawSettings{}, empty), std::invalid_argument);
  }
  // The good input does draw.
  Frame f = img.frame();
  draw_strokes(good, DrawSettings{}, f);
  EXPECT_NE(img.px, before);
}

TEST(StrokeBuffers, ReleaseGivesTheKeptSegmentsBack) {
  if (!kPlainMalloc) GTEST_SKIP() << "needs glibc's own allocator counts";
  // 40k strokes of 8 points over a small frame: 280k segments, a kept buffer of ~25 MB.
  StrokeBuilder b;
  Rng rng(5);
  for (int k = 0; k < 40000; ++k) {
    std::vector<double> pts;
    double x = rng.uniform(0, 128), y = rng.uniform(0, 128);
    for (int p = 0; p < 8; ++p) pts.insert(pts.end(), {x += rng.uniform(-2, 2), y += rng.uniform(-2, 2)});
    b.add(pts, std::vector<double>(8, 1.5), 0.1f, 0.1f, 0.1f, 0.1f);
  }
  const Strokes strokes = b.build();
  Image img(128, 128);
  Frame f = img.frame();
  draw_strokes(strokes, threads(1), f);
  const std::size_t kept = heap_in_use();
  draw_strokes(strokes, threads(1), f);
  EXPECT_LT(heap_in_use(), kept + (1u << 20)) << "a second frame reuses the kept buffer";
  release_kept_segments();
  EXPECT_GT(kept, heap_in_use() + (20u << 20)) << "the ~25 MB segment buffer should be given back";
  draw_strokes(strokes, threads(1), f);  // and taken again
  EXPECT_GT(heap_in_use(), kept - (1u << 20));
}

namespace {

// Stroke k of s alone.
Strokes one_stroke(const Strokes& s, std::size_t k) {
  Strokes out;
  const int p0 = s.first[k], p1 = s.first[k + 1];
  out.points = s.points.middleRows(p0, p1 - p0);
  out.widths = s.widths.segment(p0, p1 - p0);
  out.first = {0, p1 - p0};
  out.colors = s.colors.row(static_cast<Eigen::Index>(k));
  return out;
}

// The largest channel difference between drawing s at once and compositing its strokes one
// by one, each drawn alone, "over" a frame holding background (opaque, in every pixel).
double largest_difference_from_one_by_one(const Strokes& s, int w, int h, float background) {
  Image all(w, h, 0.0f), reference(w, h, 0.0f);
  for (std::size_t i = 0; i < all.px.size(); i += 4) {
    for (int c = 0; c < 3; ++c) all.px[i + c] = reference.px[i + c] = background;
    all.px[i + 3] = reference.px[i + 3] = background > 0.0f ? 1.0f : 0.0f;
  }
  Frame f = all.frame();
  draw_strokes(s, threads(2), f);
  for (std::size_t k = 0; k + 1 < s.first.size(); ++k) {
    Image alone(w, h, 0.0f);
    Frame g = alone.frame();
    draw_strokes(one_stroke(s, k), threads(1), g);
    for (std::size_t i = 0; i < alone.px.size(); i += 4)
      for (int c = 0; c < 4; ++c)
        reference.px[i + c] = alone.px[i + c] + reference.px[i + c] * (1.0f - alone.px[i + 3]);
  }
  double worst = 0.0;
  for (std::size_t i = 0; i < all.px.size(); ++i) worst = std::max(worst, std::abs(double(all.px[i]) - reference.px[i]));
  return worst;
}

}  // namespace

// Pixels whose transmittance is nearly gone are closed (PAINTERLY stacks ~45 strokes on every
// pixel): the picture stays within half an 8-bit step of stroke-after-stroke "over", also with
// bright (HDR) strokes over a bright frame, where the cutoff tightens.
TEST(StrokeOrder, ClosingNearlyHiddenPixelsKeepsThePictureWithinHalfAStep) {
  const Strokes s = random_strokes(1500, 160, 120, 11);
  EXPECT_LT(largest_difference_from_one_by_one(s, 160, 120, 0.0f), 0.5 / 255.0 + 1e-5);
  EXPECT_LT(largest_difference_from_one_by_one(s, 160, 120, 0.8f), 0.5 / 255.0 + 1e-5);
  Strokes bright = s;
  bright.colors.leftCols(3) *= 4.0f;  // straight colours up to 4
  EXPECT_LT(largest_difference_from_one_by_one(bright, 160, 120, 3.0f), 0.5 / 255.0 + 1e-5);
}

#include "livecanvas/draw_dots.h"
#include "livecanvas/draw_lines.h"

#include "draw_test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

using namespace livecanvas;
using namespace livecanvas::test;
using C4 = Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor>;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Scene {
  Points2 centers;
  Eigen::VectorXd radii;
  C4 dot_colors;
  Points2 a, b;
  Eigen::VectorXd widths;
  C4 line_colors;
};

// Premultiplied colour with random alpha.
void random_color(Rng& rng, C4& c, Eigen::Index i) {
  const float alpha = static_cast<float>(rng.uniform(0.05, 1.0));
  for (int k = 0; k < 3; ++k) c(i, k) = alpha * static_cast<float>(rng.uniform());
  c(i, 3) = alpha;
}

// Dots and lines scattered over (and a little beyond) a w by h frame.
Scene random_scene(int dots, int lines, int w, int h, std::uint64_t seed) {
  Rng rng(seed);
  Scene s;
  s.centers.resize(dots, 2);
  s.radii.resize(dots);
  s.dot_colors.resize(dots, 4);
  for (int i = 0; i < dots; ++i) {
    s.centers.row(i) << rng.uniform(-10, w + 10), rng.uniform(-10, h + 10);
    s.radii(i) = rng.uniform() < 0.3 ? rng.uniform(0.05, 0.8) : rng.uniform(0.8, 9.0);
    if (i % 10 == 0) {  // quarter-pixel positions and radii: edges exactly through pixel corners
      s.centers.row(i) = (s.centers.row(i) * 4.0).array().round() / 4.0;
      s.radii(i) = std::round(s.radii(i) * 4.0 + 1.0) / 4.0;
    }
    random_color(rng, s.dot_colors, i);
  }
  s.a.resize(lines, 2);
  s.b.resize(lines, 2);
  s.widths.resize(lines);
  s.line_colors.resize(lines, 4);
  for (int i = 0; i < lines; ++i) {
    s.a.row(i) << rng.uniform(-20, w + 20), rng.uniform(-20, h + 20);
    const double angle = rng.uniform(0, 2 * kPi), length = rng.uniform(0, 60);
    s.b.row(i) << s.a(i, 0) + length * std::cos(angle), s.a(i, 1) + length * std::sin(angle);
    s.widths(i) = rng.uniform() < 0.3 ? rng.uniform(0.1, 1.0) : rng.uniform(1.0, 6.0);
    if (i % 10 == 0) {  // axis-aligned on half pixels
      s.a.row(i) = (s.a.row(i) * 2.0).array().round() / 2.0;
      s.b.row(i) << s.a(i, 0) + std::round(length), s.a(i, 1);
      s.widths(i) = std::round(s.widths(i)) + 1.0;
    }
    random_color(rng, s.line_colors, i);
  }
  return s;
}

void render(const Scene& s, int nthreads, Image& img) {
  Frame f = img.frame();
  draw_dots(s.centers, s.radii, s.dot_colors, threads(nthreads), f);
  draw_lines(s.a, s.b, s.widths, s.line_colors, threads(nthreads), f);
}

C4 one_color(float r, float g, float b, float a) {
  C4 c(1, 4);
  c << r, g, b, a;
  return c;
}

}  // namespace

TEST(DrawDots, LargeOpaqueDotIsExactInsideUntouchedOutsideAndHasItsArea) {
  Image img(100, 100);
  Frame f = img.frame();
  const double cx = 50.3, cy = 47.6, r = 20.0;
  Points2 c(1, 2);
  c << cx, cy;
  draw_dots(c, Eigen::VectorXd::Constant(1, r), one_color(0.2f, 0.4f, 0.6f, 1.0f), DrawSettings{}, f);
  int inside = 0, outside = 0;
  for (int j = 0; j < img.h; ++j)
    for (int i = 0; i < img.w; ++i) {
      const double d = std::hypot(i + 0.5 - cx, j + 0.5 - cy);
      const float* p = img.at(i, j);
      if (d < r - 1.0) {  // the whole pixel is inside
        ++inside;
        ASSERT_EQ(p[0], 0.2f);
        ASSERT_EQ(p[1], 0.4f);
        ASSERT_EQ(p[2], 0.6f);
        ASSERT_EQ(p[3], 1.0f) << i << ", " << j;
      } else if (d > r + 1.0) {
        ++outside;
        ASSERT_EQ(p[3], 0.0f) << i << ", " << j;
        ASSERT_EQ(p[0], 0.0f);
      } else {
        ASSERT_GE(p[3], 0.0f);
        ASSERT_LE(p[3], 1.0f);
      }
    }
  EXPECT_GT(inside, 1000);
  EXPECT_GT(outside, 5000);
  // Exact pixel areas: far better than the 1% a user would notice.
  EXPECT_NEAR(img.total_alpha(), kPi * r * r, 1e-4 * kPi * r * r);
}

TEST(DrawDots, SubPixelDotDepositsItsAreaAtEveryOffset) {
  const double r = 0.3, area = kPi * r * r;
  const double offsets[] = {0.0, 0.1, 0.25, 0.5, 0.69, 0.95};
  double lo = 1e9, hi = 0.0;
  for (double ox : offsets)
    for (double oy : offsets) {
      Image img(8, 8);
      Frame f = img.frame();
      Points2 c(1, 2);
      c << 4.0 + ox, 3.0 + oy;
      draw_dots(c, Eigen::VectorXd::Constant(1, r), one_color(1, 1, 1, 1), threads(1), f);
      const double total = img.total_alpha();
      EXPECT_NEAR(total, area, 0.05 * area) << "offset " << ox << ", " << oy;
      lo = std::min(lo, total);
      hi = std::max(hi, total);
    }
  // No popping: the deposit does not depend on where in the pixel the dot sits.
  EXPECT_LT(hi - lo, 1e-3 * area);
}

TEST(DrawDots, SubPixelDotMovesItsWeightSmoothly) {
  // A dot of radius 0.3 stepped by 1/10 px across a pixel boundary: its alpha centroid moves
  // monotonically, never by more than the disc's area can shift in one step (at most
  // 0.1 · 2r / (π r²) ≈ 0.21 px), where a dot that snapped to pixels would jump by 1 px.
  double previous = -1.0;
  for (int k = 0; k <= 10; ++k) {
    Image img(8, 8);
    Frame f = img.frame();
    Points2 c(1, 2);
    c << 3.5 + 0.1 * k, 4.5;
    draw_dots(c, Eigen::VectorXd::Constant(1, 0.3), one_color(1, 1, 1, 1), threads(1), f);
    double sum = 0.0, mx = 0.0;
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 8; ++i) {
        sum += img.alpha(i, j);
        mx += img.alpha(i, j) * (i + 0.5);
      }
    const double centroid = mx / sum;
    if (k > 0) {
      EXPECT_GE(centroid, previous - 1e-12) << "step " << k;
      EXPECT_LE(centroid - previous, 0.25) << "step " << k;
    }
    previous = centroid;
  }
  EXPECT_NEAR(previous, 4.5, 1e-9);  // from 3.5 (inside pixel 3) to 4.5 (inside pixel 4)
}

TEST(DrawDots, LaterDotsAreOnTop) {
  // Half-transparent red and blue; pixel (11, 10) is fully inside both.
  Points2 c(2, 2);
  c << 10.0, 10.5, 13.0, 10.5;
  const Eigen::VectorXd r = Eigen::VectorXd::Constant(2, 5.0);
  C4 col(2, 4);
  col << 0.5f, 0.0f, 0.0f, 0.5f,  // red
      0.0f, 0.0f, 0.5f, 0.5f;     // blue
  Image red_then_blue(24, 24);
  Frame f1 = red_then_blue.frame();
  draw_dots(c, r, col, DrawSettings{}, f1);
  const float* p = red_then_blue.at(11, 10);
  EXPECT_FLOAT_EQ(p[0], 0.25f);  // red under blue: 0.5 · (1 − 0.5)
  EXPECT_FLOAT_EQ(p[1], 0.0f);
  EXPECT_FLOAT_EQ(p[2], 0.5f);
  EXPECT_FLOAT_EQ(p[3], 0.75f);

  Points2 c2 = c.colwise().reverse();
  C4 col2 = col.colwise().reverse();
  Image blue_then_red(24, 24);
  Frame f2 = blue_then_red.frame();
  draw_dots(c2, r, col2, DrawSettings{}, f2);
  const float* q = blue_then_red.at(11, 10);
  EXPECT_FLOAT_EQ(q[0], 0.5f);
  EXPECT_FLOAT_EQ(q[2], 0.25f);
  EXPECT_FLOAT_EQ(q[3], 0.75f);
}

TEST(DrawDots, CompositesOverTheFrame) {
  Image img(16, 16, 0.5f);  // a grey, half-opaque background
  Frame f = img.frame();
  Points2 c(1, 2);
  c << 8.0, 8.0;
  draw_dots(c, Eigen::VectorXd::Constant(1, 6.0), one_color(0.1f, 0.2f, 0.3f, 0.4f), DrawSettings{}, f);
  const float* p = img.at(8, 8);
  EXPECT_FLOAT_EQ(p[0], 0.1f + 0.5f * 0.6f);
  EXPECT_FLOAT_EQ(p[3], 0.4f + 0.5f * 0.6f);
  EXPECT_EQ(img.at(0, 0)[0], 0.5f);  // outside: untouched
}

TEST(DrawDots, NothingDrawnForZeroRadiusZeroColourOrOffFrame) {
  Image img(32, 32, 0.25f);
  const std::vector<float> before = img.px;
  Frame f = img.frame();
  Points2 c(4, 2);
  c << 10.0, 10.0,  // radius 0
      20.0, 20.0,   // colour 0
      -30.0, 5.0,   // left of the frame
      5.0, 40.0;    // touches the top edge only
  Eigen::VectorXd r(4);
  r << 0.0, 5.0, 10.0, 8.0;
  C4 col(4, 4);
  col << 1, 1, 1, 1, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1;
  draw_dots(c, r, col, DrawSettings{}, f);
  EXPECT_EQ(std::memcmp(before.data(), img.px.data(), before.size() * sizeof(float)), 0);
}

TEST(DrawDots, DotCoveringTheWholeFrameAndClippedDots) {
  Image img(70, 40);
  Frame f = img.frame();
  Points2 c(3, 2);
  c << 35.0, 20.0, 0.0, 0.0, 70.0, 40.0;  // a huge one, then quarter dots in two corners
  Eigen::VectorXd r(3);
  r << 1e5, 10.0, 10.0;
  C4 col(3, 4);
  col << 0.0f, 0.5f, 0.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f;
  draw_dots(c.topRows(1), r.head(1), col.topRows(1), DrawSettings{}, f);
  for (int j = 0; j < img.h; ++j)
    for (int i = 0; i < img.w; ++i) ASSERT_EQ(img.at(i, j)[1], 0.5f);
  Image corners(70, 40);
  Frame g = corners.frame();
  draw_dots(c.bottomRows(2), r.tail(2), col.bottomRows(2), DrawSettings{}, g);
  EXPECT_NEAR(corners.total_alpha(), 2 * kPi * 100.0 / 4, 1e-3);
}

TEST(DrawLines, HorizontalLineOfWidthTwoCoversTwoRowsPerColumn) {
  Image img(64, 32);
  Frame f = img.frame();
  Points2 a(1, 2), b(1, 2);
  a << -5.0, 15.3;  // across the whole frame
  b << 70.0, 15.3;
  draw_lines(a, b, Eigen::VectorXd::Constant(1, 2.0), one_color(1, 1, 1, 1), DrawSettings{}, f);
  for (int i = 0; i < img.w; ++i) {
    double column = 0.0;
    for (int j = 0; j < img.h; ++j) column += img.alpha(i, j);
    EXPECT_NEAR(column, 2.0, 0.02 * 2.0) << "column " << i;
    EXPECT_EQ(img.alpha(i, 15), 1.0f) << "column " << i;  // the band [14.3, 16.3] holds row 15
    EXPECT_NEAR(img.alpha(i, 14), 0.7f, 0.01f);
    EXPECT_NEAR(img.alpha(i, 16), 0.3f, 0.01f);
    EXPECT_EQ(img.alpha(i, 13), 0.0f);
    EXPECT_EQ(img.alpha(i, 17), 0.0f);
  }
}

TEST(DrawLines, SlantedLineHasItsAreaAndButtEnds) {
  // Length 50, width 1.5, fully inside: total alpha = 75.
  Image img(80, 60);
  Frame f = img.frame();
  Points2 a(1, 2), b(1, 2);
  a << 10.2, 10.7;
  b << 50.2, 40.7;
  draw_lines(a, b, Eigen::VectorXd::Constant(1, 1.5), one_color(1, 1, 1, 1), DrawSettings{}, f);
  EXPECT_NEAR(img.total_alpha(), 75.0, 75.0 * 1e-4);
  // Butt caps: a pixel whose centre lies more than its half-extent along the line (0.7 px)
  // before the start or past the end is untouched; round caps would reach 0.75 px further.
  int near_end = 0;
  for (int j = 0; j < img.h; ++j)
    for (int i = 0; i < img.w; ++i) {
      const double t = (i + 0.5 - 10.2) * 0.8 + (j + 0.5 - 10.7) * 0.6;  // along, of the centre
      if (t < -0.71 || t > 50.71) {
        ASSERT_EQ(img.alpha(i, j), 0.0f) << i << ", " << j;
      }
      near_end += (t < -0.71 && t > -1.5) || (t > 50.71 && t < 51.5);
    }
  EXPECT_GT(near_end, 2);  // the check above did look at pixels just past the ends
}

TEST(DrawLines, ThinLineKeepsItsAreaAsItMovesSubPixel) {
  // A 0.3 px wide line at 30° stepped by 1/8 px across: the deposit stays length × width.
  double lo = 1e9, hi = 0.0;
  for (int k = 0; k < 8; ++k) {
    Image img(48, 48);
    Frame f = img.frame();
    Points2 a(1, 2), b(1, 2);
    const double d = k / 8.0;
    a << 8.0 + d, 10.0;
    b << 8.0 + d + 30.0 * std::cos(kPi / 6), 10.0 + 30.0 * std::sin(kPi / 6);
    draw_lines(a, b, Eigen::VectorXd::Constant(1, 0.3), one_color(1, 1, 1, 1), threads(2), f);
    const double total = img.total_alpha();
    EXPECT_NEAR(total, 9.0, 9.0 * 1e-3) << "step " << k;
    lo = std::min(lo, total);
    hi = std::max(hi, total);
  }
  EXPECT_LT(hi - lo, 0.005);  // only the 1/256 px snapping of the far end changes the length
}

TEST(DrawLines, FarAwayEndPointsAreClippedNotLost) {
  // End points far off screen (a vertex near the camera plane projects anywhere): the part in
  // the frame is still drawn, and nothing overflows.
  Image img(40, 20);
  Frame f = img.frame();
  Points2 a(3, 2), b(3, 2);
  a << -1e300, 10.5, -3e7, -3e7, 1e308, -1e308;
  b << 1e300, 10.5, 3e7 + 20, 3e7 + 20, -1e308, 1e308;  // horizontal, diagonal, far diagonal
  C4 col(3, 4);
  col << 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0;
  draw_lines(a, b, Eigen::VectorXd::Constant(3, 1.0), col, DrawSettings{}, f);
  for (int i = 0; i < img.w; ++i) {
    EXPECT_EQ(img.alpha(i, 10), 1.0f) << "column " << i;  // the band [10, 11] is row 10
    EXPECT_EQ(img.alpha(i, 9), 0.0f);
    EXPECT_EQ(img.alpha(i, 11), 0.0f);
  }
  col.setConstant(1.0f);
  Image img2(40, 20);
  Frame f2 = img2.frame();
  draw_lines(a.bottomRows(2), b.bottomRows(2), Eigen::VectorXd::Constant(2, 1.0), col.bottomRows(2), DrawSettings{}, f2);
  for (float v : img2.px) ASSERT_TRUE(std::isfinite(v));
  EXPECT_GT(img2.total_alpha(), 10.0);  // both diagonals cross the frame
}

TEST(DrawLines, AFarEndWhoseClipParameterRoundsToTheEndIsStillClipped) {
  // Found by fuzz_draw_calls: from (1.1e158, 17) to (−2.9e76, 4e−306) the far end's clip
  // parameter rounds to exactly 2 (the segment's end), so it was left unclipped and its
  // conversion to integer pixels overflowed (UBSan). The line crosses the frame near y = 0.
  Image img(18, 25);
  Frame f = img.frame();
  Points2 a(1, 2), b(1, 2);
  a << 1.0984135100221605e+158, 17;
  b << -2.8777739826209645e+76, 4.2721432512910954e-306;
  draw_lines(a, b, Eigen::VectorXd::Constant(1, 2.0), one_color(1, 1, 1, 1), DrawSettings{}, f);
  for (float v : img.px) ASSERT_TRUE(std::isfinite(v));
  EXPECT_GT(img.total_alpha(), 5.0);  // the band along the bottom rows
}

TEST(DrawLines, ZeroLengthOrWidthDrawsNothing) {
  Image img(16, 16, 0.5f);
  const std::vector<float> before = img.px;
  Frame f = img.frame();
  Points2 a(2, 2), b(2, 2);
  a << 5.0, 5.0, 2.0, 2.0;
  b << 5.0, 5.0, 12.0, 9.0;
  Eigen::VectorXd w(2);
  w << 3.0, 0.0;
  C4 col(2, 4);
  col << 1, 1, 1, 1, 1, 1, 1, 1;
  draw_lines(a, b, w, col, DrawSettings{}, f);
  EXPECT_EQ(std::memcmp(before.data(), img.px.data(), before.size() * sizeof(float)), 0);
}

TEST(DrawThreads, AnyThreadCountGivesIdenticalBytes) {
  const Scene s = random_scene(20000, 5000, 640, 360, 12345);
  Image one(640, 360, 0.05f), two(640, 360, 0.05f), seven(640, 360, 0.05f);
  render(s, 1, one);
  render(s, 2, two);
  render(s, 7, seven);
  // Something was drawn, everywhere.
  int changed = 0;
  for (std::size_t k = 3; k < one.px.size(); k += 4) changed += one.px[k] != 0.05f;
  EXPECT_GT(changed, 640 * 360 / 2);
  EXPECT_EQ(std::memcmp(one.px.data(), two.px.data(), one.px.size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(one.px.data(), seven.px.data(), one.px.size() * sizeof(float)), 0);
}

TEST(DrawTranslation, WholePixelShiftMovesThePictureExactly) {
  const int w = 300, h = 200, sx = 3, sy = 2;
  const Scene s = random_scene(6000, 2000, w, h, 777);
  Scene moved = s;
  moved.centers.col(0).array() += sx;
  moved.centers.col(1).array() += sy;
  for (Points2* p : {&moved.a, &moved.b}) {
    p->col(0).array() += sx;
    p->col(1).array() += sy;
  }
  Image base(w, h), shifted(w, h);
  render(s, 0, base);
  render(moved, 0, shifted);
  int differing = 0, nonzero = 0;
  for (int j = 0; j + sy < h; ++j)
    for (int i = 0; i + sx < w; ++i) {
      differing += std::memcmp(base.at(i, j), shifted.at(i + sx, j + sy), 4 * sizeof(float)) != 0;
      nonzero += base.alpha(i, j) != 0.0f;
    }
  EXPECT_EQ(differing, 0);
  EXPECT_GT(nonzero, w * h / 2);
}

TEST(DrawInput, BadInputThrowsAndLeavesTheFrameUntouched) {
  Image img(32, 32, 0.125f);
  const std::vector<float> before = img.px;
  Frame f = img.frame();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Dot 0 is valid, so a renderer that drew before checking would change the frame.
  Points2 c(2, 2);
  c << 16.0, 16.0, nan, 4.0;
  Eigen::VectorXd r = Eigen::VectorXd::Constant(2, 5.0);
  C4 col = C4::Constant(2, 4, 1.0f);
  EXPECT_THROW(draw_dots(c, r, col, DrawSettings{}, f), std::invalid_argument);
  c(1, 0) = 4.0;
  r(1) = -1.0;
  EXPECT_THROW(draw_dots(c, r, col, DrawSettings{}, f), std::invalid_argument);
  r(1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(draw_dots(c, r, col, DrawSettings{}, f), std::invalid_argument);
  r(1) = 2.0;
  EXPECT_THROW(draw_dots(c, r.head(1), col, DrawSettings{}, f), std::invalid_argument);
  EXPECT_THROW(draw_dots(c, r, col.topRows(1), DrawSettings{}, f), std::invalid_argument);
  col(1, 2) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(draw_dots(c, r, col, DrawSettings{}, f), std::invalid_argument);
  col(1, 2) = 1.0f;
  EXPECT_THROW(draw_dots(c, r, col, threads(-1), f), std::invalid_argument);
  Frame empty{0, 0, nullptr};
  EXPECT_THROW(draw_dots(c, r, col, DrawSettings{}, empty), std::invalid_argument);

  Points2 a(2, 2), b(2, 2);
  a << 2.0, 2.0, 3.0, 3.0;
  b << 30.0, 30.0, 20.0, nan;
  Eigen::VectorXd w = Eigen::VectorXd::Constant(2, 2.0);
  EXPECT_THROW(draw_lines(a, b, w, col, DrawSettings{}, f), std::invalid_argument);
  b(1, 1) = 20.0;
  w(1) = -0.5;
  EXPECT_THROW(draw_lines(a, b, w, col, DrawSettings{}, f), std::invalid_argument);
  w(1) = 2.0;
  EXPECT_THROW(draw_lines(a, b.topRows(1), w, col, DrawSettings{}, f), std::invalid_argument);
  EXPECT_THROW(draw_lines(a, b, w.head(1), col, DrawSettings{}, f), std::invalid_argument);
  EXPECT_THROW(draw_lines(a, b, w, col.topRows(1), DrawSettings{}, f), std::invalid_argument);
  EXPECT_EQ(std::memcmp(before.data(), img.px.data(), before.size() * sizeof(float)), 0);

  // The same inputs, corrected, do draw.
  draw_dots(c, r, col, DrawSettings{}, f);
  draw_lines(a, b, w, col, DrawSettings{}, f);
  EXPECT_NE(std::memcmp(before.data(), img.px.data(), before.size() * sizeof(float)), 0);
}

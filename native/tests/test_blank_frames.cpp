// The draw calls' `blank`: a frame taken as transparent whatever it holds gives the bits the
// call gives on a zeroed frame (draw_stamps has its own test beside its others).
#include "livecanvas/draw_dots.h"
#include "livecanvas/draw_lines.h"
#include "livecanvas/draw_strokes.h"

#include "draw_test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <vector>

using namespace livecanvas;
using namespace livecanvas::test;

namespace {

constexpr int kW = 517, kH = 389;  // 9 by 7 tiles of 64 px; the primitives reach the left ones only
using Colors = Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor>;
using Draw = std::function<void(const DrawSettings&, Frame&, bool blank)>;

Colors random_colors(Rng& rng, Eigen::Index n) {
  Colors c(n, 4);
  for (Eigen::Index i = 0; i < n; ++i) {
    const float a = static_cast<float>(rng.uniform(0.1, 1.0));
    c.row(i) << a * static_cast<float>(rng.uniform()), a * static_cast<float>(rng.uniform()), a * 0.5f, a;
  }
  return c;
}

// Points in the left ~40 % of the frame (x scaled by `reach`: 0 puts them all off it).
Points2 random_points(Rng& rng, Eigen::Index n, double reach) {
  Points2 p(n, 2);
  for (Eigen::Index i = 0; i < n; ++i) p.row(i) << reach * rng.uniform(-20, 0.4 * kW), rng.uniform(-20, kH + 20);
  return p;
}

// draw on a zeroed frame, and blank on frames holding NaN and colour, on 1, 2 and 7 threads.
void expect_blank_is_zeroed(const Draw& draw) {
  Image zeroed(kW, kH);
  Frame z = zeroed.frame();
  draw(threads(2), z, false);
  ASSERT_GT(zeroed.total(3), 100.0);
  ASSERT_EQ(zeroed.total(3), zeroed.total(3));  // no NaN
  for (const int n : {1, 2, 7})
    for (const float held : {std::nanf(""), 0.75f}) {
      Image blank(kW, kH, held);
      Frame f = blank.frame();
      draw(threads(n), f, true);
      EXPECT_EQ(std::memcmp(zeroed.px.data(), blank.px.data(), zeroed.px.size() * sizeof(float)), 0)
          << n << " threads, held " << held;
    }
}

// Nothing reaches the frame: blank clears it, and without blank it is left as it was.
void expect_nothing_drawn_clears_only_a_blank_frame(const Draw& draw_off_frame) {
  Image cleared(kW, kH, 0.75f), kept(kW, kH, 0.75f);
  Frame c = cleared.frame(), k = kept.frame();
  draw_off_frame(threads(2), c, true);
  draw_off_frame(threads(2), k, false);
  EXPECT_EQ(cleared.total(0) + cleared.total(3), 0.0);
  EXPECT_DOUBLE_EQ(kept.total(3), 0.75 * kW * kH);
}

}  // namespace

TEST(BlankFrames, DotsGiveTheBitsOfAZeroedFrame) {
  for (const double reach : {1.0, 0.0}) {
    Rng rng(3);
    const Points2 centers = random_points(rng, 2000, reach).array() - (reach == 0.0 ? 1e4 : 0.0);
    Eigen::VectorXd radii(2000);
    for (Eigen::Index i = 0; i < radii.size(); ++i) radii(i) = rng.uniform(0.3, 12.0);
    const Colors colors = random_colors(rng, 2000);
    const Draw draw = [&](const DrawSettings& s, Frame& f, bool blank) { draw_dots(centers, radii, colors, s, f, blank); };
    reach > 0.0 ? expect_blank_is_zeroed(draw) : expect_nothing_drawn_clears_only_a_blank_frame(draw);
  }
}

TEST(BlankFrames, LinesGiveTheBitsOfAZeroedFrame) {
  for (const double reach : {1.0, 0.0}) {
    Rng rng(5);
    const Points2 a = random_points(rng, 1500, reach).array() - (reach == 0.0 ? 1e4 : 0.0);
    Points2 b = a;
    for (Eigen::Index i = 0; i < b.rows(); ++i) b.row(i) += Eigen::RowVector2d(rng.uniform(-30, 30), rng.uniform(-30, 30));
    Eigen::VectorXd widths(1500);
    for (Eigen::Index i = 0; i < widths.size(); ++i) widths(i) = rng.uniform(0.5, 6.0);
    const Colors colors = random_colors(rng, 1500);
    const Draw draw = [&](const DrawSettings& s, Frame& f, bool blank) { draw_lines(a, b, widths, colors, s, f, blank); };
    reach > 0.0 ? expect_blank_is_zeroed(draw) : expect_nothing_drawn_clears_only_a_blank_frame(draw);
  }
}

TEST(BlankFrames, StrokesGiveTheBitsOfAZeroedFrame) {
  // Strokes are drawn front to back and read the frame's brightest pixel per tile: a blank
  // tile must be cleared before either.
  for (const double reach : {1.0, 0.0}) {
    Rng rng(9);
    const int count = 400, per = 6;
    Strokes s;
    s.points = random_points(rng, count * per, reach).array() - (reach == 0.0 ? 1e4 : 0.0);
    for (int k = 0; k < count; ++k)  // each stroke a short wiggle from its first point
      for (int p = 1; p < per; ++p)
        s.points.row(k * per + p) = s.points.row(k * per + p - 1) + Eigen::RowVector2d(rng.uniform(1, 8), rng.uniform(-5, 5));
    s.widths.resize(count * per);
    for (Eigen::Index i = 0; i < s.widths.size(); ++i) s.widths(i) = rng.uniform(1.0, 9.0);
    for (int k = 0; k <= count; ++k) s.first.push_back(k * per);
    s.colors = random_colors(rng, count);
    const Draw draw = [&](const DrawSettings& settings, Frame& f, bool blank) { draw_strokes(s, settings, f, blank); };
    reach > 0.0 ? expect_blank_is_zeroed(draw) : expect_nothing_drawn_clears_only_a_blank_frame(draw);
  }
}

TEST(BlankFrames, BadInputLeavesABlankFrameUntouched) {
  // Every check comes before the first tile is cleared: a refused call changes no pixel.
  Image frame(kW, kH, 0.75f);
  Frame f = frame.frame();
  Points2 centers(2, 2);
  centers << 10.0, 10.0, std::nan(""), 20.0;
  const Eigen::VectorXd radii = Eigen::VectorXd::Constant(2, 3.0);
  const Colors colors = Colors::Constant(2, 4, 0.5f);
  EXPECT_THROW(draw_dots(centers, radii, colors, threads(2), f, true), std::invalid_argument);
  EXPECT_THROW(draw_lines(centers, centers, radii, colors, threads(2), f, true), std::invalid_argument);
  Strokes s;
  s.points = centers;
  s.widths = radii;
  s.first = {0, 2};
  s.colors = Colors::Constant(1, 4, 0.5f);
  EXPECT_THROW(draw_strokes(s, threads(2), f, true), std::invalid_argument);
  EXPECT_DOUBLE_EQ(frame.total(3), 0.75 * kW * kH);
  EXPECT_DOUBLE_EQ(frame.total(0), 0.75 * kW * kH);
}

#include "livecanvas/cancel.h"
#include "livecanvas/draw_dots.h"
#include "livecanvas/painterly_strokes.h"

#include <gtest/gtest.h>

#include <vector>

using namespace livecanvas;

namespace {

void dots_on(std::vector<float>& pixels, int side) {
  Points2 centers(200, 2);
  for (int i = 0; i < 200; ++i) centers.row(i) << (i * 37) % side, (i * 53) % side;
  const Eigen::VectorXd radii = Eigen::VectorXd::Constant(200, 3.0);
  Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor> colors(200, 4);
  colors.setConstant(0.5f);
  DrawSettings settings;
  settings.threads = 3;
  Frame frame{side, side, pixels.data()};
  draw_dots(centers, radii, colors, settings, frame);
}

}  // namespace

TEST(Cancel, ASetFlagStopsTheDrawingAndNoFlagNeverDoes) {
  const int side = 256;
  std::vector<float> drawn(side * side * 4, 0.0f), again(drawn);
  dots_on(drawn, side);  // outside any scope: never cancelled
  CancelFlag flag;
  {
    CancelScope scope(&flag);
    dots_on(again, side);  // in scope, not set: draws, the same pixels
    EXPECT_EQ(drawn, again);
    flag.cancel();
    std::vector<float> stopped(side * side * 4, 0.0f);
    EXPECT_THROW(dots_on(stopped, side), Cancelled);
    EXPECT_EQ(stopped, std::vector<float>(side * side * 4, 0.0f)) << "no tile starts once the flag is set";
  }
  EXPECT_EQ(current_cancel_flag(), nullptr) << "the scope gives the thread its previous flag back";
  std::vector<float> after(side * side * 4, 0.0f);
  dots_on(after, side);
  EXPECT_EQ(after, drawn);
}

TEST(Cancel, APainterlyPlanStopsWhenTheFlagIsSet) {
  const int w = 64, h = 48;
  std::vector<float> reference(w * h * 4);
  for (int i = 0; i < w * h; ++i) {
    reference[4 * i] = static_cast<float>(i % w) / w;
    reference[4 * i + 1] = static_cast<float>(i / w) / h;
    reference[4 * i + 2] = 0.3f;
    reference[4 * i + 3] = 1.0f;
  }
  PainterlySettings settings;
  CancelFlag flag;
  CancelScope scope(&flag);
  EXPECT_GT(painterly_strokes(reference.data(), w, h, nullptr, settings).radius.size(), 0u);
  flag.cancel();
  EXPECT_THROW(painterly_strokes(reference.data(), w, h, nullptr, settings), Cancelled);
}

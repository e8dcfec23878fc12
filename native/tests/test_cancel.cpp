#include "livecanvas/cancel.h"
#include "livecanvas/draw_dots.h"
#include "livecanvas/painterly_strokes.h"
#include "livecanvas/thread_limit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <thread>
#include <vector>

#include "invalid_argument.h"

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

TEST(ThreadLimit, CapsAllCoresForTheCallingThreadOnly) {
  const int all = threads_for(0);
  ASSERT_GE(all, 1);
  EXPECT_EQ(current_thread_limit(), 0);
  {
    const ThreadLimitScope one(1);
    EXPECT_EQ(threads_for(0), 1);
    EXPECT_EQ(threads_for(5), 5);  // an explicit count is taken as asked
    {
      const ThreadLimitScope three(3);
      EXPECT_EQ(threads_for(0), std::min(all, 3));
    }
    EXPECT_EQ(threads_for(0), 1);  // the outer limit back
    int other = 0;
    std::thread([&] { other = threads_for(0); }).join();
    EXPECT_EQ(other, all);  // another thread has no limit
  }
  EXPECT_EQ(current_thread_limit(), 0);
  EXPECT_EQ(threads_for(0), all);
  EXPECT_TRUE(test::refused_with([] { const ThreadLimitScope none(0); }, {"thread limit must be >= 1, got 0"}));
  EXPECT_TRUE(test::refused_with([] { threads_for(-2); }, {"thread count must be >= 0", "got -2"}));
}

#include "livecanvas/composite_over.h"
#include "draw_test_support.h"
#include "invalid_argument.h"

#include <gtest/gtest.h>

#include <stdexcept>

using namespace livecanvas;
using namespace livecanvas::test;
using livecanvas::test::refused_with;

TEST(CompositeOver, PremultipliedOverPerPixel) {
  Image dst(3, 2), src(3, 2);
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 3; ++i) {
      float* d = dst.at(i, j);
      d[0] = 0.2f, d[1] = 0.4f, d[2] = 0.1f, d[3] = 0.5f;
    }
  float* s = src.at(1, 0);
  s[0] = 0.3f, s[1] = 0.0f, s[2] = 0.6f, s[3] = 0.75f;
  Frame df = dst.frame(), sf = src.frame();
  composite_over(df, sf, 1);
  const float* o = dst.at(1, 0);
  EXPECT_FLOAT_EQ(o[0], 0.3f + 0.2f * 0.25f);
  EXPECT_FLOAT_EQ(o[1], 0.4f * 0.25f);
  EXPECT_FLOAT_EQ(o[2], 0.6f + 0.1f * 0.25f);
  EXPECT_FLOAT_EQ(o[3], 0.75f + 0.5f * 0.25f);
  // Where src is transparent, dst stays exactly as it was.
  EXPECT_EQ(dst.at(0, 0)[0], 0.2f);
  EXPECT_EQ(dst.at(2, 1)[3], 0.5f);
}

TEST(CompositeOver, BitIdenticalForAnyThreadCount) {
  Rng r(9);
  Image base(301, 177), src(301, 177);
  for (std::size_t k = 0; k < base.px.size(); k += 4) {
    const float a = static_cast<float>(r.uniform()), b = static_cast<float>(r.uniform());
    for (int c = 0; c < 3; ++c) {
      base.px[k + c] = a * static_cast<float>(r.uniform());
      src.px[k + c] = b * static_cast<float>(r.uniform());
    }
    base.px[k + 3] = a;
    src.px[k + 3] = b;
  }
  Image one = base, many = base;
  Frame f1 = one.frame(), fm = many.frame(), fs = src.frame();
  composite_over(f1, fs, 1);
  composite_over(fm, fs, 7);
  EXPECT_EQ(one.px, many.px);
  EXPECT_NE(one.px, base.px);
}

TEST(CompositeOver, BadFramesThrowAndLeaveDstAlone) {
  Image dst(4, 4, 0.5f), src(4, 3), big(8, 8);
  const std::vector<float> before = dst.px;
  Frame d = dst.frame(), s = src.frame();
  EXPECT_THROW(composite_over(d, s, 1), std::invalid_argument);  // sizes differ
  Frame same = dst.frame();
  EXPECT_THROW(composite_over(d, same, 1), std::invalid_argument);  // shared pixels
  Frame b = big.frame();
  Frame overlapping{4, 4, big.px.data() + 4};
  EXPECT_THROW(composite_over(overlapping, b, 1), std::invalid_argument);
  Frame empty{0, 0, nullptr};
  EXPECT_THROW(composite_over(empty, empty, 1), std::invalid_argument);
  EXPECT_THROW(composite_over(d, d, -1), std::invalid_argument);
  EXPECT_EQ(dst.px, before);
}

TEST(CompositeOver, IntoItsOwnFrameGivesTheBitsOfCopyingBelowFirst) {
  Rng r(4);
  Image below(213, 97), src(213, 97);
  for (std::size_t k = 0; k < below.px.size(); k += 4) {
    const float a = static_cast<float>(r.uniform()), b = k % 12 == 0 ? 0.0f : static_cast<float>(r.uniform());
    for (int c = 0; c < 3; ++c) {
      below.px[k + c] = a * static_cast<float>(r.uniform());
      src.px[k + c] = b * static_cast<float>(r.uniform());
    }
    below.px[k + 3] = a;
    src.px[k + 3] = b;
  }
  const std::vector<float> below_before = below.px;
  Image copied = below;
  Frame fc = copied.frame(), fs = src.frame();
  composite_over(fc, fs, 1);
  for (int threads : {1, 3}) {
    Image out(213, 97, 0.25f);  // its old pixels are never read
    Frame fo = out.frame(), fb = below.frame();
    composite_over(fb, fs, threads, fo);
    EXPECT_EQ(out.px, copied.px) << threads << " threads";
  }
  EXPECT_EQ(below.px, below_before);
  // below may be out itself: then it is composite_over in place.
  Image in_place = below;
  Frame fi = in_place.frame();
  composite_over(fi, fs, 2, fi);
  EXPECT_EQ(in_place.px, copied.px);
}

TEST(CompositeOver, IntoItsOwnFrameRefusesMismatchedOrOverlappingFrames) {
  Image below(4, 4, 0.5f), src(4, 4), out(4, 4, 0.75f), small(4, 3), big(8, 8);
  const std::vector<float> before = out.px;
  Frame b = below.frame(), s = src.frame(), o = out.frame(), sm = small.frame();
  EXPECT_TRUE(refused_with([&] { composite_over(sm, s, 1, o); }, {"the frame below is 4 by 3"}));
  EXPECT_TRUE(refused_with([&] { composite_over(b, s, 1, sm); }, {"dst is 4 by 3"}));
  EXPECT_TRUE(refused_with([&] { composite_over(b, o, 1, o); }, {"src shares pixels"}));
  EXPECT_TRUE(refused_with([&] { composite_over(s, s, 1, o); }, {"src shares pixels"}));
  Frame part_a{4, 4, big.px.data()}, part_b{4, 4, big.px.data() + 8};
  EXPECT_TRUE(refused_with([&] { composite_over(part_a, s, 1, part_b); }, {"share some pixels"}));
  EXPECT_TRUE(refused_with([&] { composite_over(b, s, -1, o); }, {"thread count must be >= 0"}));
  EXPECT_EQ(out.px, before);
}

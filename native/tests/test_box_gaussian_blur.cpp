#include "livecanvas/box_gaussian_blur.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "invalid_argument.h"

using namespace livecanvas;

namespace {

double box_variance(const std::vector<int>& widths) {
  double v = 0.0;
  for (const int w : widths) v += (static_cast<double>(w) * w - 1.0) / 12.0;
  return v;
}

}  // namespace

TEST(BoxGaussianBlur, WidthsAreOddAndTheirVarianceIsSigmaSquared) {
  for (const double sigma : {0.0, 0.5, 1.0, 2.0, 8.0, 8.5, 30.0, 123.4, 491.0}) {
    const std::vector<int> widths = box_widths_for_gaussian(sigma);
    ASSERT_EQ(widths.size(), static_cast<std::size_t>(kBoxPasses));
    for (const int w : widths) EXPECT_EQ(w % 2, 1) << sigma;
    // Odd widths move the variance in steps of (w + 1) / 3 per pass: within half a step.
    EXPECT_NEAR(box_variance(widths), sigma * sigma, (widths.back() + 1) / 6.0) << sigma;
  }
  EXPECT_EQ(box_widths_for_gaussian(0.0), std::vector<int>(kBoxPasses, 1));
}

TEST(BoxGaussianBlur, AnImpulseSpreadsAsTheGaussianDoes) {
  // One bright pixel in the middle of a dark image: the blur is the kernel itself, which for
  // σ >= 8 keeps the total and is within 10 % of the Gaussian's peak everywhere (9 % low at
  // the centre, where four boxes are flatter than the Gaussian).
  for (const double sigma : {8.0, 20.0, 45.0}) {
    const int n = static_cast<int>(12 * sigma) | 1, c = n / 2;
    std::vector<float> image(static_cast<std::size_t>(n) * n, 0.0f);
    image[static_cast<std::size_t>(c) * n + c] = 1.0f;
    box_gaussian_blur(image.data(), n, n, 1, sigma);
    const double peak = 1.0 / (2.0 * M_PI * sigma * sigma);
    double worst = 0.0, total = 0.0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double d2 = (i - c) * (i - c) + (j - c) * (j - c);
        const double want = peak * std::exp(-0.5 * d2 / (sigma * sigma));
        const double got = image[static_cast<std::size_t>(j) * n + i];
        worst = std::max(worst, std::abs(got - want));
        total += got;
      }
    EXPECT_LT(worst, 0.10 * peak) << "sigma " << sigma;
    EXPECT_NEAR(total, 1.0, 1e-5) << "sigma " << sigma;
  }
}

TEST(BoxGaussianBlur, EdgesAreExtendedByTheirPixels) {
  // A left half of 1 and a right half of 0, four channels: each row is the Gaussian's step
  // response, 0.5 at the boundary, symmetric about it; the far edges stay at 1 and 0 (they
  // are extended, not faded to black); every row alike, every channel alike.
  const int w = 400, h = 7, C = 4;
  std::vector<float> image(static_cast<std::size_t>(w) * h * C);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      for (int ch = 0; ch < C; ++ch) image[(static_cast<std::size_t>(j) * w + i) * C + ch] = i < w / 2 ? 1.0f : 0.0f;
  box_gaussian_blur(image.data(), w, h, C, 20.0);
  const auto at = [&](int i, int j, int ch) { return image[(static_cast<std::size_t>(j) * w + i) * C + ch]; };
  for (int j = 0; j < h; ++j)
    for (int ch = 0; ch < C; ++ch) {
      EXPECT_FLOAT_EQ(at(0, j, ch), 1.0f);
      EXPECT_FLOAT_EQ(at(w - 1, j, ch), 0.0f);
      EXPECT_NEAR(at(w / 2 - 1, j, ch) + at(w / 2, j, ch), 1.0f, 1e-6f);
      for (int i = 0; i < w / 2; ++i) EXPECT_NEAR(at(i, j, ch), 1.0f - at(w - 1 - i, j, ch), 1e-6f) << i;
      EXPECT_EQ(at(123, j, ch), at(123, 0, 0));
    }
  // The Gaussian's step response 19.5 px (0.975σ) inside the boundary: Φ(0.975) = 0.8352.
  EXPECT_NEAR(at(w / 2 - 20, 3, 0), 0.8352f, 0.01f);
}

TEST(BoxGaussianBlur, AFlatRegionKeepsExactlyItsValue) {
  // PAINTERLY stops a stroke where the blurred gradient vanishes: flat must stay flat.
  const int w = 300, h = 200;
  std::vector<float> image(static_cast<std::size_t>(w) * h * 2);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      image[(static_cast<std::size_t>(j) * w + i) * 2] = 0.3712f;
      image[(static_cast<std::size_t>(j) * w + i) * 2 + 1] = i < 100 ? 0.1f : 0.7f;
    }
  box_gaussian_blur(image.data(), w, h, 2, 12.0);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      ASSERT_EQ(image[(static_cast<std::size_t>(j) * w + i) * 2], 0.3712f) << i << ", " << j;
      // The second channel's halves, far from the step, too.
      if (i < 30) ASSERT_EQ(image[(static_cast<std::size_t>(j) * w + i) * 2 + 1], 0.1f);
      if (i >= 170) ASSERT_EQ(image[(static_cast<std::size_t>(j) * w + i) * 2 + 1], 0.7f);
    }
}

TEST(BoxGaussianBlur, SigmaZeroAndTinyImagesAndHugeSigma) {
  std::vector<float> image = {0.1f, 0.9f, 0.4f};
  box_gaussian_blur(image.data(), 3, 1, 1, 0.0);
  EXPECT_EQ(image, (std::vector<float>{0.1f, 0.9f, 0.4f}));
  std::vector<float> one = {0.25f, 0.5f, 0.75f, 1.0f};
  box_gaussian_blur(one.data(), 1, 1, 4, 1000.0);
  EXPECT_EQ(one, (std::vector<float>{0.25f, 0.5f, 0.75f, 1.0f}));  // a lone pixel extended is itself
  // A σ far past the image (capped at its size): finite, within the input's range, symmetric.
  std::vector<float> ramp(64);
  for (int i = 0; i < 64; ++i) ramp[static_cast<std::size_t>(i)] = i / 63.0f;
  box_gaussian_blur(ramp.data(), 64, 1, 1, 1e6);
  for (int i = 0; i < 64; ++i) {
    ASSERT_TRUE(ramp[static_cast<std::size_t>(i)] >= 0.0f && ramp[static_cast<std::size_t>(i)] <= 1.0f);
    EXPECT_NEAR(ramp[static_cast<std::size_t>(i)] + ramp[static_cast<std::size_t>(63 - i)], 1.0f, 1e-5f);
  }
  EXPECT_LT(ramp[0], ramp[63]);
}

TEST(BoxGaussianBlur, SameBitsEveryRun) {
  std::vector<float> a(97 * 61 * 3);
  for (std::size_t p = 0; p < a.size(); ++p) a[p] = static_cast<float>((p * 2654435761u) % 1000) / 999.0f;
  std::vector<float> b = a;
  box_gaussian_blur(a.data(), 97, 61, 3, 9.5);
  box_gaussian_blur(b.data(), 97, 61, 3, 9.5);
  EXPECT_EQ(a, b);
}

TEST(BoxGaussianBlur, SameBitsOnAnyThreadCount) {
  // Blocks of 16 rows, then of 16 columns, split among the threads: sizes with a part block,
  // fewer blocks than threads, and one row.
  for (const auto& [w, h] : {std::pair{97, 61}, std::pair{33, 300}, std::pair{250, 1}}) {
    std::vector<float> one(static_cast<std::size_t>(w) * h * 3);
    for (std::size_t p = 0; p < one.size(); ++p) one[p] = static_cast<float>((p * 2654435761u) % 1000) / 999.0f;
    const std::vector<float> original = one;
    box_gaussian_blur(one.data(), w, h, 3, 9.5, 1);
    ASSERT_NE(one, original);
    for (const int threads : {2, 3, 7, 64, 0}) {
      std::vector<float> image = original;
      box_gaussian_blur(image.data(), w, h, 3, 9.5, threads);
      EXPECT_EQ(image, one) << w << " x " << h << ", " << threads << " threads";
    }
  }
}

TEST(BoxGaussianBlur, BadInputThrowsClearlyAndLeavesThePixels) {
  std::vector<float> image(16, 0.5f);
  const std::vector<float> kept = image;
  EXPECT_TRUE(test::refused_with([&] { box_gaussian_blur(nullptr, 4, 4, 1, 2.0); }, {"box Gaussian blur: the pixels are null"}));
  EXPECT_TRUE(test::refused_with([&] { box_gaussian_blur(image.data(), 0, 4, 1, 2.0); }, {"image size must be in [1, 32768] per side, got 0 by 4"}));
  EXPECT_TRUE(test::refused_with([&] { box_gaussian_blur(image.data(), 4, 40000, 1, 2.0); }, {"got 4 by 40000"}));
  EXPECT_TRUE(test::refused_with([&] { box_gaussian_blur(image.data(), 4, 4, 0, 2.0); }, {"channels must be in [1, 16], got 0"}));
  EXPECT_TRUE(test::refused_with([&] { box_gaussian_blur(image.data(), 4, 4, 1, std::nan("")); }, {"sigma must be finite and >= 0"}));
  EXPECT_TRUE(test::refused_with([&] { box_gaussian_blur(image.data(), 4, 4, 1, -1.0); }, {"sigma must be finite and >= 0, got -1"}));
  EXPECT_TRUE(test::refused_with([&] { box_gaussian_blur(image.data(), 4, 4, 1, 2.0, -1); }, {"threads must be >= 0 (0 = all cores), got -1"}));
  EXPECT_EQ(image, kept);
  EXPECT_TRUE(test::refused_with([&] { box_widths_for_gaussian(1.0, 0); }, {"passes must be >= 1, got 0"}));
  EXPECT_TRUE(test::refused_with([&] { box_widths_for_gaussian(INFINITY); }, {"sigma must be in [0, 1e6], got inf"}));
  EXPECT_TRUE(test::refused_with([&] { box_widths_for_gaussian(2e6); }, {"sigma must be in [0, 1e6]"}));
}

#include "livecanvas/painterly_strokes.h"

#include "livecanvas/draw_strokes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <tuple>
#include <vector>

using namespace livecanvas;

namespace {

// A w by h straight RGBA image from a colour function of the pixel centre.
template <class F>
std::vector<float> make_image(int w, int h, F color) {
  std::vector<float> img(static_cast<std::size_t>(w) * h * 4);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const std::array<float, 4> c = color(i + 0.5, j + 0.5);
      std::copy(c.begin(), c.end(), &img[(static_cast<std::size_t>(j) * w + i) * 4]);
    }
  return img;
}

// Something to paint: a horizontal ramp, a disc, a band of diagonal stripes and a hard edge.
std::vector<float> scene(int w, int h) {
  return make_image(w, h, [&](double x, double y) -> std::array<float, 4> {
    const double u = x / w, v = y / h;
    std::array<float, 4> c{static_cast<float>(0.1 + 0.6 * u), 0.3f, static_cast<float>(0.6 - 0.4 * v), 1.0f};
    if (std::hypot(x - 0.3 * w, y - 0.6 * h) < 0.2 * h) c = {0.9f, 0.8f, 0.1f, 1.0f};
    if (u > 0.55 && u < 0.9 && v > 0.15 && v < 0.55 && std::fmod(x + y, 16.0) < 8.0) c = {0.05f, 0.05f, 0.2f, 1.0f};
    if (u > 0.9) c = {0.95f, 0.95f, 0.95f, 1.0f};
    return c;
  });
}

bool same_bits(const PainterlyStrokes& a, const PainterlyStrokes& b) {
  return a.points.rows() == b.points.rows() && a.first == b.first && a.layer == b.layer &&
         a.radius.size() == b.radius.size() && a.colors.rows() == b.colors.rows() &&
         std::memcmp(a.points.data(), b.points.data(), sizeof(double) * a.points.size()) == 0 &&
         std::memcmp(a.radius.data(), b.radius.data(), sizeof(double) * a.radius.size()) == 0 &&
         std::memcmp(a.colors.data(), b.colors.data(), sizeof(float) * a.colors.size()) == 0;
}

int stroke_count(const PainterlyStrokes& p) { return static_cast<int>(p.first.size()) - 1; }

// The strokes drawn as they will be shown: antialiased strokes of width 2·radius along the
// control polyline, over opaque black. Straight colours with alpha 1 are premultiplied as is.
std::vector<float> render(const PainterlyStrokes& p, int w, int h, int only_layers_below = 1 << 30) {
  Strokes s;
  std::vector<int> keep;
  for (int k = 0; k < stroke_count(p); ++k)
    if (p.layer[k] < only_layers_below) keep.push_back(k);
  int n = 0;
  for (int k : keep) n += p.first[k + 1] - p.first[k];
  s.points.resize(n, 2);
  s.widths.resize(n);
  s.colors.resize(static_cast<Eigen::Index>(keep.size()), 4);
  s.first = {0};
  int at = 0;
  for (std::size_t m = 0; m < keep.size(); ++m) {
    const int k = keep[m];
    for (int i = p.first[k]; i < p.first[k + 1]; ++i, ++at) {
      s.points.row(at) = p.points.row(i);
      s.widths(at) = 2.0 * p.radius(k);
    }
    s.first.push_back(at);
    s.colors.row(static_cast<Eigen::Index>(m)) = p.colors.row(k);
  }
  std::vector<float> frame(static_cast<std::size_t>(w) * h * 4, 0.0f);
  for (std::size_t q = 3; q < frame.size(); q += 4) frame[q] = 1.0f;
  Frame f{w, h, frame.data()};
  draw_strokes(s, DrawSettings{}, f);
  return frame;
}

// Mean linear-RGB distance between two RGBA images over the pixels where allowed (if given).
double mean_error(const std::vector<float>& a, const std::vector<float>& b, const std::vector<float>* mask = nullptr) {
  double sum = 0.0;
  long long count = 0;
  for (std::size_t p = 0; p < a.size() / 4; ++p) {
    if (mask && (*mask)[p] < 0.5f) continue;
    const double dr = a[4 * p] - b[4 * p], dg = a[4 * p + 1] - b[4 * p + 1], db = a[4 * p + 2] - b[4 * p + 2];
    sum += std::sqrt(dr * dr + dg * dg + db * db);
    ++count;
  }
  return sum / static_cast<double>(count);
}

}  // namespace

TEST(PainterlyDeterminism, SameSeedSameBitsOtherSeedOtherOrder) {
  const int w = 160, h = 120;
  const std::vector<float> img = scene(w, h);
  PainterlySettings s;
  const PainterlyStrokes a = painterly_strokes(img.data(), w, h, nullptr, s);
  const PainterlyStrokes b = painterly_strokes(img.data(), w, h, nullptr, s);
  ASSERT_GT(stroke_count(a), 100);
  EXPECT_TRUE(same_bits(a, b));

  s.seed = 2;
  const PainterlyStrokes c = painterly_strokes(img.data(), w, h, nullptr, s);
  EXPECT_FALSE(same_bits(a, c));
  // The first layer is planned on the empty canvas, so it is the same set of strokes, in
  // another order.
  auto first_layer = [](const PainterlyStrokes& p) {
    std::vector<std::vector<double>> strokes;
    for (int k = 0; k < stroke_count(p) && p.layer[k] == 0; ++k) {
      std::vector<double> v;
      for (int i = p.first[k]; i < p.first[k + 1]; ++i) v.insert(v.end(), {p.points(i, 0), p.points(i, 1)});
      strokes.push_back(v);
    }
    return strokes;
  };
  std::vector<std::vector<double>> la = first_layer(a), lc = first_layer(c);
  EXPECT_NE(la, lc);
  std::sort(la.begin(), la.end());
  std::sort(lc.begin(), lc.end());
  EXPECT_EQ(la, lc);
}

TEST(PainterlyDeterminism, SameBitsOnAnyThreadCount) {
  // Bands of blurred rows, rows of grid cells and bands of painted rows are split by the thread
  // count (the painted bands' edges move with it): a plan with a
  // box-blurred brush, sampled ones and one below σ = 0.05, masked or not, on images taller
  // than wide, shorter than a kernel and than the thread count.
  for (const auto& [w, h] : {std::pair{160, 120}, std::pair{37, 211}, std::pair{90, 5}, std::pair{3, 2}}) {
    const std::vector<float> img = scene(w, h);
    std::vector<float> mask(static_cast<std::size_t>(w) * h, 1.0f);
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i)
        if ((i - w / 3) * (i - w / 3) + (j - h / 2) * (j - h / 2) < w * h / 9) mask[static_cast<std::size_t>(j) * w + i] = 0.0f;
    PainterlySettings s;
    s.brush_radii = {20, 6, 2.5, 1};
    s.blur_factor = 0.5;  // σ 10 (the box cascade), 3, 1.25 and 0.5
    for (const float* m : {static_cast<const float*>(nullptr), static_cast<const float*>(mask.data())}) {
      s.threads = 1;
      const PainterlyStrokes one = painterly_strokes(img.data(), w, h, m, s);
      if (w * h > 1000) ASSERT_GT(stroke_count(one), 50);
      for (const int threads : {2, 3, 7, 64, 0}) {
        s.threads = threads;
        EXPECT_TRUE(same_bits(one, painterly_strokes(img.data(), w, h, m, s))) << w << " x " << h << ", " << threads;
      }
    }
  }
}

TEST(PainterlyFlat, FlatReferenceGivesOnlyFirstLayerStrokesOfThatColour) {
  const int w = 100, h = 75;
  const std::vector<float> img = make_image(w, h, [](double, double) { return std::array<float, 4>{0.3f, 0.5f, 0.2f, 1.0f}; });
  PainterlySettings s;  // radii 8, 4, 2; T = 0.1
  const PainterlyStrokes p = painterly_strokes(img.data(), w, h, nullptr, s);
  // One stroke per cell of the first grid (8 px), none after: the canvas matches already.
  ASSERT_EQ(stroke_count(p), 13 * 10);
  for (int k = 0; k < stroke_count(p); ++k) {
    EXPECT_EQ(p.layer[k], 0);
    EXPECT_EQ(p.radius(k), 8.0);
    EXPECT_EQ(p.first[k + 1] - p.first[k], 1);  // no gradient to follow
    EXPECT_NEAR(p.colors(k, 0), 0.3f, 1e-5);
    EXPECT_NEAR(p.colors(k, 1), 0.5f, 1e-5);
    EXPECT_NEAR(p.colors(k, 2), 0.2f, 1e-5);
    EXPECT_NEAR(p.colors(k, 3), 1.0f, 1e-5);
  }
}

TEST(PainterlyWideBrush, FlatAndTransparentPartsStaySoUnderTheBoxBlur) {
  // Brushes wide enough for the box cascade (σ = 40 and 20 px): a cut-out reference, opaque
  // speckle on the left fifth and transparent elsewhere, as a character painted on nothing.
  // Far from the speckle the blur must leave transparent black, not its sums' rounding
  // residues divided by each other; every stroke's colour stays within the reference's.
  const int w = 500, h = 120;
  const std::vector<float> img = make_image(w, h, [](double x, double y) {
    if (x >= 100) return std::array<float, 4>{0.9f, 0.2f, 0.6f, 0.0f};  // colour under zero alpha
    const auto speck = static_cast<float>((static_cast<int>(x * 7.0 + y * 13.0) * 2654435761u % 1000u) / 999.0);
    return std::array<float, 4>{speck, 1.0f - speck, 0.5f * speck, 1.0f};
  });
  PainterlySettings s;
  s.brush_radii = {40.0, 20.0};
  const PainterlyStrokes p = painterly_strokes(img.data(), w, h, nullptr, s);
  ASSERT_GT(stroke_count(p), 0);
  int far = 0;
  for (int k = 0; k < stroke_count(p); ++k) {
    for (int c = 0; c < 4; ++c) {
      EXPECT_GE(p.colors(k, c), 0.0f) << "stroke " << k;
      EXPECT_LE(p.colors(k, c), 1.0f + 1e-5f) << "stroke " << k;
    }
    // Started well past the speckle's reach (4σ of the widest brush): transparent black.
    if (p.points(p.first[k], 0) > 100 + 4 * 40 + 0.5) {
      ++far;
      EXPECT_EQ(p.colors.row(k), Eigen::RowVector4f::Zero()) << "stroke " << k;
    }
  }
  EXPECT_GT(far, 0);
}

TEST(PainterlyEdge, StrokesRunAlongASharpEdge) {
  // Strokes go perpendicular to the luminance gradient. Across a vertical edge the gradient
  // is horizontal, so strokes near it run vertically; across a horizontal edge, horizontally.
  const int n = 128;
  for (const bool vertical : {true, false}) {
    const std::vector<float> img = make_image(n, n, [&](double x, double y) {
      const double c = vertical ? x : y;
      return c < 64.0 ? std::array<float, 4>{0.1f, 0.15f, 0.1f, 1.0f} : std::array<float, 4>{0.9f, 0.7f, 0.8f, 1.0f};
    });
    const PainterlyStrokes p = painterly_strokes(img.data(), n, n, nullptr, PainterlySettings{});
    double along = 0.0, across = 0.0;
    int segments = 0;
    for (int k = 0; k < stroke_count(p); ++k)
      for (int i = p.first[k]; i + 1 < p.first[k + 1]; ++i) {
        const double a0 = vertical ? p.points(i, 0) : p.points(i, 1), a1 = vertical ? p.points(i + 1, 0) : p.points(i + 1, 1);
        if (std::abs(a0 - 64.0) > 12.0 || std::abs(a1 - 64.0) > 12.0) continue;  // near the edge
        const double dx = std::abs(p.points(i + 1, 0) - p.points(i, 0)), dy = std::abs(p.points(i + 1, 1) - p.points(i, 1));
        along += vertical ? dy : dx;
        across += vertical ? dx : dy;
        ++segments;
      }
    ASSERT_GT(segments, 50) << (vertical ? "vertical" : "horizontal");
    EXPECT_GT(along, 20.0 * across) << (vertical ? "vertical" : "horizontal");
  }
}

TEST(PainterlyBounds, StrokesStayInsideTheImageAndTheMaskWithTheirLength) {
  const int w = 150, h = 110;
  const std::vector<float> img = scene(w, h);
  std::vector<float> mask(static_cast<std::size_t>(w) * h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) mask[static_cast<std::size_t>(j) * w + i] = std::hypot(i + 0.5 - 70.0, j + 0.5 - 50.0) < 45.0 ? 1.0f : 0.2f;
  PainterlySettings s;
  s.brush_radii = {6, 3, 1.5};
  s.min_length = 2;
  s.max_length = 9;
  s.curvature_filter = 0.6;
  const PainterlyStrokes p = painterly_strokes(img.data(), w, h, mask.data(), s);
  ASSERT_GT(stroke_count(p), 100);
  ASSERT_EQ(p.radius.size(), stroke_count(p));
  ASSERT_EQ(p.colors.rows(), stroke_count(p));
  ASSERT_EQ(static_cast<int>(p.layer.size()), stroke_count(p));
  ASSERT_EQ(p.first.front(), 0);
  ASSERT_EQ(p.first.back(), p.points.rows());
  int longest = 0;
  for (int k = 0; k < stroke_count(p); ++k) {
    const int len = p.first[k + 1] - p.first[k];
    EXPECT_GE(len, 1);
    EXPECT_LE(len, s.max_length);
    longest = std::max(longest, len);
    EXPECT_EQ(p.radius(k), s.brush_radii[p.layer[k]]);
    if (k > 0) {
      EXPECT_GE(p.layer[k], p.layer[k - 1]);  // coarse to fine
    }
    // Starts on a pixel centre.
    EXPECT_EQ(p.points(p.first[k], 0) - std::floor(p.points(p.first[k], 0)), 0.5);
    EXPECT_EQ(p.points(p.first[k], 1) - std::floor(p.points(p.first[k], 1)), 0.5);
    for (int i = p.first[k]; i < p.first[k + 1]; ++i) {
      const double x = p.points(i, 0), y = p.points(i, 1);
      ASSERT_TRUE(x >= 0.0 && x < w && y >= 0.0 && y < h) << x << ", " << y;
      EXPECT_GE(mask[static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x)], 0.5f) << x << ", " << y;
      if (i > p.first[k]) {
        EXPECT_NEAR(std::hypot(x - p.points(i - 1, 0), y - p.points(i - 1, 1)), p.radius(k), 1e-9);
      }
    }
  }
  EXPECT_EQ(longest, s.max_length);
}

TEST(PainterlyCoverage, PaintedStrokesMatchTheReference) {
  const int w = 192, h = 144;
  const std::vector<float> img = scene(w, h);
  PainterlySettings s;
  const PainterlyStrokes p = painterly_strokes(img.data(), w, h, nullptr, s);
  // Drawn with draw_strokes, everything is covered (alpha 1 over the opaque background
  // anyway; check no background shows: no pixel is left near black where the scene is not).
  const std::vector<float> all = render(p, w, h), coarse = render(p, w, h, 1);
  const double e_all = mean_error(all, img), e_coarse = mean_error(coarse, img);
  // Hertzmann's loop stops refining a cell once its mean error against the blurred reference
  // is below T; against the sharp reference the blur of the finest brush adds a little at
  // edges. The finer layers must have mattered, too.
  EXPECT_LT(e_all, s.threshold);
  EXPECT_LT(e_all, 0.6 * e_coarse);
}

TEST(PainterlyCoverage, MaskedPlanCoversTheMask) {
  const int w = 160, h = 120;
  const std::vector<float> img = scene(w, h);
  std::vector<float> mask(static_cast<std::size_t>(w) * h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      mask[static_cast<std::size_t>(j) * w + i] = (std::abs(i + 0.5 - 80.0) < 50.0 && std::abs(j + 0.5 - 60.0) < 40.0) ? 1.0f : 0.0f;
  const PainterlySettings s;
  const PainterlyStrokes p = painterly_strokes(img.data(), w, h, mask.data(), s);
  const std::vector<float> out = render(p, w, h);
  EXPECT_LT(mean_error(out, img, &mask), s.threshold);
}

TEST(PainterlyValidation, BadInputThrows) {
  const int w = 20, h = 16;
  std::vector<float> img = scene(w, h);
  const PainterlySettings good;
  EXPECT_NO_THROW(painterly_strokes(img.data(), w, h, nullptr, good));
  auto throws = [&](const PainterlySettings& s, const char* what) {
    EXPECT_THROW(painterly_strokes(img.data(), w, h, nullptr, s), std::invalid_argument) << what;
  };
  PainterlySettings s = good;
  s.brush_radii.clear();
  throws(s, "empty brush list");
  s.brush_radii = {4, 4, 2};
  throws(s, "repeated radius");
  s.brush_radii = {2, 4};
  throws(s, "increasing radii");
  s.brush_radii = {8, 0};
  throws(s, "zero radius");
  s.brush_radii = {std::numeric_limits<double>::quiet_NaN()};
  throws(s, "NaN radius");
  s = good;
  s.threshold = -0.1;
  throws(s, "negative threshold");
  s = good;
  s.grid_factor = 0.0;
  throws(s, "zero grid factor");
  s = good;
  s.blur_factor = -1.0;
  throws(s, "negative blur factor");
  s = good;
  s.max_length = 0;
  throws(s, "max_length 0");
  s = good;
  s.min_length = 20;
  throws(s, "min_length > max_length");
  s = good;
  s.curvature_filter = 1.5;
  throws(s, "curvature filter above 1");
  s = good;
  s.threads = -1;
  throws(s, "negative thread count");
  EXPECT_THROW(painterly_strokes(img.data(), 0, h, nullptr, good), std::invalid_argument);
  EXPECT_THROW(painterly_strokes(img.data(), w, 0, nullptr, good), std::invalid_argument);
  EXPECT_THROW(painterly_strokes(img.data(), -3, h, nullptr, good), std::invalid_argument);
  EXPECT_THROW(painterly_strokes(nullptr, w, h, nullptr, good), std::invalid_argument);
  std::vector<float> mask(static_cast<std::size_t>(w) * h, 1.0f);
  mask[7] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(painterly_strokes(img.data(), w, h, mask.data(), good), std::invalid_argument);
  img[4 * 33 + 1] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(painterly_strokes(img.data(), w, h, nullptr, good), std::invalid_argument);
  img[4 * 33 + 1] = std::numeric_limits<float>::infinity();
  EXPECT_THROW(painterly_strokes(img.data(), w, h, nullptr, good), std::invalid_argument);
  img[4 * 33 + 1] = 1e7f;  // out of range: the alpha-weighted blur could overflow
  EXPECT_THROW(painterly_strokes(img.data(), w, h, nullptr, good), std::invalid_argument);
}

TEST(PainterlySmooth, SmoothStrokePassesThroughItsControlPoints) {
  Points2 c(4, 2);
  c << 0.0, 0.0, 4.0, 1.0, 8.0, 0.0, 10.0, 5.0;
  const Points2 s = smooth_stroke(c, 5);
  ASSERT_EQ(s.rows(), 3 * 5 + 1);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(s(5 * i, 0), c(i, 0));
    EXPECT_EQ(s(5 * i, 1), c(i, 1));
  }
  // Evenly spaced collinear controls give evenly spaced points on the line.
  Points2 line(3, 2);
  line << 1.0, 2.0, 3.0, 3.0, 5.0, 4.0;
  const Points2 l = smooth_stroke(line, 4);
  ASSERT_EQ(l.rows(), 9);
  for (int i = 0; i < 9; ++i) {
    EXPECT_NEAR(l(i, 0), 1.0 + 0.5 * i, 1e-12);
    EXPECT_NEAR(l(i, 1), 2.0 + 0.25 * i, 1e-12);
  }
  Points2 one(1, 2);
  one << 3.0, 4.0;
  EXPECT_EQ(smooth_stroke(one, 8), one);
  EXPECT_EQ(smooth_stroke(Points2(0, 2), 8).rows(), 0);
  EXPECT_THROW(smooth_stroke(c, 0), std::invalid_argument);
  c(2, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(smooth_stroke(c, 3), std::invalid_argument);
}

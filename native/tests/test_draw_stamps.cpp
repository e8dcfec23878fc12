#include "livecanvas/composite_over.h"
#include "livecanvas/draw_stamps.h"
#include "livecanvas/load_texture.h"

#include "draw_test_support.h"
#include "invalid_argument.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

using namespace livecanvas;
using namespace livecanvas::test;
using C4 = Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor>;
using Axes = Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A w by h texture from a function of the texel (x, y), y from the bottom: premultiplied RGBA.
template <class F>
Texture make_texture(int w, int h, F f) {
  std::vector<float> px(static_cast<std::size_t>(w) * h * 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) f(x, y, &px[(static_cast<std::size_t>(y) * w + x) * 4]);
  return texture_from_pixels(px.data(), w, h, true);
}

void set(float* p, float r, float g, float b, float a) { p[0] = r, p[1] = g, p[2] = b, p[3] = a; }

// Opaque white inside a 1-texel transparent border.
Texture bordered_white(int side) {
  return make_texture(side, side, [side](int x, int y, float* p) {
    const bool inside = x > 0 && y > 0 && x < side - 1 && y < side - 1;
    set(p, inside, inside, inside, inside);
  });
}

Texture opaque_white(int side) {
  return make_texture(side, side, [](int, int, float* p) { set(p, 1, 1, 1, 1); });
}

// One stamp's inputs.
struct One {
  Points2 c{1, 2};
  Axes ax{1, 4};
  C4 col{1, 4};
  Eigen::VectorXi idx = Eigen::VectorXi::Zero(1);
  One(double x, double y, double ux, double uy, double vx, double vy, float r, float g, float b, float a) {
    c << x, y;
    ax << ux, uy, vx, vy;
    col << r, g, b, a;
  }
};

void draw(const One& s, const std::vector<MipTexture>& tex, Image& img, int n_threads = 1) {
  Frame f = img.frame();
  draw_stamps(s.c, s.ax, s.col, s.idx, tex, threads(n_threads), f);
}

// Many random stamps over (and a little beyond) a w by h frame, with `textures` textures.
struct Scene {
  Points2 c;
  Axes ax;
  C4 col;
  Eigen::VectorXi idx;
};

Scene random_scene(int n, int w, int h, int textures, std::uint64_t seed) {
  Rng rng(seed);
  Scene s;
  s.c.resize(n, 2);
  s.ax.resize(n, 4);
  s.col.resize(n, 4);
  s.idx.resize(n);
  for (int i = 0; i < n; ++i) {
    s.c.row(i) << rng.uniform(-40, w + 40), rng.uniform(-40, h + 40);
    const double size = rng.uniform() < 0.2 ? rng.uniform(0.5, 4) : rng.uniform(4, 90);
    const double angle = rng.uniform(0, 2 * kPi), aspect = rng.uniform(0.3, 1.5), shear = rng.uniform(-0.5, 0.5);
    const double ux = size * std::cos(angle), uy = size * std::sin(angle);
    const double vx = aspect * (-uy + shear * ux), vy = aspect * (ux + shear * uy);
    s.ax.row(i) << ux, uy, vx, vy;
    const float alpha = static_cast<float>(rng.uniform(0.05, 1.0));
    s.col.row(i) << alpha * static_cast<float>(rng.uniform()), alpha * static_cast<float>(rng.uniform()),
        alpha * static_cast<float>(rng.uniform()), alpha;
    s.idx(i) = static_cast<int>(rng.uniform() * textures);
  }
  return s;
}

// A few textures of awkward sizes: soft discs with noisy alpha. Coloured, with transparent
// borders; or grey (r = g = b = a: white brushes, premultiplied).
std::vector<MipTexture> disc_textures(bool grey) {
  std::vector<MipTexture> out;
  const int sides[3][2] = {{64, 64}, {37, 23}, {8, 8}};
  Rng rng(grey ? 7 : 99);
  for (const auto& sd : sides) {
    const int w = sd[0], h = sd[1];
    out.push_back(build_mipmaps(make_texture(w, h, [&](int x, int y, float* p) {
      const double dx = (x + 0.5) / w - 0.5, dy = (y + 0.5) / h - 0.5, r = 2.0 * std::sqrt(dx * dx + dy * dy);
      const float a = static_cast<float>(std::max(0.0, 1.0 - r) * rng.uniform(0.6, 1.0));
      if (grey) return set(p, a, a, a, a);
      const bool border = x == 0 || y == 0 || x == w - 1 || y == h - 1;
      const float av = border ? 0.0f : a;
      set(p, av * static_cast<float>(rng.uniform()), av * 0.5f, av, av);
    })));
  }
  return out;
}

std::vector<MipTexture> scene_textures() { return disc_textures(false); }

void draw(const Scene& s, const std::vector<MipTexture>& tex, Image& img, int n_threads) {
  Frame f = img.frame();
  draw_stamps(s.c, s.ax, s.col, s.idx, tex, threads(n_threads), f);
}

// Draws s into best, avx2 and portable on 2 threads, each by at most that loop (best: the
// widest this CPU has), and restores the loop limit.
void draw_by_each_loop(const Scene& s, const std::vector<MipTexture>& tex, Image& best, Image& avx2, Image& portable) {
  draw(s, tex, best, 2);
  const auto before = draw_detail::limit_stamp_loop(draw_detail::StampLoop::Avx2);
  draw(s, tex, avx2, 2);
  draw_detail::limit_stamp_loop(draw_detail::StampLoop::Portable);
  draw(s, tex, portable, 2);
  draw_detail::limit_stamp_loop(before);
}

std::filesystem::path temp_file(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "livecanvas_test_draw_stamps";
  std::filesystem::create_directories(dir);
  return dir / name;
}

// Writes w by h 8- or 16-bit pixels (top row first, as files store them) with straight alpha.
template <class T>
void write_image(const std::filesystem::path& path, int w, int h, int channels, const std::vector<T>& px, OIIO::TypeDesc type) {
  OIIO::ImageSpec spec(w, h, channels, type);
  spec.attribute("oiio:UnassociatedAlpha", 1);  // write the values as given
  auto out = OIIO::ImageOutput::create(path.string());
  ASSERT_TRUE(out) << OIIO::geterror();
  ASSERT_TRUE(out->open(path.string(), spec)) << out->geterror();
  ASSERT_TRUE(out->write_image(type, px.data())) << out->geterror();
  out->close();
}

double srgb(double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); }

}  // namespace

// --- Stamps -------------------------------------------------------------------------------

TEST(StampDraw, OpaqueTextureGivesExactColourInsideAndLeavesOutsideAlone) {
  const std::vector<MipTexture> tex = {build_mipmaps(bordered_white(8))};
  Image img(100, 100, 0.25f);
  const Image before = img;
  // A 40 px square [30, 70)²: 5 px texels, the inner 6 × 6 opaque, so pixels whose centre is
  // at least one texel centre (7.5 px) inside are exactly the colour.
  draw(One(50, 50, 40, 0, 0, 40, 1, 0, 0, 1), tex, img);
  for (int j = 0; j < 100; ++j)
    for (int i = 0; i < 100; ++i) {
      const float* p = img.at(i, j);
      if (i >= 38 && i <= 61 && j >= 38 && j <= 61) {
        ASSERT_EQ(p[0], 1.0f) << i << "," << j;
        ASSERT_EQ(p[1], 0.0f);
        ASSERT_EQ(p[2], 0.0f);
        ASSERT_EQ(p[3], 1.0f);
      } else if (i < 30 || i >= 70 || j < 30 || j >= 70) {
        ASSERT_EQ(std::memcmp(p, before.at(i, j), 16), 0) << "outside pixel " << i << "," << j << " changed";
      }
    }
  // The transparent border fades the edge: the outermost column inside gets almost nothing.
  EXPECT_LT(img.at(30, 50)[3], 0.26f);
  EXPECT_GT(img.at(35, 50)[3], 0.4f);
}

TEST(StampDraw, AStampFarLargerThanTheFrameDrawsItsPartOfTheTexture) {
  // A perspective close-up: brush stamps thousands of pixels across, centred off the frame.
  // Only the frame's pixels are drawn, and they are the texture's where the stamp lies.
  const std::vector<MipTexture> tex = {build_mipmaps(bordered_white(8))};
  for (const double side : {7473.0, 250000.0}) {
    Image img(64, 48, 0.0f);
    // The stamp [c − side/2, c + side/2)² with c left of the frame: the frame lies in its
    // right half, where the inner texels are opaque.
    const double cx = -0.2 * side, cy = 24.0;
    draw(One(cx, cy, side, 0, 0, side, 0, 1, 0, 1), tex, img);
    for (int j = 0; j < 48; ++j)
      for (int i = 0; i < 64; ++i) ASSERT_EQ(img.at(i, j)[1], 1.0f) << side << ": " << i << "," << j;
  }
  // Wholly beside the frame, however large: nothing.
  Image img(64, 48, 0.0f);
  draw(One(-6e6, 24, 1e7, 0, 0, 1e7, 0, 1, 0, 1), tex, img);
  for (int j = 0; j < 48; ++j)
    for (int i = 0; i < 64; ++i) ASSERT_EQ(img.at(i, j)[3], 0.0f);
}

TEST(StampDraw, ADenormalAxisComponentDrawsTheSquareItAlmostIs) {
  // Found by fuzz_draw_calls: u = (5.9375, −4.2e−314) made an edge coefficient denormal, its
  // inverse infinite, and a row's span NaN, converted to int (UBSan). The stamp is a square
  // to within 1e−314 px: it draws exactly as the square does.
  const std::vector<MipTexture> tex = {build_mipmaps(opaque_white(8))};
  Image square(16, 16, 0.0f), almost(16, 16, 0.0f);
  draw(One(4, 4, 5.9375, 0, 0, 5.9375, 1, 1, 1, 1), tex, square);
  draw(One(4, 4, 5.9375, -4.243991581436479e-314, 0, 5.9375, 1, 1, 1, 1), tex, almost);
  EXPECT_EQ(std::memcmp(square.px.data(), almost.px.data(), square.px.size() * sizeof(float)), 0);
  EXPECT_GT(almost.total_alpha(), 30.0);
}

TEST(StampDraw, AxesOrientTheTexture) {
  // Red on the texture's left half (small s), blue on its right.
  const std::vector<MipTexture> tex = {build_mipmaps(make_texture(8, 8, [](int x, int, float* p) {
    if (x < 4) set(p, 1, 0, 0, 1); else set(p, 0, 0, 1, 1);
  }))};
  {
    Image img(100, 100);
    draw(One(50, 50, 40, 0, 0, 40, 1, 1, 1, 1), tex, img);
    EXPECT_EQ(img.at(40, 50)[0], 1.0f);  // upright: red left,
    EXPECT_EQ(img.at(60, 50)[2], 1.0f);  // blue right
  }
  {
    // Rotated 90° counter-clockwise: u = (0, 40) points up, so s (left → right on the
    // texture) runs bottom → top: red below the centre, blue above, nothing left and right
    // beyond ±20 px.
    Image img(100, 100);
    draw(One(50, 50, 0, 40, -40, 0, 1, 1, 1, 1), tex, img);
    EXPECT_EQ(img.at(50, 40)[0], 1.0f);
    EXPECT_EQ(img.at(50, 40)[2], 0.0f);
    EXPECT_EQ(img.at(50, 60)[2], 1.0f);
    EXPECT_EQ(img.at(50, 60)[0], 0.0f);
    EXPECT_EQ(img.at(40, 50)[0], img.at(60, 50)[0]);  // left and right halves alike now
  }
  {
    // Mirrored (v = (0, −40)): the texture's rows flip, its columns do not.
    Image img(100, 100);
    draw(One(50, 50, 40, 0, 0, -40, 1, 1, 1, 1), tex, img);
    EXPECT_EQ(img.at(40, 50)[0], 1.0f);
    EXPECT_EQ(img.at(60, 50)[2], 1.0f);
  }
}

TEST(StampDraw, TotalAlphaIsTheArea) {
  const std::vector<MipTexture> opaque = {build_mipmaps(opaque_white(16))};
  const std::vector<MipTexture> soft = {build_mipmaps(bordered_white(8))};
  const double cases[][6] = {
      {60.3, 55.1, 40, 0, 0, 40},          // axis-aligned square
      {61.7, 58.9, 37, 12, -9, 25},        // rotated and sheared
      {64.0, 64.0, 50, 50, -20, 20},       // 45°, 70.7 by 28.3
      {60.2, 60.6, -30, 5, 10, 33},        // mirrored (negative determinant)
      {57.25, 63.5, 8 * std::cos(0.3), 8 * std::sin(0.3), -12 * std::sin(0.3), 12 * std::cos(0.3)},
  };
  for (const auto& k : cases) {
    const double area = std::abs(k[2] * k[5] - k[4] * k[3]);
    Image a(128, 128), b(128, 128);
    draw(One(k[0], k[1], k[2], k[3], k[4], k[5], 1, 1, 1, 1), opaque, a);
    EXPECT_NEAR(a.total(3), area, 0.02 * area) << "opaque stamp, axes " << k[2] << " " << k[3] << " " << k[4] << " " << k[5];
    // A bordered texture keeps its mean: 36 of 64 texels opaque (bilinear sampling clamped
    // to the edge integrates to the mean, and the mipmaps keep it when minified).
    draw(One(k[0], k[1], k[2], k[3], k[4], k[5], 1, 1, 1, 1), soft, b);
    EXPECT_NEAR(b.total(3), area * 36.0 / 64.0, 0.02 * area * 36.0 / 64.0) << "bordered stamp, axes " << k[2];
  }
}

TEST(StampDraw, DegenerateAndOffFrameStampsDrawNothing) {
  const std::vector<MipTexture> tex = {build_mipmaps(opaque_white(4))};
  Image img(64, 64, 0.5f);
  const Image before = img;
  draw(One(30, 30, 20, 10, 40, 20, 1, 1, 1, 1), tex, img);     // parallel axes: zero area
  draw(One(30, 30, 0, 0, 0, 0, 1, 1, 1, 1), tex, img);         // zero axes
  draw(One(-500, 30, 20, 0, 0, 20, 1, 1, 1, 1), tex, img);     // off the frame
  draw(One(1e300, -1e300, 20, 0, 0, 20, 1, 1, 1, 1), tex, img);  // far off
  draw(One(30, 30, 20, 0, 0, 20, 0, 0, 0, 0), tex, img);       // transparent colour
  EXPECT_EQ(std::memcmp(img.px.data(), before.px.data(), img.px.size() * sizeof(float)), 0);
}

TEST(StampDraw, StampsCompositeInOrder) {
  const std::vector<MipTexture> tex = {build_mipmaps(opaque_white(4))};
  Image img(64, 64);
  Points2 c(2, 2);
  c << 30, 30, 32, 32;
  Axes ax(2, 4);
  ax << 20, 0, 0, 20, 20, 0, 0, 20;
  C4 col(2, 4);
  col << 1, 0, 0, 1, 0, 0, 0.5f, 0.5f;  // opaque red, then half-transparent blue on top
  Frame f = img.frame();
  draw_stamps(c, ax, col, Eigen::VectorXi::Zero(2), tex, threads(1), f);
  const float* p = img.at(31, 31);
  EXPECT_FLOAT_EQ(p[0], 0.5f);
  EXPECT_FLOAT_EQ(p[2], 0.5f);
  EXPECT_FLOAT_EQ(p[3], 1.0f);
}

TEST(StampThreads, BitIdenticalForAnyThreadCount) {
  // 517 by 389 px: 20 tiles of 128 px, so one and two threads draw in those and seven in the
  // 63 tiles of 64 px: the tile size changes no bit either.
  const std::vector<MipTexture> tex = scene_textures();
  const Scene s = random_scene(20000, 517, 389, 3, 7);
  Image one(517, 389), two(517, 389), seven(517, 389);
  draw(s, tex, one, 1);
  draw(s, tex, two, 2);
  draw(s, tex, seven, 7);
  EXPECT_GT(one.total(3), 1000.0);  // something was drawn
  EXPECT_EQ(std::memcmp(one.px.data(), two.px.data(), one.px.size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(one.px.data(), seven.px.data(), one.px.size() * sizeof(float)), 0);
}

TEST(StampBlank, ABlankFrameGivesTheBitsOfAZeroedOneWhateverItHeld) {
  // Stamps on part of the frame only (the tiles no stamp reaches are cleared too), on one,
  // two and seven threads (128 and 64 px tiles), over a frame holding NaN and over one
  // holding colour; and a call whose stamps all miss the frame clears it all.
  const std::vector<MipTexture> tex = scene_textures();
  Scene s = random_scene(3000, 517, 389, 3, 11);
  s.c.col(0) = s.c.col(0) * 0.4;  // the left 40 % or so: the right-hand tiles have no stamp
  Image zeroed(517, 389);
  draw(s, tex, zeroed, 2);
  EXPECT_GT(zeroed.total(3), 1000.0);
  EXPECT_EQ(zeroed.total(3), zeroed.total(3));  // no NaN came through
  for (const int n : {1, 2, 7})
    for (const float held : {std::nanf(""), 0.75f}) {
      Image blank(517, 389, held);
      Frame f = blank.frame();
      draw_stamps(s.c, s.ax, s.col, s.idx, tex, threads(n), f, true);
      EXPECT_EQ(std::memcmp(zeroed.px.data(), blank.px.data(), zeroed.px.size() * sizeof(float)), 0) << n << " threads, held " << held;
    }
  Scene away = s;
  away.c.array() += 5000.0;
  Image cleared(517, 389, 0.75f);
  Frame f = cleared.frame();
  draw_stamps(away.c, away.ax, away.col, away.idx, tex, threads(2), f, true);
  EXPECT_EQ(cleared.total(0) + cleared.total(3), 0.0);
  Image kept(517, 389, 0.75f);
  Frame g = kept.frame();
  draw_stamps(away.c, away.ax, away.col, away.idx, tex, threads(2), g);  // not blank: left as it was
  EXPECT_DOUBLE_EQ(kept.total(3), 0.75 * 517 * 389);
}

TEST(StampThreads, ManySmallStampsBinnedInRunsGiveTheSameBits) {
  // Stamps are binned in runs counted and filled in parallel, at least 16,384 a run and about
  // two runs a thread: of these 100,000, 73,849 reach the frame, in 2 runs on one thread,
  // 4 on two, 5 on five. Every tile must still list its stamps in input order.
  const std::vector<MipTexture> tex = scene_textures();
  Scene s = random_scene(100000, 517, 389, 3, 17);
  s.ax *= 0.08;  // 0.04–7 px: many stamps per tile, each in few tiles
  Image one(517, 389), two(517, 389), five(517, 389);
  draw(s, tex, one, 1);
  draw(s, tex, two, 2);
  draw(s, tex, five, 5);
  EXPECT_GT(one.total(3), 1000.0);
  EXPECT_EQ(std::memcmp(one.px.data(), two.px.data(), one.px.size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(one.px.data(), five.px.data(), one.px.size() * sizeof(float)), 0);
}

TEST(StampLoops, EveryInnerLoopGivesTheSameBits) {
  // The portable, AVX2 and AVX-512 loops (the widest ones only where this CPU has them) on
  // stamps of every size, shape and mip level, rows of every length, frame edges included.
  const std::vector<MipTexture> tex = scene_textures();
  const Scene s = random_scene(20000, 517, 389, 3, 13);
  Image best(517, 389), avx2(517, 389), portable(517, 389);
  draw_by_each_loop(s, tex, best, avx2, portable);
  EXPECT_GT(best.total(3), 1000.0);
  EXPECT_EQ(std::memcmp(best.px.data(), portable.px.data(), best.px.size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(avx2.px.data(), portable.px.data(), avx2.px.size() * sizeof(float)), 0);
}

TEST(StampLoops, AxisAlignedAndNearlyFlatEdgesGiveTheSameBits) {
  // Edges that are row conditions (axis-aligned stamps, slopes below 1e-12 of their rise) and
  // nearly flat ones, in every orientation, over the frame's edges: the SIMD loops find each
  // row's span their own way, and must find the portable loop's.
  const std::vector<MipTexture> tex = scene_textures();
  const double turns[] = {0.0, 0.5 * kPi, kPi, 1.5 * kPi, 1e-13, -1e-13, 1e-7, 0.5 * kPi + 1e-9, kPi - 1e-6};
  Scene s = random_scene(4000, 517, 389, 3, 41);
  Rng rng(43);
  for (Eigen::Index i = 0; i < s.ax.rows(); ++i) {
    const double angle = turns[i % 9], size = rng.uniform(1, 60), aspect = rng.uniform(0.2, 1.5);
    const double ux = size * std::cos(angle), uy = size * std::sin(angle);
    s.ax.row(i) << ux, uy, -aspect * uy, aspect * ux;
    if (i % 4 == 0) {
      // Whole sizes at whole and half pixels, exactly axis-aligned: spans that end exactly on
      // a pixel centre (where an edge's side, a < 0 or a > 0, decides the pixel).
      const double side = std::floor(rng.uniform(1, 40)), other = std::floor(rng.uniform(1, 40));
      const double sx = (i / 4) % 2 ? side : -side, sy = (i / 8) % 2 ? other : -other;
      s.c.row(i) << 0.5 * std::floor(rng.uniform(-20, 2 * 517 + 20)), 0.5 * std::floor(rng.uniform(-20, 2 * 389 + 20));
      if ((i / 4) % 3 == 0)
        s.ax.row(i) << sx, 0, 0, sy;
      else
        s.ax.row(i) << 0, sy, sx, 0;
    }
    if (i % 50 == 1)  // a denormal component (see ADenormalAxisComponentDrawsTheSquareItAlmostIs)
      s.ax.row(i) << s.ax(i, 0), -4.243991581436479e-314, 0, s.ax(i, 0);
  }
  Image best(517, 389), avx2(517, 389), portable(517, 389);
  draw_by_each_loop(s, tex, best, avx2, portable);
  EXPECT_GT(best.total(3), 1000.0);
  EXPECT_EQ(std::memcmp(best.px.data(), portable.px.data(), best.px.size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(avx2.px.data(), portable.px.data(), avx2.px.size() * sizeof(float)), 0);
  // Grey textures: the AVX2 loop reads one channel, with the same spans.
  const std::vector<MipTexture> grey = disc_textures(true);
  Image grey_best(517, 389), grey_avx2(517, 389), grey_portable(517, 389);
  draw_by_each_loop(s, grey, grey_best, grey_avx2, grey_portable);
  EXPECT_GT(grey_best.total(3), 1000.0);
  EXPECT_EQ(std::memcmp(grey_best.px.data(), grey_portable.px.data(), grey_best.px.size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(grey_avx2.px.data(), grey_portable.px.data(), grey_avx2.px.size() * sizeof(float)), 0);
}

TEST(StampLoops, GreyBrushesGiveTheBitsOfTheirRgbaTexels) {
  // A grey texture's stamps are drawn from one channel where the AVX2 loop runs, and with
  // src.a made by a multiply where the AVX-512 loop does: the same bits as every loop reading
  // all four channels, over a frame that already holds a picture with
  // negative zeros in it (a stamp's transparent texels make them +0 in every loop alike, and
  // they stay where no stamp covers them).
  std::vector<MipTexture> grey = disc_textures(true);
  for (const MipTexture& t : grey) ASSERT_EQ(t.padded_grey.size(), t.levels.size());
  std::vector<MipTexture> rgba = grey;
  for (MipTexture& t : rgba) t.padded_grey.clear();  // the same texels, read as RGBA
  const Scene s = random_scene(300, 517, 389, 3, 29);
  Image under(517, 389);
  Rng rng(31);
  for (std::size_t k = 0; k < under.px.size(); ++k) under.px[k] = rng.uniform() < 0.1 ? -0.0f : static_cast<float>(rng.uniform());
  Image best = under, avx2 = under, portable = under, as_rgba = under;
  draw_by_each_loop(s, grey, best, avx2, portable);
  draw(s, rgba, as_rgba, 2);
  EXPECT_GT(std::abs(best.total(3) - under.total(3)), 100.0);  // something was drawn
  EXPECT_EQ(std::memcmp(best.px.data(), portable.px.data(), best.px.size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(avx2.px.data(), portable.px.data(), avx2.px.size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(as_rgba.px.data(), portable.px.data(), as_rgba.px.size() * sizeof(float)), 0);
  std::size_t negative_zeros = 0;  // some survived where nothing covered them
  for (std::size_t k = 0; k < best.px.size(); ++k) negative_zeros += best.px[k] == 0.0f && std::signbit(best.px[k]);
  EXPECT_GT(negative_zeros, 0u);
}

TEST(StampLoops, OnlyTexturesWithEqualChannelsEverywhereAreGrey) {
  EXPECT_EQ(build_mipmaps(bordered_white(16)).padded_grey.size(), 5u);  // 16, 8, 4, 2, 1
  const MipTexture g = build_mipmaps(bordered_white(16));
  EXPECT_EQ(g.padded_grey[0].size(), 17u * 17u);
  for (std::size_t k = 0; k < g.padded_grey[0].size(); ++k) ASSERT_EQ(g.padded_grey[0][k], g.padded[0][4 * k]);
  // One texel's green off by one step: RGBA only.
  EXPECT_TRUE(build_mipmaps(make_texture(16, 16, [](int x, int y, float* p) {
                const float g = x == 3 && y == 9 ? std::nextafter(0.5f, 1.0f) : 0.5f;
                set(p, 0.5f, g, 0.5f, 0.5f);
              })).padded_grey.empty());
  EXPECT_TRUE(scene_textures()[0].padded_grey.empty());
}

TEST(StampTranslation, WholePixelShiftIsBitExact) {
  const std::vector<MipTexture> tex = scene_textures();
  Scene s = random_scene(5000, 300, 200, 3, 11);
  Image a(300, 200), b(300, 200);
  draw(s, tex, a, 2);
  s.c.col(0).array() += 3.0;
  s.c.col(1).array() += 2.0;
  draw(s, tex, b, 3);
  long long differ = 0;
  for (int j = 0; j + 2 < 200; ++j)
    for (int i = 0; i + 3 < 300; ++i) differ += std::memcmp(a.at(i, j), b.at(i + 3, j + 2), 16) != 0;
  EXPECT_EQ(differ, 0);
  EXPECT_GT(a.total(3), 1000.0);
}

TEST(StampMipmaps, MinifiedCheckerboardIsGreyNotAliased) {
  // 1-texel black and white checks: 32 texels per pixel at 8 px.
  const Texture checks = make_texture(256, 256, [](int x, int y, float* p) {
    const float v = static_cast<float>((x + y) % 2);
    set(p, v, v, v, 1);
  });
  const std::vector<MipTexture> mipped = {build_mipmaps(checks)};
  MipTexture bare;
  bare.levels.push_back(checks);
  const std::vector<MipTexture> unmipped = {bare};
  for (double angle : {0.0, 0.5}) {
    const double ux = 8 * std::cos(angle), uy = 8 * std::sin(angle);
    Image img(32, 32), raw(32, 32);
    draw(One(16.3, 15.8, ux, uy, -uy, ux, 1, 1, 1, 1), mipped, img);
    draw(One(16.3, 15.8, ux, uy, -uy, ux, 1, 1, 1, 1), unmipped, raw);
    int drawn = 0;
    double worst = 0.0, worst_raw = 0.0;
    for (int j = 0; j < 32; ++j)
      for (int i = 0; i < 32; ++i) {
        if (img.at(i, j)[3] == 0.0f) continue;
        ++drawn;
        worst = std::max(worst, std::abs(img.at(i, j)[0] - 0.5));
        worst_raw = std::max(worst_raw, std::abs(raw.at(i, j)[0] - 0.5));
      }
    EXPECT_NEAR(drawn, 64, 8);
    EXPECT_LT(worst, 0.025) << "angle " << angle;  // within 5% of the mean grey
    EXPECT_GT(worst_raw, 0.2) << "without mipmaps the test should see aliasing";
  }
}

TEST(StampInput, BadInputThrowsAndLeavesFrameUntouched) {
  const std::vector<MipTexture> tex = {build_mipmaps(opaque_white(8))};
  Image img(64, 64, 0.3f);
  const Image before = img;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto expect_throw = [&](const One& s, const std::vector<MipTexture>& t, const char* what) {
    Frame f = img.frame();
    EXPECT_THROW(draw_stamps(s.c, s.ax, s.col, s.idx, t, threads(2), f), std::invalid_argument) << what;
    EXPECT_EQ(std::memcmp(img.px.data(), before.px.data(), img.px.size() * sizeof(float)), 0) << what;
  };
  // Each case: the first stamp is fine, the second is bad, so nothing may be drawn first.
  auto two = [](One s) {
    One out(30, 30, 20, 0, 0, 20, 1, 1, 1, 1);
    out.c.conservativeResize(2, 2);
    out.ax.conservativeResize(2, 4);
    out.col.conservativeResize(2, 4);
    out.idx.conservativeResize(2);
    out.c.row(1) = s.c.row(0);
    out.ax.row(1) = s.ax.row(0);
    out.col.row(1) = s.col.row(0);
    out.idx(1) = s.idx(0);
    return out;
  };
  expect_throw(two(One(nan, 30, 20, 0, 0, 20, 1, 1, 1, 1)), tex, "NaN centre");
  expect_throw(two(One(30, 30, 20, nan, 0, 20, 1, 1, 1, 1)), tex, "NaN axes");
  expect_throw(two(One(30, 30, 20, 0, 0, 20, 1, std::numeric_limits<float>::infinity(), 1, 1)), tex, "inf colour");
  expect_throw(two(One(30, 30, 4e7, 0, 0, 20, 1, 1, 1, 1)), tex, "stamp too large");
  One bad_index = two(One(30, 30, 20, 0, 0, 20, 1, 1, 1, 1));
  bad_index.idx(1) = 1;
  expect_throw(bad_index, tex, "index past the end");
  bad_index.idx(1) = -1;
  expect_throw(bad_index, tex, "negative index");
  One sizes = two(One(30, 30, 20, 0, 0, 20, 1, 1, 1, 1));
  sizes.ax.conservativeResize(1, 4);
  expect_throw(sizes, tex, "axes rows");
  sizes = two(One(30, 30, 20, 0, 0, 20, 1, 1, 1, 1));
  sizes.col.conservativeResize(3, 4);
  expect_throw(sizes, tex, "colour rows");
  sizes = two(One(30, 30, 20, 0, 0, 20, 1, 1, 1, 1));
  sizes.idx.resize(1);
  expect_throw(sizes, tex, "index count");
  std::vector<MipTexture> broken = tex;
  broken[0].levels[1].rgba.pop_back();
  expect_throw(One(30, 30, 20, 0, 0, 20, 1, 1, 1, 1), broken, "short texture level");
  broken = tex;
  broken[0].levels[1].width = 3;
  expect_throw(One(30, 30, 20, 0, 0, 20, 1, 1, 1, 1), broken, "misshapen mip level");
  expect_throw(One(30, 30, 20, 0, 0, 20, 1, 1, 1, 1), {MipTexture{}}, "texture without levels");
  {
    const One s(30, 30, 20, 0, 0, 20, 1, 1, 1, 1);
    Frame f = img.frame();
    EXPECT_THROW(draw_stamps(s.c, s.ax, s.col, s.idx, tex, threads(-1), f), std::invalid_argument);
    Frame empty;
    EXPECT_THROW(draw_stamps(s.c, s.ax, s.col, s.idx, tex, threads(1), empty), std::invalid_argument);
  }
  EXPECT_TRUE(refused_with([&] { draw(two(One(30, 30, 20, 0, 0, 20, 1, 1, 1, 1)), {}, img); }, {"stamp 0"}));
}

// --- Compositing --------------------------------------------------------------------------

TEST(CompositeOver, MatchesThePerPixelFormula) {
  Rng rng(3);
  Image dst(131, 197), src(131, 197);
  for (std::size_t p = 0; p < dst.px.size(); p += 4) {
    const float a = static_cast<float>(rng.uniform()), b = static_cast<float>(rng.uniform());
    for (int c = 0; c < 3; ++c) {
      dst.px[p + c] = a * static_cast<float>(rng.uniform());
      src.px[p + c] = b * static_cast<float>(rng.uniform());
    }
    dst.px[p + 3] = a;
    src.px[p + 3] = p % 40 == 0 ? 1.0f : (p % 44 == 0 ? 0.0f : b);  // some opaque, some clear
  }
  Image want = dst;
  for (std::size_t p = 0; p < want.px.size(); p += 4)
    for (int c = 0; c < 4; ++c) want.px[p + c] = src.px[p + c] + dst.px[p + c] * (1.0f - src.px[p + 3]);
  for (int n : {1, 3, 0}) {
    Image out = dst;
    Frame d = out.frame(), s = src.frame();
    composite_over(d, s, n);
    for (std::size_t k = 0; k < out.px.size(); ++k) ASSERT_NEAR(out.px[k], want.px[k], 1e-6f) << k;
    if (n == 3) {
      Image single = dst;
      Frame d1 = single.frame();
      composite_over(d1, s, 1);
      EXPECT_EQ(std::memcmp(out.px.data(), single.px.data(), out.px.size() * sizeof(float)), 0);
    }
  }
  // Opaque src replaces; transparent src keeps.
  Image out = dst;
  Frame d = out.frame(), s = src.frame();
  composite_over(d, s, 2);
  EXPECT_EQ(out.px[3], 1.0f);
  EXPECT_EQ(out.px[0], src.px[0]);
}

TEST(CompositeOver, BadInputThrowsAndLeavesDstUntouched) {
  Image dst(40, 30, 0.5f), src(40, 31, 0.25f), same(40, 30, 0.25f);
  const Image before = dst;
  Frame d = dst.frame(), s = src.frame(), ok = same.frame();
  EXPECT_THROW(composite_over(d, s, 1), std::invalid_argument);
  EXPECT_THROW(composite_over(d, ok, -2), std::invalid_argument);
  EXPECT_THROW(composite_over(d, d, 1), std::invalid_argument);  // shares its pixels
  Frame empty;
  EXPECT_THROW(composite_over(d, empty, 1), std::invalid_argument);
  EXPECT_THROW(composite_over(empty, ok, 1), std::invalid_argument);
  EXPECT_EQ(std::memcmp(dst.px.data(), before.px.data(), dst.px.size() * sizeof(float)), 0);
}

// --- Textures -----------------------------------------------------------------------------

TEST(TextureLoad, PngIsDecodedFromSrgbAndPremultiplied) {
  const auto path = temp_file("rgba8.png");
  // 2 by 2, top row first: grey 128 opaque, white at alpha 128; then red at alpha 0, black.
  const std::vector<std::uint8_t> px = {128, 128, 128, 255, 255, 255, 255, 128, 255, 0, 0, 0, 0, 0, 0, 255};
  write_image(path, 2, 2, 4, px, OIIO::TypeDesc::UINT8);
  const Texture t = load_texture(path.string());
  ASSERT_EQ(t.width, 2);
  ASSERT_EQ(t.height, 2);
  ASSERT_EQ(t.rgba.size(), 16u);
  const float* top_left = &t.rgba[(1 * 2 + 0) * 4];  // the file's top row is our row 1
  const float* top_right = &t.rgba[(1 * 2 + 1) * 4];
  const float* bottom_left = &t.rgba[0];
  EXPECT_NEAR(top_left[0], 0.2158f, 2e-4f);  // sRGB 128 → linear 0.2158
  EXPECT_NEAR(top_left[0], srgb(128.0 / 255.0), 1e-6);
  EXPECT_EQ(top_left[3], 1.0f);
  EXPECT_NEAR(top_right[0], 128.0 / 255.0, 1e-6);  // white, premultiplied by alpha
  EXPECT_NEAR(top_right[3], 128.0 / 255.0, 1e-6);
  EXPECT_EQ(bottom_left[0], 0.0f);  // premultiplied by alpha 0
  EXPECT_EQ(bottom_left[3], 0.0f);
  std::filesystem::remove(path);
}

TEST(TextureLoad, AWhiteBrushFileIsGrey) {
  // The shipped brushes are white with an alpha (scripts/make_textures.py): premultiplied,
  // every channel is the alpha, so their stamps take the one-channel loop.
  const auto path = temp_file("white_brush.png");
  write_image(path, 2, 2, 4, std::vector<std::uint8_t>{255, 255, 255, 0, 255, 255, 255, 77, 255, 255, 255, 200, 255, 255, 255, 255},
              OIIO::TypeDesc::UINT8);
  const MipTexture mip = build_mipmaps(load_texture(path.string()));
  EXPECT_EQ(mip.padded_grey.size(), mip.levels.size());
  std::filesystem::remove(path);
}

TEST(TextureLoad, GreyAlphaAnd16BitExpand) {
  const auto grey = temp_file("grey_alpha.png");
  write_image(grey, 1, 1, 2, std::vector<std::uint8_t>{128, 64}, OIIO::TypeDesc::UINT8);
  const Texture g = load_texture(grey.string());
  const double a = 64.0 / 255.0;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(g.rgba[c], srgb(128.0 / 255.0) * a, 1e-6);
  EXPECT_NEAR(g.rgba[3], a, 1e-6);
  const auto deep = temp_file("rgb16.png");
  write_image(deep, 1, 1, 3, std::vector<std::uint16_t>{32768, 65535, 0}, OIIO::TypeDesc::UINT16);
  const Texture d = load_texture(deep.string());
  EXPECT_NEAR(d.rgba[0], srgb(32768.0 / 65535.0), 1e-6);
  EXPECT_NEAR(d.rgba[1], 1.0, 1e-6);
  EXPECT_EQ(d.rgba[3], 1.0f);
  std::filesystem::remove(grey);
  std::filesystem::remove(deep);
}

TEST(TextureLoad, FloatFilesAreLinear) {
  const auto path = temp_file("linear.exr");
  if (!OIIO::ImageOutput::create(path.string())) GTEST_SKIP() << "OpenImageIO here cannot write EXR";
  // EXR stores premultiplied linear values: kept as they are.
  const std::vector<float> px = {0.25f, 0.5f, 2.0f, 0.5f};
  OIIO::ImageSpec spec(1, 1, 4, OIIO::TypeDesc::FLOAT);
  auto out = OIIO::ImageOutput::create(path.string());
  ASSERT_TRUE(out->open(path.string(), spec));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
  out->close();
  const Texture t = load_texture(path.string());
  EXPECT_FLOAT_EQ(t.rgba[0], 0.25f);
  EXPECT_FLOAT_EQ(t.rgba[1], 0.5f);
  EXPECT_FLOAT_EQ(t.rgba[2], 2.0f);
  EXPECT_FLOAT_EQ(t.rgba[3], 0.5f);
  std::filesystem::remove(path);
}

TEST(TextureLoad, MissingOrBrokenFileThrowsNamingThePath) {
  const std::string missing = (std::filesystem::temp_directory_path() / "livecanvas_no_such_brush.png").string();
  EXPECT_TRUE(refused_with([&] { load_texture(missing); }, {missing}));
  const auto junk = temp_file("junk.png");
  std::ofstream(junk) << "not an image at all";
  EXPECT_TRUE(refused_with([&] { load_texture(junk.string()); }, {junk.string()}));
  std::filesystem::remove(junk);
}

TEST(TextureFromPixels, PremultipliesAndValidates) {
  const float straight[8] = {1.0f, 0.5f, 0.25f, 0.5f, 0.2f, 0.2f, 0.2f, 1.0f};
  const Texture t = texture_from_pixels(straight, 2, 1, false);
  EXPECT_FLOAT_EQ(t.rgba[0], 0.5f);
  EXPECT_FLOAT_EQ(t.rgba[1], 0.25f);
  EXPECT_FLOAT_EQ(t.rgba[3], 0.5f);
  const Texture p = texture_from_pixels(straight, 2, 1, true);
  EXPECT_FLOAT_EQ(p.rgba[0], 1.0f);
  float bad[4] = {0, 0, 0, 1};
  EXPECT_THROW(texture_from_pixels(nullptr, 1, 1, true), std::invalid_argument);
  EXPECT_THROW(texture_from_pixels(bad, 0, 1, true), std::invalid_argument);
  EXPECT_THROW(texture_from_pixels(bad, 1, 20000, true), std::invalid_argument);
  bad[3] = 1.5f;
  EXPECT_THROW(texture_from_pixels(bad, 1, 1, true), std::invalid_argument);
  bad[3] = 1.0f;
  bad[1] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(texture_from_pixels(bad, 1, 1, true), std::invalid_argument);
}

TEST(TextureMipmaps, PaddedLevelsRepeatTheLastColumnAndRow) {
  const Texture t = make_texture(3, 2, [](int x, int y, float* p) {
    for (int c = 0; c < 4; ++c) p[c] = static_cast<float>(10 * y + x + c) / 100.0f;
  });
  const MipTexture m = build_mipmaps(t);
  ASSERT_EQ(m.padded.size(), m.levels.size());
  const std::vector<float>& p = m.padded[0];
  ASSERT_EQ(p.size(), 4u * 4 * 3);
  auto texel = [&](const std::vector<float>& v, int row, int x, int y) { return v[(y * row + x) * 4]; };
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x)
      EXPECT_EQ(texel(p, 4, x, y), texel(t.rgba, 3, std::min(x, 2), std::min(y, 1))) << x << ", " << y;
  EXPECT_EQ(m.padded.back().size(), 4u * 2 * 2);  // the 1 by 1 level, padded to 2 by 2
}

TEST(TextureMipmaps, HalveToOneTexelKeepingTheMean) {
  Rng rng(5);
  for (auto sides : {std::pair<int, int>{37, 23}, {4, 4}, {1, 9}, {64, 2}}) {
    const int w = sides.first, h = sides.second;
    const Texture t = make_texture(w, h, [&](int, int, float* p) {
      const float a = static_cast<float>(rng.uniform());
      set(p, a * static_cast<float>(rng.uniform()), a * 0.5f, 0.0f, a);
    });
    const MipTexture m = build_mipmaps(t);
    auto mean = [](const Texture& x, int c) {
      double s = 0.0;
      for (std::size_t k = static_cast<std::size_t>(c); k < x.rgba.size(); k += 4) s += x.rgba[k];
      return s / (static_cast<double>(x.width) * x.height);
    };
    int lw = w, lh = h;
    for (std::size_t k = 0; k < m.levels.size(); ++k) {
      EXPECT_EQ(m.levels[k].width, lw);
      EXPECT_EQ(m.levels[k].height, lh);
      for (int c : {0, 3}) EXPECT_NEAR(mean(m.levels[k], c), mean(t, c), 1e-5) << w << "x" << h << " level " << k;
      lw = std::max(1, lw / 2);
      lh = std::max(1, lh / 2);
    }
    EXPECT_EQ(m.levels.back().width, 1);
    EXPECT_EQ(m.levels.back().height, 1);
    if (w == 4) {  // even sides: plain 2 × 2 means
      const float* a = t.rgba.data();
      EXPECT_FLOAT_EQ(m.levels[1].rgba[3], (a[3] + a[7] + a[19] + a[23]) / 4.0f);
    }
  }
  Texture broken;
  broken.width = 2;
  broken.height = 2;
  broken.rgba.resize(15);
  EXPECT_THROW(build_mipmaps(broken), std::invalid_argument);
  EXPECT_THROW(build_mipmaps(Texture{}), std::invalid_argument);
}

TEST(StampBuffers, ReleaseGivesTheKeptStampsBack) {
  if (!kPlainMalloc) GTEST_SKIP() << "needs glibc's own allocator counts";
  const std::vector<MipTexture> tex = scene_textures();
  const Scene s = random_scene(100000, 300, 200, 3, 17);
  Image img(300, 200);
  draw(s, tex, img, 1);
  // The stamps are kept in a mapping of their own (on huge pages): ~19 MB of address space,
  // which the heap is a part of too.
  const std::size_t kept = mapped_bytes();
  draw(s, tex, img, 1);
  EXPECT_LT(mapped_bytes(), kept + (1u << 20)) << "a second frame reuses the kept buffer";
  release_kept_stamps();
  EXPECT_GT(kept, mapped_bytes() + (16u << 20)) << "the prepared stamps' buffer should be given back";
}

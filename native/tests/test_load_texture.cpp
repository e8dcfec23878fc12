#include "livecanvas/load_texture.h"

#include "invalid_argument.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

using namespace livecanvas;
using livecanvas::test::refused_with;

namespace {

// sRGB decoding, by its definition (IEC 61966-2-1).
double srgb(double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); }

// A PNG written here: 2 by 2, 8-bit RGBA, first scanline the top of the picture.
struct TempPng {
  std::string path = ::testing::TempDir() + "livecanvas_test_" + std::to_string(::getpid()) + ".png";
  explicit TempPng(const std::vector<std::uint8_t>& rgba, int w, int h, int channels = 4) {
    auto out = OIIO::ImageOutput::create(path);
    EXPECT_TRUE(out);
    OIIO::ImageSpec spec(w, h, channels, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:UnassociatedAlpha", 1);  // the bytes as given: PNG's straight alpha
    EXPECT_TRUE(out->open(path, spec));
    EXPECT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, rgba.data()));
    out->close();
  }
  ~TempPng() { std::remove(path.c_str()); }
};

const float* texel(const Texture& t, int x, int y) { return &t.rgba[(static_cast<std::size_t>(y) * t.width + x) * 4]; }

}  // namespace

TEST(LoadTexture, DecodesSrgbPremultipliesInLinearLightAndPutsRowZeroAtTheBottom) {
  // Top row: opaque white, half-transparent mid grey; bottom row: opaque red, transparent.
  const TempPng png({255, 255, 255, 255, 128, 128, 128, 128,  //
                     255, 0, 0, 255, 10, 20, 30, 0},
                    2, 2);
  const Texture t = load_texture(png.path);
  ASSERT_EQ(t.width, 2);
  ASSERT_EQ(t.height, 2);
  ASSERT_EQ(t.rgba.size(), 16u);
  // Row 0 is the bottom of the picture: the red texel.
  EXPECT_FLOAT_EQ(texel(t, 0, 0)[0], 1.0f);
  EXPECT_FLOAT_EQ(texel(t, 0, 0)[1], 0.0f);
  EXPECT_FLOAT_EQ(texel(t, 0, 0)[3], 1.0f);
  // Fully transparent: nothing at all, whatever colour the file stored.
  for (int k = 0; k < 4; ++k) EXPECT_EQ(texel(t, 1, 0)[k], 0.0f);
  EXPECT_FLOAT_EQ(texel(t, 0, 1)[2], 1.0f);
  // Grey 128 decodes to 0.2158 linear, then times alpha 128/255.
  const double a = 128.0 / 255.0;
  EXPECT_NEAR(texel(t, 1, 1)[3], a, 1e-6);
  EXPECT_NEAR(texel(t, 1, 1)[0], srgb(a) * a, 1e-5);
  EXPECT_NEAR(texel(t, 1, 1)[0], 0.2158605 * a, 1e-5);
}

TEST(LoadTexture, GreyFilesBecomeOpaqueGreyRgba) {
  const TempPng png({0, 255}, 2, 1, 1);
  const Texture t = load_texture(png.path);
  ASSERT_EQ(t.width, 2);
  ASSERT_EQ(t.height, 1);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(texel(t, 0, 0)[k], 0.0f);
    EXPECT_FLOAT_EQ(texel(t, 1, 0)[k], 1.0f);
  }
  EXPECT_EQ(texel(t, 0, 0)[3], 1.0f);
}

TEST(LoadTexture, AMissingFileNamesItsPath) {
  EXPECT_TRUE(refused_with([] { load_texture("/nonexistent/brush.png"); }, {"/nonexistent/brush.png"}));
}

TEST(LoadTexture, GifFilesAreRefusedWithAMessageWhateverTheirName) {
  // Found by fuzz_textures: OpenImageIO 2.4's GIF reader reads past its colour table on a
  // damaged GIF (a SEGV) and tries any file that starts like one. This is the 6 by 5 GIF of
  // the seed corpus, its colour table cut to 2 entries while its pixels index up to 31.
  const std::vector<unsigned char> gif = {
      'G', 'I', 'F', '8', '7', 'a', 6, 0, 5, 0, 0x80, 0, 0, 0, 0, 0, 0xff, 0xff, 0xff, ',', 0, 0, 0, 0, 6, 0, 5, 0, 0,
      8, 0x24, 0, 1, 4, 0x30, 0xb0, 0, 0x42, 5, 0, 2, 0x0e, 0x30, 0x88, 0x60, 1, 0xc0, 0, 4, 0x0d, 0x24, 0x5c, 0, 0x40,
      0x20, 0x81, 0x83, 9, 0x18, 0, 0x14, 0x50, 0xf0, 0x80, 0x42, 0x86, 0x80, 0, ';'};
  for (const char* name : {"brush.gif", "brush.png"}) {
    const std::string path = ::testing::TempDir() + "livecanvas_" + std::to_string(::getpid()) + "_" + name;
    FILE* f = std::fopen(path.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fwrite(gif.data(), 1, gif.size(), f);
    std::fclose(f);
    EXPECT_TRUE(refused_with([&] { load_texture(path); },
                             {name, "is a GIF file, which LiveCanvas does not read", "save it as a PNG"}));
    std::remove(path.c_str());
  }
}

TEST(LoadTexture, AHugeImageIsRefusedFromItsHeaderBeforeAnythingIsAllocated) {
  // Found by fuzz_textures: a Targa header declaring some 165 million texels made the loader
  // ask for 2.6 GB. An 18-byte header claiming 16000 by 16000 (and no pixels) is refused by
  // its size, not by the missing data.
  const std::string path = ::testing::TempDir() + "livecanvas_huge_" + std::to_string(::getpid()) + ".tga";
  const unsigned char header[18] = {0, 0, 2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0x80, 0x3e, 0x80, 0x3e, 32, 8};
  FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  std::fwrite(header, 1, sizeof header, f);
  std::fclose(f);
  EXPECT_TRUE(refused_with([&] { load_texture(path); }, {"is 16000 by 16000 texels; at most 67108864 texels"}));
  std::remove(path.c_str());
  std::vector<float> px(4, 1.0f);
  EXPECT_THROW(texture_from_pixels(px.data(), 16384, 8192, true), std::invalid_argument);  // 2^27 texels
}

TEST(LoadTexture, FromPixelsPremultipliesUnlessToldNotTo) {
  const float straight[] = {0.5f, 1.0f, 0.25f, 0.5f};
  const Texture t = texture_from_pixels(straight, 1, 1, false);
  EXPECT_EQ(t.rgba, (std::vector<float>{0.25f, 0.5f, 0.125f, 0.5f}));
  const Texture p = texture_from_pixels(straight, 1, 1, true);
  EXPECT_EQ(p.rgba, (std::vector<float>{0.5f, 1.0f, 0.25f, 0.5f}));
  const float bad_alpha[] = {0, 0, 0, 1.5f};
  EXPECT_THROW(texture_from_pixels(bad_alpha, 1, 1, true), std::invalid_argument);
  EXPECT_THROW(texture_from_pixels(nullptr, 1, 1, true), std::invalid_argument);
}

TEST(LoadTexture, MipmapsHalveDownToOneTexelAndKeepTheMeanColour) {
  // 5 by 3 texels with a ramp in red: odd sides, so texels are shared between outputs.
  std::vector<float> px;
  double sum = 0.0;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x) {
      const float r = static_cast<float>(x + 5 * y) / 14.0f;
      px.insert(px.end(), {r, 0.0f, 0.0f, 1.0f});
      sum += r;
    }
  const MipTexture m = build_mipmaps(texture_from_pixels(px.data(), 5, 3, true));
  ASSERT_EQ(m.levels.size(), 3u);
  EXPECT_EQ(m.levels[1].width, 2);
  EXPECT_EQ(m.levels[1].height, 1);
  EXPECT_EQ(m.levels[2].width, 1);
  EXPECT_EQ(m.levels[2].height, 1);
  EXPECT_NEAR(m.levels[2].rgba[0], sum / 15.0, 1e-6);
  EXPECT_NEAR(m.levels[2].rgba[3], 1.0, 1e-6);
  ASSERT_EQ(m.padded.size(), 3u);
  EXPECT_EQ(m.padded[0].size(), 6u * 4u * 4u);  // (5 + 1) by (3 + 1) RGBA
}

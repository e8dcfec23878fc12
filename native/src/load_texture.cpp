#include "livecanvas/load_texture.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstring>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>

namespace livecanvas {

namespace {

// The sRGB transfer curve, inverted (IEC 61966-2-1), on an encoded value in [0, 1].
float srgb_to_linear(float encoded) {
  const double e = std::clamp(static_cast<double>(encoded), 0.0, 1.0);
  return static_cast<float>(e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4));
}

void check_sides(int width, int height, const std::string& what) {
  if (width <= 0 || height <= 0)
    throw std::invalid_argument(what + " has no pixels (" + std::to_string(width) + " by " + std::to_string(height) + ")");
  if (width > kMaxTextureSide || height > kMaxTextureSide)
    throw std::invalid_argument(what + " is " + std::to_string(width) + " by " + std::to_string(height) +
                                " texels; at most " + std::to_string(kMaxTextureSide) + " per side are supported");
  if (static_cast<long long>(width) * height > kMaxTextureTexels)
    throw std::invalid_argument(what + " is " + std::to_string(width) + " by " + std::to_string(height) +
                                " texels; at most 67108864 texels (8192 by 8192, 1 GiB as float RGBA) are supported");
}

std::size_t texel_count(int width, int height) { return static_cast<std::size_t>(width) * static_cast<std::size_t>(height); }

// Box-resamples `count` lines of n texels (texel k of line l at src[(l·line + k·step)·4]) to
// m = max(1, ⌊n/2⌋) texels each (written likewise to dst with the same line and step). In
// units of 1/m of an input texel, output i covers [i·n, (i+1)·n) and input k covers
// [k·m, (k+1)·m), so the weights are exact overlaps over n: pairs of ½ for even n.
void halve_lines(const float* src, float* dst, int n, int count, std::size_t line, std::size_t step) {
  const int m = std::max(1, n / 2);
  for (int i = 0; i < m; ++i) {
    const long long lo = static_cast<long long>(i) * n, hi = lo + n;
    const int k0 = static_cast<int>(lo / m), k1 = static_cast<int>(std::min<long long>(n - 1, (hi - 1) / m));
    double weight[4];  // at most 3 inputs overlap one output (n/m < 3)
    int taps = 0;
    for (int k = k0; k <= k1; ++k) {
      const long long a = std::max(lo, static_cast<long long>(k) * m), b = std::min(hi, static_cast<long long>(k + 1) * m);
      weight[taps++] = static_cast<double>(b - a) / static_cast<double>(n);
    }
    for (int l = 0; l < count; ++l) {
      double acc[4] = {0.0, 0.0, 0.0, 0.0};
      for (int q = 0; q < taps; ++q) {
        const float* p = src + (static_cast<std::size_t>(l) * line + static_cast<std::size_t>(k0 + q) * step) * 4;
        for (int c = 0; c < 4; ++c) acc[c] += weight[q] * p[c];
      }
      float* o = dst + (static_cast<std::size_t>(l) * line + static_cast<std::size_t>(i) * step) * 4;
      for (int c = 0; c < 4; ++c) o[c] = static_cast<float>(acc[c]);
    }
  }
}

}  // namespace

Texture texture_from_pixels(const float* rgba, int width, int height, bool premultiplied) {
  if (!rgba) throw std::invalid_argument("texture pixels are null");
  check_sides(width, height, "the texture");
  const std::size_t n = texel_count(width, height);
  for (std::size_t k = 0; k < n; ++k) {
    const float* p = rgba + 4 * k;
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]) || !std::isfinite(p[3]))
      throw std::invalid_argument("texel " + std::to_string(k) + " of the texture is not finite");
    if (p[3] < 0.0f || p[3] > 1.0f)
      throw std::invalid_argument("texel " + std::to_string(k) + " of the texture has alpha " + std::to_string(p[3]) +
                                  "; alpha must be in [0, 1]");
  }
  Texture t;
  t.width = width;
  t.height = height;
  t.rgba.assign(rgba, rgba + 4 * n);
  if (!premultiplied)
    for (std::size_t k = 0; k < n; ++k)
      for (int c = 0; c < 3; ++c) t.rgba[4 * k + c] *= t.rgba[4 * k + 3];
  return t;
}

namespace {
Texture read_texture(const std::string& path, const std::string& what);
}

Texture load_texture(const std::string& path) {
  const std::string what = "texture \"" + path + "\"";
  try {
    return read_texture(path, what);
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::bad_alloc&) {
    // A damaged file can make a reader ask for more memory than there is, whatever its header
    // says (a 6 by 5 TIFF whose strips asked OpenImageIO for 31 GB; found by fuzz_textures).
    throw std::invalid_argument("cannot read " + what + ": it asks for more memory than this machine can give "
                                "(is the file damaged?)");
  } catch (const std::exception& e) {
    // Readers may throw what they meet (a damaged GIF made OpenImageIO's reader throw
    // std::length_error; found by fuzz_textures): still a message about the file, not a crash.
    throw std::invalid_argument("cannot read " + what + ": the reader failed (" + e.what() + "; is the file damaged?)");
  }
}

namespace {

// OpenImageIO 2.4's GIF reader reads past its colour table on damaged files (SEGV) and is
// tried on any file that starts like a GIF, whatever its name (found by fuzz_textures); giflib,
// under it, knows a GIF by these three bytes alone. Blender reads no GIFs either.
bool starts_like_a_gif(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[3] = {};
  return in.read(magic, 3) && magic[0] == 'G' && magic[1] == 'I' && magic[2] == 'F';
}

Texture read_texture(const std::string& path, const std::string& what) {
  if (starts_like_a_gif(path))
    throw std::invalid_argument(what + " is a GIF file, which LiveCanvas does not read (OpenImageIO's GIF reader "
                                "is not safe on damaged files): save it as a PNG");
  // Readers also leave messages in OpenImageIO's per-thread error, which keeps growing until
  // someone takes it (LeakSanitizer found the string held at exit): always take it.
  struct ClearGlobalError {
    ~ClearGlobalError() { OIIO::geterror(); }
  } clear_global_error;
  // Ask for alpha as stored: by default OpenImageIO premultiplies straight alpha itself, but
  // in the encoded (sRGB) values, which darkens soft edges; we premultiply in linear light.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(path, &config);
  if (!in) throw std::invalid_argument("cannot read " + what + ": " + OIIO::geterror());
  const OIIO::ImageSpec spec = in->spec();
  check_sides(spec.width, spec.height, what);
  if (spec.nchannels < 1) throw std::invalid_argument(what + " has no channels");
  // OpenImageIO decodes every channel the file has, however many we keep: a TIFF declaring
  // thousands of channels asked it for 31 GB (found by fuzz_textures). Refused from the header.
  const double file_bytes = static_cast<double>(spec.width) * spec.height * spec.nchannels * spec.format.size();
  if (file_bytes > kMaxTextureFileBytes)
    throw std::invalid_argument(what + " holds " + std::to_string(spec.nchannels) + " channels of " +
                                std::to_string(spec.width) + " by " + std::to_string(spec.height) +
                                " texels (about " + std::to_string(static_cast<long long>(file_bytes / (1 << 20))) +
                                " MiB decoded); at most 1024 MiB are supported");
  const int channels = std::min(spec.nchannels, 4);
  const bool has_alpha = channels == 2 || channels == 4;
  const bool straight = spec.get_int_attribute("oiio:UnassociatedAlpha", 0) != 0;
  const bool encoded = !spec.format.is_floating_point();

  const int w = spec.width, h = spec.height;
  const std::size_t n = texel_count(w, h);
  std::vector<float> raw(n * static_cast<std::size_t>(channels));
  // Integer samples come back normalised to [0, 1].
  if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, raw.data()))
    throw std::invalid_argument("cannot read " + what + ": " + in->geterror());
  in->close();

  Texture t;
  t.width = w;
  t.height = h;
  t.rgba.resize(4 * n);
  for (int y = 0; y < h; ++y) {
    // OpenImageIO's first scanline is the top of the picture; ours is the bottom.
    const float* src = raw.data() + static_cast<std::size_t>(h - 1 - y) * w * channels;
    float* dst = t.rgba.data() + static_cast<std::size_t>(y) * w * 4;
    for (int x = 0; x < w; ++x, src += channels, dst += 4) {
      float c[4];
      if (channels <= 2) {
        c[0] = c[1] = c[2] = src[0];
      } else {
        c[0] = src[0], c[1] = src[1], c[2] = src[2];
      }
      c[3] = has_alpha ? src[channels - 1] : 1.0f;
      for (int k = 0; k < 4; ++k)
        if (!std::isfinite(c[k]))
          throw std::invalid_argument(what + " has a non-finite value at texel (" + std::to_string(x) + ", " +
                                      std::to_string(h - 1 - y) + ")");
      const float a = std::clamp(c[3], 0.0f, 1.0f);
      if (encoded) {
        // The curve applies to colour as stored without alpha: undo a premultiplication the
        // reader did (only if it could not give straight alpha), decode, premultiply.
        const float unmul = (!straight && a > 0.0f) ? 1.0f / a : 1.0f;
        for (int k = 0; k < 3; ++k) dst[k] = srgb_to_linear(c[k] * unmul) * a;
      } else {
        const float mul = straight ? a : 1.0f;
        for (int k = 0; k < 3; ++k) dst[k] = c[k] * mul;
      }
      dst[3] = a;
    }
  }
  return t;
}

}  // namespace

MipTexture build_mipmaps(const Texture& texture) {
  check_sides(texture.width, texture.height, "the texture");
  if (texture.rgba.size() != 4 * texel_count(texture.width, texture.height))
    throw std::invalid_argument("the texture's rgba holds " + std::to_string(texture.rgba.size()) + " floats; " +
                                std::to_string(texture.width) + " by " + std::to_string(texture.height) + " RGBA needs " +
                                std::to_string(4 * texel_count(texture.width, texture.height)));
  MipTexture mip;
  mip.levels.push_back(texture);
  while (mip.levels.back().width > 1 || mip.levels.back().height > 1) {
    const Texture& a = mip.levels.back();
    const int w = std::max(1, a.width / 2), h = std::max(1, a.height / 2);
    // Separable: rows first (a.width → w), then columns (a.height → h).
    std::vector<float> wide(4 * texel_count(w, a.height));
    for (int y = 0; y < a.height; ++y)
      halve_lines(a.rgba.data() + static_cast<std::size_t>(y) * a.width * 4, wide.data() + static_cast<std::size_t>(y) * w * 4,
                  a.width, 1, 0, 1);
    Texture b;
    b.width = w;
    b.height = h;
    b.rgba.resize(4 * texel_count(w, h));
    // Columns: line l is column l (step 1 between lines), texels a row (w) apart.
    halve_lines(wide.data(), b.rgba.data(), a.height, w, 1, static_cast<std::size_t>(w));
    mip.levels.push_back(std::move(b));  // `a` is not used after this (it may move)
  }
  for (const Texture& level : mip.levels) mip.padded.push_back(pad_texture(level));
  const auto grey = [](const std::vector<float>& rgba) {
    for (std::size_t k = 0; k < rgba.size(); k += 4)
      if (std::memcmp(&rgba[k], &rgba[k + 1], sizeof(float)) != 0 || std::memcmp(&rgba[k], &rgba[k + 2], sizeof(float)) != 0 ||
          std::memcmp(&rgba[k], &rgba[k + 3], sizeof(float)) != 0)
        return false;
    return true;
  };
  if (std::all_of(mip.padded.begin(), mip.padded.end(), grey))
    for (const std::vector<float>& level : mip.padded) {
      std::vector<float> one(level.size() / 4);
      for (std::size_t k = 0; k < one.size(); ++k) one[k] = level[4 * k];
      mip.padded_grey.push_back(std::move(one));
    }
  return mip;
}

std::vector<float> pad_texture(const Texture& t) {
  const std::size_t w = static_cast<std::size_t>(t.width), h = static_cast<std::size_t>(t.height);
  if (w == 0 || h == 0 || t.rgba.size() != 4 * w * h) throw std::invalid_argument("pad_texture: the texture is empty or misshapen");
  std::vector<float> out(4 * (w + 1) * (h + 1));
  for (std::size_t y = 0; y <= h; ++y) {
    const float* src = t.rgba.data() + 4 * w * std::min(y, h - 1);
    float* dst = out.data() + 4 * (w + 1) * y;
    std::copy(src, src + 4 * w, dst);
    std::copy(src + 4 * (w - 1), src + 4 * w, dst + 4 * w);
  }
  return out;
}

}  // namespace livecanvas

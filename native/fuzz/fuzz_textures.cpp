// Texture loading (OpenImageIO behind load_texture) from arbitrary bytes: corrupt and
// truncated files of every format a user may pick for a brush, paper or reference (PNG, JPEG,
// OpenEXR, TIFF, BMP, Targa, WebP, HDR, GIF), written to a file named for the format, and
// mipmapping whatever loads.
#include "fuzz_input.h"
#include "livecanvas/load_texture.h"

#include <cstdio>
#include <string>
#include <unistd.h>

using namespace livecanvas;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char* const kFormats[] = {"png", "jpg", "exr", "tif", "bmp", "tga", "webp", "hdr", "gif"};
  if (size == 0) return 0;
  const std::string path = "/tmp/livecanvas-fuzz-" + std::to_string(getpid()) + "." + kFormats[data[0] % 9];
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data + 1, 1, size - 1, f);
    std::fclose(f);
  } else {
    return 0;
  }
  fuzz::expect_clean([&] {
    const Texture t = load_texture(path);
    const MipTexture mip = build_mipmaps(t);
    pad_texture(mip.levels.back());
  });
  std::remove(path.c_str());
  return 0;
}

#pragma once
// Brush textures for draw_stamps: loaded from image files (through OpenImageIO) or made from
// pixels, always held as premultiplied linear float RGBA with row 0 at the bottom (as in the
// Frame of composite_faces.h), and box-filtered into mipmaps for drawing at small sizes.
#include <string>
#include <vector>

namespace livecanvas {

// Largest accepted texture side in texels, and texel count: 2^26 texels (8192 by 8192) are
// 1 GiB as float RGBA, with as much again while a file is decoded; checked from the file's
// header, before anything is allocated.
constexpr int kMaxTextureSide = 16384;
constexpr long long kMaxTextureTexels = 1LL << 26;
// And at most this many bytes of the file's own decoded data (all its channels, as stored).
constexpr double kMaxTextureFileBytes = 1073741824.0;

// A texture: #height rows (row 0 at the bottom) of #width texels.
struct Texture {
  int width = 0, height = 0;
  std::vector<float> rgba;  // width * height * 4 floats, premultiplied linear RGBA
};

// Inputs:
//   path  an image file OpenImageIO can read (PNG, JPEG, TIFF, EXR, …); the first subimage is
//         used. Integer files (8 and 16 bit) are taken as sRGB-encoded colour and decoded to
//         linear (alpha is linear in every format); floating-point files (EXR, float TIFF)
//         are taken as linear already. 1 channel is grey, 2 are grey + alpha, 3 are RGB, 4 or
//         more are RGBA (extra channels are ignored). Straight (unassociated) alpha, as PNG
//         stores it, is premultiplied after decoding, in linear light; alpha that the file
//         stores premultiplied (EXR) is kept. Alpha is clamped to [0, 1].
// Returns the texture, rows flipped so that row 0 is the bottom of the picture.
// Throws std::invalid_argument, naming the path, when the file is missing or unreadable,
//   larger than 16384 px per side or 2^26 texels in all, holds more than 1 GiB of decoded
//   channels (a file of thousands of channels), holds non-finite values, or is a GIF (by its
//   first bytes, whatever its name), and when the reader throws or runs out of memory.
Texture load_texture(const std::string& path);

// Inputs:
//   rgba           width * height * 4 floats, linear RGBA, row 0 at the bottom
//   width, height  in [1, 16384]
//   premultiplied  whether rgba is premultiplied already; if not, colour is multiplied by
//                  alpha here
// Returns a copy as a Texture.
// Throws std::invalid_argument for a null pointer, sizes out of range, non-finite values or
//   alpha outside [0, 1].
Texture texture_from_pixels(const float* rgba, int width, int height, bool premultiplied);

// A texture and its successively halved versions: levels[0] is the texture, levels[k] is
// max(1, ⌊w/2^k⌋) by max(1, ⌊h/2^k⌋), the last one 1 by 1.
struct MipTexture {
  std::vector<Texture> levels;
  // levels[k] again with its last column and last row repeated: (w + 1) by (h + 1) texels,
  // RGBA (see pad_texture). draw_stamps samples these; made by build_mipmaps (draw_stamps
  // pads a level itself where they are missing).
  std::vector<std::vector<float>> padded;
  // For a grey texture (every texel's r, g, b and a the same bits: a white brush,
  // premultiplied), each padded level's one channel, (w + 1) by (h + 1) floats; else empty.
  // Made by build_mipmaps; draw_stamps' AVX2 loop then reads a quarter of the texels, and its
  // AVX-512 loop takes src.a from any channel. Both trust it: a MipTexture edited by hand
  // must clear it unless its levels stay grey, or those loops' bits differ from the others'.
  std::vector<std::vector<float>> padded_grey;
};

// A texture's texels with a copy of its last column on the right and of its last row on top,
// (w + 1) by (h + 1) RGBA: bilinear reads of texel x + 1 and row y + 1 then need no clamping
// (the copies are what clamping would read) and a row's two texels are adjacent.
std::vector<float> pad_texture(const Texture& texture);

// Inputs:
//   texture  a texture with pixels (sizes as in texture_from_pixels)
// Returns its mipmaps, padded too (MipTexture::padded, and MipTexture::padded_grey for a grey
//   texture). Each level is the box-filtered previous one: an even side is averaged
//   in pairs; an odd side n becomes ⌊n/2⌋ texels that each average an exact n/⌊n/2⌋-texel
//   stretch (a texel shared by two outputs is split between them by its overlap), so every
//   level covers the same picture, none is shifted, and the mean colour is kept.
// Throws std::invalid_argument for a texture without pixels, with sides out of range, or
//   whose rgba does not hold width * height * 4 floats.
MipTexture build_mipmaps(const Texture& texture);

}  // namespace livecanvas

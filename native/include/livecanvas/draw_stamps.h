#pragma once
// The STAMPS style: one textured, oriented quad per stamp (a brush dab), composited "over" a
// premultiplied float RGBA frame (the Frame of composite_faces.h: row 0 at the bottom, pixel
// (i, j) covers [i, i+1] × [j, j+1], x right, y up, coordinates in pixels).
//
// Stamp i covers the parallelogram centre + s·u + t·v, s, t in [−½, ½), where (u, v) are its
// axes: their lengths give its size, their directions its rotation, and any pair with nonzero
// area is allowed (shear and mirroring included). Texture coordinate (s + ½, t + ½) runs over
// the texture's [0, 1]²: s along the texture's rows (left to right), t along its columns
// (bottom to top), so u = (w, 0), v = (0, h) shows the texture upright at w by h pixels.
//
// Sampling: every pixel whose centre lies in the parallelogram is drawn with the texture
// sampled bilinearly at its centre (clamped to the edge texels) from the mip level of the
// stamp's texel-to-pixel footprint: level log2(σ), σ the largest singular value of the map
// from pixels to texels, which does not change when a stamp rotates. Between levels k and
// k + 1 the two are blended across the middle eighth of the octave (log2 σ within k + ½ ± 1/16)
// and one level is sampled alone elsewhere ("brilinear", as GPUs do): a stamp that grows or
// shrinks over frames changes continuously, never pops, at half the lookups of trilinear for
// most stamps. A stamp larger than its texture (σ <= 1) samples level 0 alone.
//
// Antialiasing comes from the texture: textures should have a transparent border (the
// add-on's brushes do), so that bilinear sampling fades to nothing over about one texel (at
// the mip level used, about one pixel) before the parallelogram's edge. A texture opaque to
// its edge gives hard, pixel-centre-sampled edges (their area is still right on average).
//
// Centres are snapped to 1/256 px and every per-pixel quantity is computed relative to the
// stamp's own integer pixel, so moving all stamps by whole pixels moves the picture by
// exactly those pixels, bit for bit. Tiles and threads as in draw_dots.h: stamps are binned
// by the tiles their bounding box touches (128 × 128, or 64 × 64 where that gives each thread
// fewer than four), in input order, each tile is done by one thread, and the result is
// bit-identical for any thread count and tile size. The inner loops run on SSE2,
// or AVX2 (two pixels at a time) or AVX-512F (four) where the CPU has them, chosen at run
// time; every path does the same single-precision operations in the same order (no fused
// multiply-adds), so the picture does not depend on which one ran.
#include "livecanvas/composite_faces.h"
#include "livecanvas/draw_dots.h"
#include "livecanvas/load_texture.h"

#include <Eigen/Core>
#include <vector>

namespace livecanvas {

// Largest accepted stamp: its bounding box may be at most this many pixels wide and high. A
// stamp only costs the pixels of the frame it covers, so a close-up's huge strokes draw; past
// 2^24 px the camera is inside the stroke (and centres stop fitting the int pixel grid).
constexpr double kMaxStampExtent = 16777216.0;

// Stamps whose parallelogram is smaller than this (in px²) are degenerate and draw nothing:
// they would cover a pixel centre only by accident.
constexpr double kMinStampArea = 1e-6;

// Inputs:
//   centers        #N by 2 stamp centres in pixels
//   axes           #N by 4 (ux, uy, vx, vy) in pixels: stamp i covers centre + s·u + t·v,
//                  s, t in [−½, ½); finite, with |ux| + |vx| and |uy| + |vy| (the bounding
//                  box) at most kMaxStampExtent (2^24); an area |ux·vy − vx·uy| below 1e-6 draws nothing
//   colors         #N by 4 premultiplied linear RGBA tint: a pixel gets texel × colour per
//                  channel; (0, 0, 0, 0) draws nothing
//   texture_index  #N indices into textures
//   textures       mipmapped textures (from build_mipmaps): each has at least one level,
//                  level 0 at most 16384 per side, level k halved from level k−1 as
//                  build_mipmaps makes it (max(1, ⌊n/2⌋)), each level's rgba the right size.
//                  Texel values are not re-checked here (load_texture, texture_from_pixels
//                  and build_mipmaps only make finite ones).
//   settings       thread count (>= 0)
//   blank          false: the stamps are composited over what the frame holds; true: the
//                  frame is taken as transparent (0) whatever it holds, and every pixel is
//                  written, each tile cleared by the thread that draws it, which brings it into
//                  that core's cache (the same bits as zeroing the frame first, without a pass
//                  of its own over the frame's memory)
// Output:
//   frame          stamp i is composited over it after stamps 0 … i−1 (index 0 is at the
//                  bottom): out = src + out·(1 − src.a) per channel, src = texel × colour
// Throws std::invalid_argument for mismatched sizes, non-finite values, stamps too large,
//   texture indices out of range, malformed textures, more than 50M stamps, a negative
//   thread count or a frame without pixels (or larger than 32768 px per side); the frame is
//   untouched then.
void draw_stamps(const Eigen::Ref<const Points2>& centers,
                 const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>>& axes,
                 const Eigen::Ref<const Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor>>& colors,
                 const Eigen::Ref<const Eigen::VectorXi>& texture_index, const std::vector<MipTexture>& textures,
                 const DrawSettings& settings, Frame& frame, bool blank = false);

// Gives back the buffer of prepared stamps that the calling thread keeps from one
// draw_stamps call to the next (up to 128 MB; fresh memory each frame costs a page fault per
// 4 KB): for when frames stop coming. The next call on this thread allocates afresh.
void release_kept_stamps();

namespace draw_detail {

// The inner loops draw_stamps chooses from (see the top of this header).
enum class StampLoop { Best, Avx2, Portable };

// Limits draw_stamps to at most this loop, for the whole process, so that tests can check
// that every loop gives the same bits; Best (the default) takes the widest the CPU has.
// Returns the previous limit.
StampLoop limit_stamp_loop(StampLoop loop);

}  // namespace draw_detail

}  // namespace livecanvas

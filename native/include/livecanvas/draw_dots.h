#pragma once
// The DOTS style: one antialiased disc per particle, composited "over" a premultiplied float
// RGBA frame (the Frame of composite_faces.h: row 0 at the bottom, pixel (i, j) covers
// [i, i+1] × [j, j+1], x right, y up, coordinates in pixels).
//
// Coverage is the exact area of disc ∩ pixel (closed form, see draw_dots.cpp), so a dot far
// smaller than a pixel still deposits its area π r² and moves smoothly at sub-pixel steps
// instead of popping. Centres are snapped to 1/256 px and every per-pixel quantity is
// computed relative to the dot's own integer pixel, so moving all dots by whole pixels moves
// the picture by exactly those pixels, bit for bit.
//
// The frame is cut into 64 × 64 tiles; dots are binned by the tiles their bounding box
// touches, in input order, and each tile is composited by one thread. Every pixel therefore
// sees the same dots in the same order with the same arithmetic: the result is bit-identical
// for any thread count.
#include "livecanvas/composite_faces.h"

#include <Eigen/Core>
#include <algorithm>
#include <functional>
#include <vector>

namespace livecanvas {

using Points = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;

struct DrawSettings {
  int threads = 0;  // worker threads (>= 0; at most 1024 are used); 0 = hardware concurrency
};

// Largest accepted primitive count, radius and line width: beyond them the input is surely a
// mistake (and would only waste memory and time).
constexpr long long kMaxDrawPrimitives = 50'000'000;
constexpr double kMaxDrawRadius = 1e6;  // px, also the largest line width

// Inputs:
//   centers   #N by 2 disc centres in pixels
//   radii     #N radii in pixels, finite and in [0, 1e6]; 0 draws nothing
//   colors    #N by 4 premultiplied linear RGBA; (0, 0, 0, 0) draws nothing (a colour with
//             alpha 0 but some RGB adds light, as premultiplied "over" says)
//   settings  thread count (>= 0)
// Output:
//   frame     disc i is composited over it after discs 0 … i−1 (index 0 is at the bottom):
//             out = src·cov + out·(1 − src.a·cov) per channel, cov = area of disc ∩ pixel
// Throws std::invalid_argument for mismatched sizes, non-finite values, radii out of range,
//   more than 50M discs, a negative thread count or a frame without pixels (or larger than
//   32768 px per side); the frame is untouched then.
void draw_dots(const Points& centers, const Eigen::VectorXd& radii,
               const Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor>& colors,
               const DrawSettings& settings, Frame& frame);

// Shared by draw_dots and draw_lines; not part of the API.
namespace draw_detail {

constexpr int kTile = 64;  // tile side in pixels

// Throws std::invalid_argument unless the frame has pixels and at most 32768 per side.
void check_frame(const Frame& frame);

// settings.threads, or the hardware concurrency for 0 (at least 1); throws for negative.
int thread_count(const DrawSettings& settings);

// Primitives binned by tile, in primitive order: tile t lists items[first[t] .. first[t+1]).
struct TileBins {
  std::vector<std::size_t> first;
  std::vector<int> items;
};

// Bins primitives 0 … count−1 into `tiles` tiles: visit(k, add) must call add(t) for each
// tile t that primitive k touches, the same way each time (it is called twice: to count,
// then to fill, so that the lists are allocated once).
template <class Visit>
TileBins bin_by_tile(int tiles, std::size_t count, const Visit& visit) {
  TileBins bins;
  bins.first.assign(static_cast<std::size_t>(tiles) + 1, 0);
  for (std::size_t k = 0; k < count; ++k) visit(k, [&](int t) { ++bins.first[static_cast<std::size_t>(t) + 1]; });
  for (int t = 0; t < tiles; ++t) bins.first[t + 1] += bins.first[t];
  bins.items.resize(bins.first.back());
  std::vector<std::size_t> fill(bins.first.begin(), bins.first.end() - 1);
  for (std::size_t k = 0; k < count; ++k) visit(k, [&](int t) { bins.items[fill[t]++] = static_cast<int>(k); });
  return bins;
}

// The kTile × kTile tiles of a width × height frame.
struct TileGrid {
  int width, height, tiles_x, tiles_y;
  TileGrid(int w, int h) : width(w), height(h), tiles_x((w + kTile - 1) / kTile), tiles_y((h + kTile - 1) / kTile) {}
  int count() const { return tiles_x * tiles_y; }
  // Inclusive pixel bounds of tile t.
  void bounds(int t, int& x0, int& x1, int& y0, int& y1) const {
    x0 = (t % tiles_x) * kTile;
    y0 = (t / tiles_x) * kTile;
    x1 = std::min(x0 + kTile, width) - 1;
    y1 = std::min(y0 + kTile, height) - 1;
  }
};

// Bins primitives by the tiles their pixel box touches: each has int members x0, x1, y0, y1
// (inclusive, clipped to the frame); one with x0 > x1 is empty and in no tile.
template <class Primitive>
TileBins bin_by_box(const TileGrid& grid, const Primitive* primitives, std::size_t count) {
  return bin_by_tile(grid.count(), count, [&](std::size_t k, auto&& add) {
    const Primitive& p = primitives[k];
    if (p.x0 > p.x1) return;
    for (int ty = p.y0 / kTile; ty <= p.y1 / kTile; ++ty)
      for (int tx = p.x0 / kTile; tx <= p.x1 / kTile; ++tx) add(ty * grid.tiles_x + tx);
  });
}

// Runs work(c) for c = 0 … chunks−1 on up to `threads` threads (this one included; fewer if
// threads cannot be started: running out of them is no error, the others take the chunks).
// work must not throw. Which thread does a chunk must not change what it computes.
void parallel_chunks(int chunks, int threads, const std::function<void(int)>& work);

// Runs work(t) once for every tile t whose bin is not empty, on up to `threads` threads
// (fewer if threads cannot be started); each tile is done wholly by one thread. work must
// not throw.
void run_tiles(const TileBins& bins, int threads, const std::function<void(int)>& work);

// Asks for the tile's pixels to be brought into cache: a tile's rows lie far apart in the
// frame, and waiting for them one miss at a time costs more than the drawing.
void prefetch_tile(const Frame& frame, int tx0, int tx1, int ty0, int ty1);

// Premultiplied "over" of colour src at coverage cov onto one pixel.
inline void over(float* dst, const float* src, float cov) {
  const float keep = 1.0f - src[3] * cov;
  // Spelled out so that the compiler can do the four channels at once.
  const float r = src[0] * cov + dst[0] * keep, g = src[1] * cov + dst[1] * keep;
  const float b = src[2] * cov + dst[2] * keep, a = src[3] * cov + dst[3] * keep;
  dst[0] = r;
  dst[1] = g;
  dst[2] = b;
  dst[3] = a;
}

}  // namespace draw_detail
}  // namespace livecanvas

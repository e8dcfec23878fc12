#pragma once
// Decorative mosaic tile placement after Hausner 2001 ("Simulating Decorative Mosaics",
// SIGGRAPH): square tiles whose sides follow the edges of a reference image, spaced by a
// centroidal Voronoi relaxation with square cells, and kept off the edges so that the grout
// lines run along them, as mosaicists lay their rows.
//
// The method, on the CPU:
//  1. Edges. Luminance (Rec. 709 weights on linear RGB) and alpha are blurred with the 5-tap
//     binomial kernel (σ = 1 px) and differentiated with the Sobel operator normalised to
//     units per pixel (÷ 8). A pixel is an edge where either gradient magnitude exceeds
//     edge_threshold, or where it is allowed by the mask and 4-adjacent to a pixel that is not
//     (the mask's boundary is an edge too). Alpha counts so that a cut-out's outline is an edge
//     even where its colour matches the background.
//  2. Distance field d: exact Euclidean distance from each pixel centre to the nearest edge
//     pixel centre (Felzenszwalb–Huttenlocher separable transform, linear time). The tile
//     orientation φ is the direction of ∇d modulo 90° (a square looks the same turned by 90°),
//     averaged as the 4φ unit vector over a box of about half a tile so that pixel staircases
//     and the medial axis do not jitter it. Tiles within 3 tile sizes of an edge follow it
//     exactly; from 3 to 6 tile sizes the field blends smoothly (smoothstep, in the 4φ domain)
//     to angle 0, the axis-aligned grid of a mosaic's background; without any edge every tile
//     is axis-aligned.
//  3. Start: a jittered grid, one uniform point per tile_size square, kept where it falls on an
//     allowed non-edge pixel.
//  4. Relaxation. Every allowed non-edge pixel goes to the tile whose L∞ distance, measured in
//     the tile's own rotated frame (max(|dx'|, |dy'|), (dx', dy') the offset turned by −angle),
//     is smallest, but only up to 1.5 tile sizes, and only along a 4-connected path of such
//     pixels on which that tile's label spread (raster sweeps, like a vector distance
//     transform): a cell therefore never crosses an edge, open or closed; it may only reach
//     around the end of one. Edge pixels belong to no tile: they are the grout. Each tile then
//     moves to its cell's centroid, is pushed along ∇d to tile_size / 2 from the nearest edge
//     pixel centre if it came closer (a few projection steps; in a gap narrower than a tile it
//     keeps the position that was furthest from both sides), and takes the angle of φ there.
//     A tile whose cell is empty (its centre's pixel taken by a tile less than a pixel away)
//     is removed.
//  5. Colours: the mean reference colour over each final cell.
// Cost: linear in pixels per iteration (a few raster sweeps, no search among tiles).
//
// Coordinates are pixels: x right, y up, pixel (i, j) covers [i, i+1] × [j, j+1], row 0 at
// the bottom; pixel centres stand for their pixels. Deterministic: the same inputs give the
// same bits on any thread count (the sweeps in a fixed order, DeterministicRandom for the start).
#include "livecanvas/points.h"

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace livecanvas {

struct MosaicSettings {
  // Side of a tile in pixels: finite, at least 1 and at most the image's smaller side.
  double tile_size = 8.0;
  // Relaxation steps, 0 to 100000 (0 returns the settled start).
  int iterations = 20;
  // Luminance (or alpha) gradient magnitude, per pixel, of the Sobel operator on the blurred
  // image, above which a pixel is an edge: finite and >= 0. A step of contrast c peaks at
  // about 0.31 c, so 0.1 finds steps of contrast 0.35 and more.
  double edge_threshold = 0.1;
  // Seed of the jittered start.
  std::uint64_t seed = 1;
  // Threads (>= 0; 0 = all cores, within the caller's ThreadLimit) for the distance and
  // orientation fields (row by row, column by column) and the read-only checks of whether the
  // label sweeps settled; the sweeps themselves run in order, so the tiles are the same for any
  // count.
  int threads = 0;
};

struct MosaicTiles {
  // #N by 2 tile centres in pixels, each on an allowed non-edge pixel.
  Points2 centers;
  // #N tile angles in radians, in (−π/4, π/4]: the direction of one pair of the tile's sides
  // (the other pair is at +90°).
  Eigen::VectorXd angles;
  // #N by 4 mean reference colour over each tile's final cell, linear RGBA with straight
  // alpha: RGB is alpha-weighted (the plain mean where the cell is fully transparent), A the
  // plain mean.
  Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor> colors;
  // iterations + 1 values: Σ over assigned pixels of the squared L∞ distance to their tile
  // (px²), before each step and after the last. Mostly decreasing; angle updates and edge
  // pushes change the metric, so it is not monotone.
  std::vector<double> energy;
};

// Places mosaic tiles on the reference.
// Inputs:
//   reference_rgba  #H by #W by 4 row-major linear RGBA, straight alpha, row 0 at the bottom;
//                   every value finite, alpha in [0, 1]; #H · #W at most 1 << 26
//   width           #W >= 1
//   height          #H >= 1
//   mask            #H by #W row-major values in [0, 1], or null for everywhere: tiles and
//                   cells only where mask >= 0.5
//   s               settings
// Returns the tiles (none where the mask allows nothing). Throws std::invalid_argument for
// bad input: null reference, zero size, non-finite pixels or mask values, alpha or mask
// outside [0, 1], tile size not in [1, min(#W, #H)], more than 10'000'000 grid squares of
// tile_size, iterations out of range, negative or non-finite threshold.
MosaicTiles mosaic_tiles(const float* reference_rgba, int width, int height, const float* mask,
                         const MosaicSettings& s = {});

// The edge pixels of step 1, for previews and tests.
// Inputs: reference_rgba, width, height, mask as for mosaic_tiles; edge_threshold as in
//   MosaicSettings.
// Returns #H by #W row-major: 1 for an edge pixel, 0 otherwise (pixels the mask excludes are 0).
std::vector<std::uint8_t> mosaic_edge_pixels(const float* reference_rgba, int width, int height, const float* mask,
                                             double edge_threshold = 0.1);

}  // namespace livecanvas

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
#include "livecanvas/points.h"

#include <Eigen/Core>

namespace livecanvas {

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
//   blank     false: drawn over what the frame holds; true: the frame is taken as transparent
//             whatever it holds and every pixel is written, as in draw_stamps.h
// Output:
//   frame     disc i is composited over it after discs 0 … i−1 (index 0 is at the bottom):
//             out = src·cov + out·(1 − src.a·cov) per channel, cov = area of disc ∩ pixel
// Throws std::invalid_argument for mismatched sizes, non-finite values, radii out of range,
//   more than 50M discs, a negative thread count or a frame without pixels (or larger than
//   32768 px per side); the frame is untouched then.
void draw_dots(const Points2& centers, const Eigen::VectorXd& radii,
               const Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor>& colors,
               const DrawSettings& settings, Frame& frame, bool blank = false);

}  // namespace livecanvas

#pragma once
// The MESH style: antialiased wireframe lines, composited "over" a premultiplied float RGBA
// frame (the Frame of composite_faces.h: row 0 at the bottom, pixel (i, j) covers
// [i, i+1] × [j, j+1], x right, y up, coordinates in pixels).
//
// A line is the rectangle of constant width around its segment, with BUTT caps: it ends
// exactly at its endpoints, so the lines of a wireframe do not pile up extra alpha where they
// meet (round caps would draw every vertex once per edge). A zero-length segment draws
// nothing; draw a dot for a point.
//
// Coverage is the exact area of rectangle ∩ pixel: in closed form along the line's body and
// by clipping the pixel square at its ends (see draw_lines.cpp), so lines thinner than a
// pixel keep their area and move smoothly. Endpoints are snapped to 1/256 px and everything
// per pixel is computed relative to the line's own integer pixel: moving all lines by whole
// pixels moves the picture by exactly those pixels. Tiles and threads as in draw_dots.h: the
// result is bit-identical for any thread count.
#include "livecanvas/composite_faces.h"
#include "livecanvas/draw_dots.h"

#include <Eigen/Core>

namespace livecanvas {

// Inputs:
//   a, b      #N by 2 segment endpoints in pixels: line i runs from a.row(i) to b.row(i)
//   widths    #N line widths in pixels, finite and in [0, 1e6]; 0 draws nothing
//   colors    #N by 4 premultiplied linear RGBA; (0, 0, 0, 0) draws nothing
//   settings  thread count (>= 0)
//   blank     false: drawn over what the frame holds; true: the frame is taken as transparent
//             whatever it holds and every pixel is written, as in draw_stamps.h
// Output:
//   frame     line i is composited over it after lines 0 … i−1 (index 0 is at the bottom):
//             out = src·cov + out·(1 − src.a·cov) per channel, cov = area of line ∩ pixel
// Throws std::invalid_argument for mismatched sizes, non-finite values, widths out of range,
//   more than 50M lines, a negative thread count or a frame without pixels (or larger than
//   32768 px per side); the frame is untouched then.
void draw_lines(const Points2& a, const Points2& b, const Eigen::VectorXd& widths,
                const Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor>& colors,
                const DrawSettings& settings, Frame& frame, bool blank = false);

}  // namespace livecanvas

#pragma once
// The STROKES style: antialiased polyline brush strokes with a width that varies along them
// (taper), composited "over" a premultiplied float RGBA frame (the Frame of composite_faces.h:
// row 0 at the bottom, pixel (i, j) covers [i, i+1] × [j, j+1], x right, y up, pixels).
//
// A stroke is the union of its segments, each the convex hull of two discs: one at each end
// point, of diameter the width there (a round-capped segment whose width varies linearly; a
// stroke of one point is a round dot). The stroke is composited ONCE per pixel with the
// coverage of that union, so a stroke that meets or crosses itself does not darken where its
// segments overlap (joints, sharp corners, loops).
//
// Coverage of a pixel by a shape is clamp(0.5 − d, 0, 1), d the signed distance from the
// pixel centre to the shape's edge (negative inside): a one-pixel linear ramp across the
// edge, exact for axis-aligned edges and within a few percent of the true area elsewhere.
// Widths below 1 px would alias (a thin line slipping between pixel centres), so a segment is
// drawn at least 1 px wide and its coverage is scaled by the width where that is below 1
// (taken at the pixel's projection onto the segment): thin strokes and tapered tips fade out
// instead of breaking up, and deposit about their width per unit length.
//
// Points are snapped to 1/256 px and everything per pixel is computed relative to each
// segment's own integer pixel, so moving all strokes by whole pixels moves the picture by
// exactly those pixels, bit for bit. Tiles and threads as in draw_dots.h (strokes binned in
// input order by the 64 × 64 tiles their segments touch): the result is bit-identical for any
// thread count.
#include "livecanvas/composite_faces.h"
#include "livecanvas/draw_dots.h"

#include <Eigen/Core>
#include <vector>

namespace livecanvas {

// Largest accepted stroke width (px): a wider brush is surely a mistake.
constexpr double kMaxStrokeWidth = 1e4;

struct Strokes {
  Points2 points;           // #P by 2 all strokes' points, in pixels
  Eigen::VectorXd widths;  // #P full width at each point, px, finite and in [0, 1e4]
  // #S+1 offsets into points, non-decreasing, from 0 to #P: stroke k is
  // points[first[k] .. first[k+1]). A stroke without points draws nothing; an empty `first`
  // is accepted for no strokes at all (with no points and no colours).
  std::vector<int> first;
  // #S by 4 premultiplied linear RGBA, one per stroke; (0, 0, 0, 0) draws nothing
  Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor> colors;
};

// Inputs:
//   strokes   the strokes (see Strokes); at most 50M points and 50M strokes
//   settings  thread count (>= 0)
//   blank     false: drawn over what the frame holds; true: the frame is taken as transparent
//             whatever it holds and every pixel is written, as in draw_stamps.h
// Output:
//   frame     stroke k is composited over it after strokes 0 … k−1 (index 0 is at the bottom):
//             out = src·cov + out·(1 − src.a·cov) per channel, cov = coverage of the stroke
//             (the union of its segments) as described above. Computed front to back (the
//             same up to float rounding), so that what lies under an opaque stroke's inside
//             costs nothing: see draw_strokes.cpp.
// Throws std::invalid_argument for mismatched sizes, bad offsets, non-finite values, widths
//   out of range, too many points or strokes, a negative thread count or a frame without
//   pixels (or larger than 32768 px per side); the frame is untouched then.
void draw_strokes(const Strokes& strokes, const DrawSettings& settings, Frame& frame, bool blank = false);

// Gives back the segment buffer that the calling thread keeps from one draw_strokes call to
// the next (up to 64 MB; fresh memory each frame costs a page fault per 4 KB): for when
// frames stop coming. The next call on this thread allocates afresh.
void release_kept_segments();

}  // namespace livecanvas

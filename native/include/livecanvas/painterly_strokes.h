#pragma once
// The PAINTERLY style's planning: Hertzmann's layered curved brush strokes (A. Hertzmann,
// "Painterly Rendering with Curved Brush Strokes of Multiple Sizes", SIGGRAPH 1998: his
// Algorithm 1 with makeSplineStroke), planned ONCE on a reference image. The caller maps the
// control points onto a deforming mesh afterwards, so the painting moves with the character;
// nothing here draws into a frame.
//
// For each brush radius R1 > … > Rn (largest first) the reference is blurred (Gaussian,
// σ = fσ·Ri: the sampled kernel up to σ = 8 px, the box cascade of box_gaussian_blur.h above,
// so that large brushes at high resolutions cost no more per pixel), and a grid of step fg·Ri
// is laid over the image. Wherever the mean colour error between the canvas painted so far and
// the blurred reference over a cell exceeds T, a stroke
// starts at the cell's pixel of largest error, takes the blurred colour there and follows the
// direction perpendicular to the luminance gradient (along edges and isophotes) in steps of
// Ri. The canvas starts "infinitely far" from every colour, so the first layer paints all the
// allowed area; finer layers only fix what the coarser ones got wrong. Within a layer the
// strokes are painted in a shuffled order (Hertzmann's randomisation, seeded here), and the
// canvas of the next layer is the rasterisation of everything planned so far (an internal,
// non-antialiased capsule fill of radius Ri along each stroke's control polyline).
//
// Deterministic: single-threaded, randomness from DeterministicRandom, so the same input and
// settings give the same strokes, bit for bit, run after run.
#include "livecanvas/points.h"

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace livecanvas {

struct PainterlySettings {
  // R1 > … > Rn, brush radii in px (finite, > 0, at most 1e4, strictly decreasing).
  std::vector<double> brush_radii{8, 4, 2};
  // T: mean colour error over a grid cell (Euclidean distance of linear RGB) above which the
  // cell gets a stroke; finite, >= 0.
  double threshold = 0.1;
  // fσ: layer i uses the reference blurred by a Gaussian of σ = fσ·Ri; finite, >= 0 (0 = no
  // blur).
  double blur_factor = 1.0;
  // fg: the grid step of layer i is fg·Ri, rounded to whole pixels (at least 1); finite, > 0.
  double grid_factor = 1.0;
  // Control points per stroke: a stroke may stop because the canvas already matches the
  // reference better than its colour would only once it has more than min_length points, and
  // it stops at max_length points in any case (0 <= min_length <= max_length,
  // 1 <= max_length <= 100000).
  int min_length = 4;
  int max_length = 16;
  // fc in [0, 1]: each step's direction is fc·(new) + (1 − fc)·(previous), so 1 follows the
  // image exactly and smaller values give straighter strokes.
  double curvature_filter = 1.0;
  // Seeds the shuffle of each layer's stroke order.
  std::uint64_t seed = 1;
  // Threads for the blurs and the grid cells' strokes (>= 0; 0 = hardware concurrency). Each
  // row and each cell is its own, so the plan is the same for any count.
  int threads = 0;
};

struct PainterlyStrokes {
  Points2 points;           // #P by 2 control points, px in the reference (x right, y up)
  std::vector<int> first;  // #S+1 offsets: stroke k is points[first[k] .. first[k+1])
  Eigen::VectorXd radius;  // #S brush radius of each stroke, px
  // #S by 4 straight (not premultiplied) linear RGBA: the blurred reference colour at the
  // stroke's start (Hertzmann), alpha included.
  Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor> colors;
  std::vector<int> layer;  // #S index into brush_radii of each stroke's brush
};

// Inputs:
//   reference_rgba  #H by #W row-major straight linear RGBA floats (4 per pixel), row 0 at the
//                   bottom; pixel (i, j) covers [i, i+1] × [j, j+1]. All finite and within
//                   ±1e6. Colours are blurred with alpha weighting, so transparent pixels do
//                   not bleed black.
//   width, height   #W, #H in [1, 32768]
//   mask            optional (may be null): #H by #W finite values, where painting is allowed
//                   (the mesh's coverage): cells whose centre has mask < 0.5 get no strokes,
//                   strokes stop before a point where mask < 0.5, and errors are measured
//                   over pixels with mask >= 0.5 only
//   s               the settings above
// Returns the strokes in painting order: layer by layer from the largest brush, each layer in
//   its shuffled order. Every stroke has 1 … max_length control points, spaced by its radius,
//   all inside [0, #W) × [0, #H) and on pixels with mask >= 0.5; the first is a pixel centre.
// Throws std::invalid_argument for a null reference, sizes out of range, non-finite pixels or
//   mask values, or settings out of range (an empty or not strictly decreasing brush list
//   included), and when the plan would exceed 50M control points.
PainterlyStrokes painterly_strokes(const float* reference_rgba, int width, int height, const float* mask,
                                   const PainterlySettings& s);

// Resamples a stroke's control points as a uniform Catmull–Rom spline through them (the ends
// continued by reflecting their neighbours), for rendering strokes as smooth curves.
// Inputs:
//   controls             #C by 2 control points (finite)
//   samples_per_segment  k >= 1 (at most 10000): points per control segment
// Returns (#C − 1)·k + 1 points that pass through every control point (control i is point
//   i·k); #C points for #C <= 1. Uniform parametrisation suits the evenly spaced points of
//   painterly_strokes; with very uneven spacing the curve may overshoot a little.
// Throws std::invalid_argument for non-finite points or k out of range.
Points2 smooth_stroke(const Points2& controls, int samples_per_segment);

}  // namespace livecanvas

#pragma once
// Weighted Voronoi stippling, Secord 2002: Lloyd relaxation of stipples on a density image
// (density = darkness), each stipple moved to the density-weighted centroid of its Voronoi
// cell restricted to the image rectangle.
//
// The measure. The density is piecewise constant per pixel, and it is integrated along each
// pixel row's centre line y = j + 0.5, exactly in x (partial pixels at the ends of a cell's
// span included exactly). This is Secord's row-by-row integration made exact: every mass,
// centroid and energy below is the exact value for one well-defined measure (up to rounding),
// so Lloyd relaxation provably never increases the energy
//   E = ∫ density · |x − nearest stipple|²
// and the energy vector is a usable convergence signal.
//
// Coordinates are pixels: x right, y up, pixel (i, j) covers [i, i+1] × [j, j+1], row 0 at
// the bottom. Deterministic: the same inputs give the same bits for any thread count (the
// cells are integrated in parallel, each on its own, and summed in a fixed order;
// DeterministicRandom for every random choice).
#include "livecanvas/points.h"

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

namespace livecanvas {

struct StippleSettings {
  // Lloyd iterations to run at most (0 only evaluates the start points).
  int iterations = 30;
  // Seed of the initial sampling and of the tiny deterministic nudges that separate
  // coincident stipples.
  std::uint64_t seed = 1;
  // Stop early once no stipple moved more than this in one iteration (pixels); 0 runs all
  // iterations.
  double stop_when_moved_below = 0.0;
  // Worker threads for the cells (>= 0; 0 = hardware concurrency); the bits do not depend on it.
  int threads = 0;
};

struct StippleResult {
  // #N by 2 final stipples, in the order of the start points (for weighted_voronoi_stipples:
  // the order they were sampled in, bottom row first).
  Points2 points;
  // #N density integral of each final cell, for dot size by tone; sums to the density
  // integral of the whole image.
  Eigen::VectorXd mass;
  // Lloyd energy at the start of each iteration and after the last one: size
  // iterations_run + 1, non-increasing.
  std::vector<double> energy;
  int iterations_run = 0;
};

// The weighted Voronoi diagram of given stipples, one Lloyd iteration's worth of work.
struct StippleCells {
  // #N by 2 the stipples the cells belong to: the input, except that of two stipples closer
  // than 1e-6 px one is first nudged away by about 1e-3 px (for exact duplicates this never
  // raises the energy: the other still covers everything the nudged one did).
  Points2 points;
  // #N by 2 density-weighted centroid of each cell; a cell with zero mass keeps its stipple.
  Points2 centroids;
  // #N density integral of each cell.
  Eigen::VectorXd mass;
  // Lloyd energy of the stipples: Σ over cells of ∫ density · |x − stipple|².
  double energy = 0.0;
};

// Samples count stipples from the density (more where it is darker) and relaxes them.
// Inputs:
//   density  #H by #W row-major darkness, row 0 at the bottom; finite, >= 0, not all zero;
//            #H · #W at most 1 << 28
//   width    #W >= 1
//   height   #H >= 1
//   count    number of stipples, 1 to 10'000'000
//   s        settings
// Throws std::invalid_argument for bad input.
StippleResult weighted_voronoi_stipples(const float* density, int width, int height, int count,
                                        const StippleSettings& s = {});

// Relaxes the given stipples (e.g. a caller's own particles) on the density.
// Inputs:
//   density, width, height  as above
//   start    #N by 2 start positions, finite and within ±1e8 px (a stipple whose cell misses
//            every dark pixel stays put), 1 <= #N <= 10'000'000; coincident ones are separated
//   s        settings (seed drives the separating nudges only)
StippleResult relax_weighted_voronoi(const float* density, int width, int height, const Points2& start,
                                     const StippleSettings& s = {});

// A relaxation the caller steps, e.g. a few iterations per redraw; relax_weighted_voronoi is
// this run to the end. It keeps the triangulation between iterations (moving its vertices and
// flipping edges back to Delaunay): at 1 Mpx and 20k stipples an iteration costs about 2/3 of
// weighted_voronoi_cells, whose triangulation is built anew.
class StippleRelaxation {
 public:
  // Copies the density. Inputs as relax_weighted_voronoi; seed drives the separating nudges.
  // threads as StippleSettings::threads.
  StippleRelaxation(const float* density, int width, int height, const Points2& start,
                    std::uint64_t seed = 1, int threads = 0);
  ~StippleRelaxation();
  StippleRelaxation(StippleRelaxation&&) noexcept;
  StippleRelaxation& operator=(StippleRelaxation&&) noexcept;

  // One Lloyd iteration: every stipple to the centroid of its cell. Returns how far the
  // furthest stipple moved (px).
  double step();
  // The stipples now, their cells' masses, and the energy before every step so far followed
  // by the energy now (one more diagram, reused by the next step).
  StippleResult result();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The cells of the given stipples on the density (inputs as relax_weighted_voronoi).
// seed drives the separating nudges; threads as StippleSettings::threads.
StippleCells weighted_voronoi_cells(const float* density, int width, int height, const Points2& points,
                                    std::uint64_t seed = 1, int threads = 0);

}  // namespace livecanvas

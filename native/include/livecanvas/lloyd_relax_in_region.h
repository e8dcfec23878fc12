#pragma once
// Thesis Algorithm 2 confined to a region (Algorithm 4 step 3): Lloyd relaxation of the
// interior sites, each moved to the true centroid of its Voronoi cell clipped to the region.
//
// Why no explicit clipping: the boundary points are fixed sites, and every boundary segment is
// kept Gabriel (its diametral disk holds no other site). Then every point of the boundary lies
// in the cell of a boundary site, so the cell of an interior site never meets the boundary and
// lies wholly inside the region: its plain Voronoi centroid *is* the clipped centroid. Interior
// sites are kept out of the diametral disks (a move into one is refused), and boundary segments
// encroached by other boundary points are split at their midpoints beforehand.
#include "livecanvas/region.h"
#include <Eigen/Core>
#include <vector>

namespace livecanvas {

struct LloydData {
  // #B by 2 fixed boundary sites and #S by 2 boundary segments (indices into them).
  Loop boundary;
  Eigen::Matrix<int, Eigen::Dynamic, 2, Eigen::RowMajor> segments;
  // Disks that interior sites may not enter: centre #S by 2 and squared radius #S.
  Loop disk_centres;
  Eigen::VectorXd disk_radius2;
  // Uniform grid over the disks for O(1) queries.
  double cell = 1.0;
  Eigen::Vector2d origin{0.0, 0.0};
  int nx = 1, ny = 1;
  std::vector<int> cell_start, cell_disks;
  int unprotected_segments = 0;  // segments still encroached by a boundary site
};

// Builds the fixed boundary: every loop of the oriented region becomes boundary sites and
// segments, with segments split until no boundary site encroaches another segment (at most
// max_splits splits; segments still encroached after that are counted in
// unprotected_segments and the interior sites next to them are not moved).
// Inputs:
//   region      oriented, valid region, already resampled
//   max_splits  bound on midpoint splits (guards against tiny input angles)
void lloyd_precompute(const Region& region, int max_splits, LloydData& data);

// True when p lies strictly inside a diametral disk of a boundary segment.
bool lloyd_point_forbidden(const LloydData& data, double x, double y);

struct LloydReport {
  std::vector<double> energy;  // CVT energy of the interior cells after each iteration
  int iterations = 0;          // iterations run (stops early when no site moved)
  int refused_moves = 0;       // moves refused because they entered a diametral disk
  int unprotected_segments = 0;
};

// Inputs:
//   data        from lloyd_precompute
//   sites       #G by 2 interior sites, inside the region and not forbidden; moved in place
//   iterations  maximum number of Lloyd iterations
LloydReport lloyd_solve(const LloydData& data, int iterations, Loop& sites);

}  // namespace livecanvas

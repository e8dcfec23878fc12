#pragma once
// Thesis Algorithm 4: turns a region into a well-shaped triangle mesh.
//   boundary resampled to the target edge length → area-weighted random interior points
//   (Algorithm 3) → Lloyd relaxation confined to the region → constrained Delaunay
//   triangulation with the boundary edges as constraints → triangles outside the region and
//   inside holes removed.
#include "livecanvas/points.h"
#include "livecanvas/region.h"
#include <cstdint>
#include <vector>

namespace livecanvas {

enum class BoundaryMode {
  Exact,    // every input point stays, long edges are split: the mesh has the region's exact area
  Uniform,  // evenly spaced points between corners (resample_loop_uniform): better triangles
            // for finely sampled outlines, at the cost of a slightly cut curve
};

struct MeshRegionSettings {
  double density = 0.0;             // vertices per unit area (used when vertex_budget is 0)
  std::int64_t vertex_budget = 0;   // total vertices wanted; 0 = use density
  int lloyd_iterations = 30;        // Lloyd iterations (0 = random points as generated)
  std::uint64_t seed = 0;           // random seed; same inputs + seed → same mesh, bit for bit
  double edge_length = 0.0;         // boundary edge length; 0 = derived from the vertex spacing
  bool repair = false;              // drop duplicate points and degenerate loops before checking
  BoundaryMode boundary = BoundaryMode::Exact;
  std::int64_t max_vertices = 2000000;  // larger requests are refused with a clear error
};

struct RegionMesh {
  Points2 vertices;  // #V by 2
  Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor> triangles;    // #F by 3, CCW
  int boundary_vertex_count = 0;  // the first rows of vertices are the boundary points
  double region_area = 0.0;       // area of the input region
  double mesh_area = 0.0;         // sum of triangle areas
  double min_angle_degrees = 0.0; // smallest triangle angle in the mesh
  std::vector<double> lloyd_energy;
  int lloyd_iterations_run = 0;
};

// Inputs:
//   region    loops, each #P by 2, any orientation (even-odd: nested loops are holes)
//   settings  see MeshRegionSettings
// Throws std::invalid_argument with a clear message on bad input (see validate_region) or
// bad settings (density/budget not positive, non-finite, or over max_vertices).
RegionMesh mesh_region(const Region& region, const MeshRegionSettings& settings);

}  // namespace livecanvas

#include "livecanvas/mesh_region.h"

#include "constrained_triangles_inside.h"
#include "livecanvas/lloyd_relax_in_region.h"
#include "livecanvas/oriented_region.h"
#include "livecanvas/random_points_in_region.h"
#include "livecanvas/resample_loop.h"
#include "livecanvas/triangle_quality.h"
#include "livecanvas/validate_region.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace livecanvas {
namespace {

[[noreturn]] void fail(const std::string& message) { throw std::invalid_argument(message); }

std::int64_t wanted_vertices(const MeshRegionSettings& s, double area) {
  if (s.vertex_budget < 0) fail("vertex budget must not be negative");
  if (s.vertex_budget > 0) {
    if (s.vertex_budget < 3) fail("vertex budget must be at least 3");
    if (s.vertex_budget > s.max_vertices) {
      fail("vertex budget " + std::to_string(s.vertex_budget) + " is over the limit of " +
           std::to_string(s.max_vertices) + " vertices");
    }
    return s.vertex_budget;
  }
  if (!std::isfinite(s.density) || !(s.density > 0.0)) {
    fail("density must be a positive number of vertices per unit area (or give a vertex budget)");
  }
  const double n = std::ceil(area * s.density);
  if (!(n <= static_cast<double>(s.max_vertices))) {
    std::ostringstream m;
    m << "density " << s.density << " on area " << area << " would create about " << n
      << " vertices; the limit is " << s.max_vertices;
    fail(m.str());
  }
  return std::max<std::int64_t>(3, static_cast<std::int64_t>(n));
}

// Seeds for rejection rounds, derived so that every round is reproducible.
std::uint64_t round_seed(std::uint64_t seed, int round) {
  return seed ^ (0x9E3779B97F4A7C15ull * static_cast<std::uint64_t>(round + 1));
}

}  // namespace

RegionMesh mesh_region(const Region& input, const MeshRegionSettings& settings) {
  if (settings.lloyd_iterations < 0) fail("Lloyd iterations must not be negative");
  if (settings.edge_length != 0.0 && !(std::isfinite(settings.edge_length) && settings.edge_length > 0.0)) {
    fail("edge length must be positive (or 0 for automatic)");
  }
  const Region checked = settings.repair ? repair_region(input) : input;
  validate_region(checked);
  const Region region = oriented_region(checked);
  double area = 0.0, perimeter = 0.0;
  for (const Loop& loop : region) {
    area += signed_area(loop);
    for (Eigen::Index i = 0; i < loop.rows(); ++i) perimeter += (loop.row((i + 1) % loop.rows()) - loop.row(i)).norm();
  }
  const std::int64_t wanted = wanted_vertices(settings, area);

  // Hexagonal packing: each vertex owns (√3/2)·h² of area.
  // The automatic spacing also keeps the outline to at most max(4 × wanted, 1000) points: a long
  // sliver would otherwise put far more vertices on its boundary than the whole budget asks for.
  const double from_area = std::sqrt(2.0 * area / (std::sqrt(3.0) * static_cast<double>(wanted)));
  const double outline_points = std::max(4.0 * static_cast<double>(wanted), 1000.0);
  const double h = settings.edge_length > 0.0 ? settings.edge_length : std::max(from_area, perimeter / outline_points);
  if (!(perimeter / h <= static_cast<double>(settings.max_vertices))) {
    fail("edge length " + std::to_string(h) + " would put more than " + std::to_string(settings.max_vertices) +
         " vertices on the boundary");
  }
  Region resampled;
  for (const Loop& loop : region)
    resampled.push_back(settings.boundary == BoundaryMode::Exact ? resample_loop(loop, h) : resample_loop_uniform(loop, h));
  if (settings.boundary == BoundaryMode::Uniform) {
    try {
      validate_region(resampled);
    } catch (const std::invalid_argument& e) {
      fail(std::string("uniform boundary resampling at edge length ") + std::to_string(h) +
           " breaks the outline (" + e.what() + "); use the exact boundary or a higher density");
    }
  }

  LloydData lloyd;
  Eigen::Index boundary_points = 0;
  for (const Loop& loop : resampled) boundary_points += loop.rows();
  lloyd_precompute(resampled, static_cast<int>(std::min<Eigen::Index>(4 * boundary_points + 1000, 10000000)), lloyd);
  const Eigen::Index nb = lloyd.boundary.rows();

  // Interior points by Algorithm 3, redrawn where they would fall in a boundary segment's
  // diametral disk (see lloyd_relax_in_region.h for why those are off limits).
  const std::int64_t interior = std::max<std::int64_t>(0, wanted - nb);
  Loop sites(interior, 2);
  std::int64_t placed = 0;
  for (int round = 0; round < 8 && placed < interior; ++round) {
    const Loop draw = random_points_in_region(resampled, interior - placed, round == 0 ? settings.seed : round_seed(settings.seed, round));
    for (Eigen::Index i = 0; i < draw.rows(); ++i) {
      if (!lloyd_point_forbidden(lloyd, draw(i, 0), draw(i, 1))) sites.row(placed++) = draw.row(i);
    }
  }
  sites.conservativeResize(placed, 2);

  const LloydReport report = lloyd_solve(lloyd, settings.lloyd_iterations, sites);

  Points2 points(nb + sites.rows(), 2);
  points.topRows(nb) = lloyd.boundary;
  points.bottomRows(sites.rows()) = sites;
  const Triangles tris = constrained_triangles_inside(points, lloyd.segments);

  // Keep referenced vertices only (a merged duplicate is dropped), boundary first, in order.
  std::vector<int> remap(points.rows(), -1);
  for (Eigen::Index k = 0; k < tris.size(); ++k) remap[tris.data()[k]] = 0;
  RegionMesh mesh;
  int next = 0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    if (remap[i] < 0) continue;
    remap[i] = next++;
    if (i < nb) mesh.boundary_vertex_count = next;
  }
  mesh.vertices.resize(next, 2);
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    if (remap[i] >= 0) mesh.vertices.row(remap[i]) = points.row(i);
  mesh.triangles.resize(tris.rows(), 3);
  for (Eigen::Index k = 0; k < tris.size(); ++k) mesh.triangles.data()[k] = remap[tris.data()[k]];
  mesh.region_area = area;  // of the input; with a uniform boundary the mesh's may differ slightly
  mesh.mesh_area = total_area(mesh.vertices, mesh.triangles);
  mesh.min_angle_degrees = min_angle_degrees(mesh.vertices, mesh.triangles);
  mesh.lloyd_energy = report.energy;
  mesh.lloyd_iterations_run = report.iterations;
  return mesh;
}

}  // namespace livecanvas

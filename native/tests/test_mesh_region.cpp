#include "livecanvas/mesh_region.h"
#include "livecanvas/oriented_region.h"
#include "invalid_argument.h"
#include "shapes.h"

#include <gtest/gtest.h>

using namespace livecanvas;
using namespace livecanvas::test;

namespace {

Eigen::RowVector2d centroid(const RegionMesh& m, Eigen::Index f) {
  return (m.vertices.row(m.triangles(f, 0)) + m.vertices.row(m.triangles(f, 1)) + m.vertices.row(m.triangles(f, 2))) / 3.0;
}

MeshRegionSettings budget(std::int64_t n, int lloyd = 30, std::uint64_t seed = 7) {
  MeshRegionSettings s;
  s.vertex_budget = n;
  s.lloyd_iterations = lloyd;
  s.seed = seed;
  return s;
}

}  // namespace

// The "must show" test: a region with a hole meshes to exactly its area, nothing outside the
// region or inside the hole, and well-shaped triangles after Lloyd.
TEST(MeshRegion, DiscWithHoleHasExactAreaAndGoodAngles) {
  const Loop outer = circle(0, 0, 10, 96);
  const Loop hole = circle(2, 1, 3, 48);
  const RegionMesh m = mesh_region({outer, hole}, budget(3000));
  const double area = polygon_area(10, 96) - polygon_area(3, 48);
  EXPECT_NEAR(m.region_area, area, 1e-9 * area);
  EXPECT_LE(std::abs(m.mesh_area - area) / area, 1e-6);
  for (Eigen::Index f = 0; f < m.triangles.rows(); ++f) {
    const Eigen::RowVector2d c = centroid(m, f);
    EXPECT_LT(c.norm(), 10.0) << "triangle " << f << " outside the region";
    EXPECT_GT((c - Eigen::RowVector2d(2, 1)).norm(), 3.0 * std::cos(M_PI / 48) - 1e-9) << "triangle " << f << " inside the hole";
  }
  EXPECT_NEAR(static_cast<double>(m.vertices.rows()), 3000.0, 30.0);
  std::cout << "disc with hole: " << m.vertices.rows() << " vertices, " << m.triangles.rows()
            << " triangles, min angle " << m.min_angle_degrees << " deg after " << m.lloyd_iterations_run
            << " Lloyd iterations\n";
  EXPECT_GE(m.min_angle_degrees, 20.0);
}

TEST(MeshRegion, LloydImprovesMinimumAngleAndLowersEnergy) {
  const Loop outer = circle(0, 0, 10, 96);
  const RegionMesh raw = mesh_region({outer}, budget(2000, 0));
  const RegionMesh relaxed = mesh_region({outer}, budget(2000, 40));
  std::cout << "min angle: random " << raw.min_angle_degrees << " deg, after Lloyd " << relaxed.min_angle_degrees << " deg\n";
  EXPECT_LT(raw.min_angle_degrees, 5.0);
  EXPECT_GT(relaxed.min_angle_degrees, 20.0);
  ASSERT_GE(relaxed.lloyd_energy.size(), 2u);
  EXPECT_LT(relaxed.lloyd_energy.back(), 0.8 * relaxed.lloyd_energy.front());
}

TEST(MeshRegion, SameSeedSameMeshBitForBit) {
  const Region r = {rectangle(0, 0, 5, 3), circle(2.5, 1.5, 1, 24)};
  const RegionMesh a = mesh_region(r, budget(800, 20, 42));
  const RegionMesh b = mesh_region(r, budget(800, 20, 42));
  const RegionMesh c = mesh_region(r, budget(800, 20, 43));
  ASSERT_EQ(a.vertices.rows(), b.vertices.rows());
  EXPECT_EQ(0, std::memcmp(a.vertices.data(), b.vertices.data(), sizeof(double) * a.vertices.size()));
  ASSERT_EQ(a.triangles.rows(), b.triangles.rows());
  EXPECT_TRUE((a.triangles.array() == b.triangles.array()).all());
  EXPECT_FALSE(a.vertices.rows() == c.vertices.rows() && a.vertices.isApprox(c.vertices));
}

TEST(MeshRegion, DensityGivesVerticesPerUnitArea) {
  MeshRegionSettings s;
  s.density = 10.0;  // 10 vertices per unit area on a 10 x 20 rectangle
  const RegionMesh m = mesh_region({rectangle(0, 0, 10, 20)}, s);
  EXPECT_NEAR(static_cast<double>(m.vertices.rows()), 2000.0, 20.0);
  EXPECT_NEAR(m.mesh_area, 200.0, 200.0 * 1e-9);
}

TEST(MeshRegion, BoundaryKeepsInputCornersAndComesFirst) {
  const RegionMesh m = mesh_region({rectangle(0, 0, 4, 2)}, budget(300));
  ASSERT_GT(m.boundary_vertex_count, 4);
  for (int i = 0; i < m.boundary_vertex_count; ++i) {
    const double x = m.vertices(i, 0), y = m.vertices(i, 1);
    const bool on = std::abs(x) < 1e-12 || std::abs(x - 4) < 1e-12 || std::abs(y) < 1e-12 || std::abs(y - 2) < 1e-12;
    EXPECT_TRUE(on) << "boundary vertex " << i << " is not on the rectangle";
  }
}

TEST(MeshRegion, SeveralOuterLoopsAndNestedIsland) {
  // Two separate squares, one with a hole that holds an island.
  const Region r = {rectangle(0, 0, 10, 10), rectangle(2, 2, 8, 8), rectangle(4, 4, 6, 6), rectangle(20, 0, 22, 2)};
  const RegionMesh m = mesh_region(r, budget(1500));
  EXPECT_NEAR(m.mesh_area, 100 - 36 + 4 + 4, 1e-6);
}

TEST(MeshRegion, ClearErrorsForBadSettings) {
  const Region r = {rectangle(0, 0, 1, 1)};
  MeshRegionSettings s;
  const auto mesh = [&] { mesh_region(r, s); };
  EXPECT_TRUE(refused_with(mesh, {"density must be a positive"}));
  s.vertex_budget = 1000000000;
  EXPECT_TRUE(refused_with(mesh, {"over the limit"}));
  s.vertex_budget = 0;
  s.density = 1e12;
  EXPECT_TRUE(refused_with(mesh, {"the limit is"}));
}

TEST(MeshRegion, ThinSliverStillMeshesExactly) {
  Loop l(4, 2);
  l << 0, 0, 10, 0, 10, 0.05, 0, 0.3;
  const RegionMesh m = mesh_region({l}, budget(400));
  EXPECT_NEAR(m.mesh_area, m.region_area, 1e-9 * m.region_area);
}

TEST(MeshRegion, UniformBoundaryGivesBetterTrianglesOnDenseOutlines) {
  // A finely sampled outline meshed coarsely: keeping every input point leaves thin triangles
  // along the boundary; uniform resampling spaces the boundary like the interior.
  const Region r = {circle(0, 0, 10, 96), circle(3, 2, 3.5, 48)};
  MeshRegionSettings exact = budget(300, 30, 0), uniform = exact;
  uniform.boundary = BoundaryMode::Uniform;
  const RegionMesh a = mesh_region(r, exact), b = mesh_region(r, uniform);
  std::cout << "300-vertex disc with hole: min angle exact boundary " << a.min_angle_degrees
            << " deg, uniform boundary " << b.min_angle_degrees << " deg\n";
  EXPECT_GT(b.min_angle_degrees, a.min_angle_degrees + 5.0);
  EXPECT_GE(b.min_angle_degrees, 20.0);
  EXPECT_NEAR(b.mesh_area, b.region_area, 0.02 * b.region_area);
}

TEST(MeshRegion, UniformBoundaryKeepsCornersExactly) {
  Loop l(6, 2);  // an L shape, with extra collinear points on its long edge
  l << 0, 0, 2, 0, 4, 0, 4, 1, 1, 1, 0, 1;
  Loop el(6, 2);
  el << 0, 0, 4, 0, 4, 1, 1, 1, 1, 3, 0, 3;
  MeshRegionSettings s = budget(400);
  s.boundary = BoundaryMode::Uniform;
  EXPECT_NEAR(mesh_region({l}, s).mesh_area, 4.0, 1e-9);
  EXPECT_NEAR(mesh_region({el}, s).mesh_area, 4.0 + 2.0, 1e-9);
}

// Found by fuzz_regions: a quad reaching 1e12 units down, meshed with a budget of 15, put about
// two million points on its outline (an area-based spacing on a sliver) and ran for minutes.
TEST(MeshRegion, LongSliverKeepsItsOutlineNearTheBudget) {
  Loop l(4, 2);
  l << -12.875, -16.0, -16.0, -15.625, 13.625, -1e12, 15.75, -16.0;
  MeshRegionSettings s = budget(15, 1, 96);
  const RegionMesh m = mesh_region({l}, s);
  // At most 1000 outline points, then at most 4 splits each (and 1000 more) to protect it.
  EXPECT_LE(m.boundary_vertex_count, 6100);
  EXPECT_LE(m.vertices.rows(), 6100);
  EXPECT_NEAR(m.mesh_area, m.region_area, 1e-9 * m.region_area);
}

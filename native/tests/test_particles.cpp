#include "livecanvas/mesh_region.h"
#include "livecanvas/particles.h"
#include "invalid_argument.h"
#include "shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

using namespace livecanvas;
using livecanvas::test::rectangle;
using livecanvas::test::refused_with;

namespace {

RegionMesh square_mesh(int vertices) {
  MeshRegionSettings s;
  s.vertex_budget = vertices;
  s.seed = 3;
  return mesh_region({rectangle(0, 0, 1, 1)}, s);
}

Points2 positions(const Points2& V, const Triangles3& F, const Particles& p) {
  Points2 out;
  map_particles(V, F, p, out);
  return out;
}

double min_neighbour_distance(const Points2& P) {
  double best = 1e300;
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    for (Eigen::Index j = i + 1; j < P.rows(); ++j) best = std::min(best, (P.row(i) - P.row(j)).norm());
  return best;
}

bool same_bits(const Particles& a, const Particles& b) {
  return a.size() == b.size() && a.triangle == b.triangle &&
         std::memcmp(a.barycentric.data(), b.barycentric.data(), sizeof(double) * a.barycentric.size()) == 0 &&
         std::memcmp(a.random.data(), b.random.data(), sizeof(float) * a.random.size()) == 0;
}

}  // namespace

TEST(Particles, UniformFollowsTriangleArea) {
  // Two triangles of areas 1 and 3: three quarters of the particles land in the big one.
  Points2 V(4, 2);
  V << 0, 0, 2, 0, 0, 1, 6, 1;  // (0,1,2): area 1; (1,3,2): area 3
  Triangles3 F(2, 3);
  F << 0, 1, 2, 1, 3, 2;
  const Particles p = uniform_particles(V, F, 100000, 11);
  ASSERT_EQ(p.size(), 100000);
  const double big = (p.triangle.array() == 1).cast<double>().mean();
  EXPECT_NEAR(big, 0.75, 0.01);
  EXPECT_GE(p.barycentric.minCoeff(), 0.0);
  EXPECT_LT((p.barycentric.rowwise().sum().array() - 1.0).abs().maxCoeff(), 1e-12);
  // Within a triangle, eq. 3.1–3.2 is uniform: a quarter of the points lie nearer than half-way
  // (in barycentric "height") to vertex 0, i.e. b0 > 0.5 for 25 %.
  EXPECT_NEAR((p.barycentric.col(0).array() > 0.5).cast<double>().mean(), 0.25, 0.01);
  EXPECT_GE(p.random.minCoeff(), 0.0f);
  EXPECT_LT(p.random.maxCoeff(), 1.0f);
}

TEST(Particles, AMeshOfHugeExtentStillGetsItsParticles) {
  // Found by fuzz_meshes: a mesh 1e153 across made the blue-noise grid's cell index overflow an
  // int before it was clamped (UBSan). Now clamped first; every particle lies on the mesh.
  Points2 V(4, 2);
  V << 0, 0, 1e153, 0, 1e153, 1e153, 0, 1e153;
  Triangles3 F(2, 3);
  F << 0, 1, 2, 0, 2, 3;
  for (const bool blue : {false, true}) {
    const Particles p = blue ? blue_noise_particles(V, F, 50, 3) : uniform_particles(V, F, 50, 3);
    ASSERT_EQ(p.size(), 50);
    EXPECT_TRUE(p.barycentric.allFinite());
  }
}

TEST(Particles, SameSeedSameBitsOtherSeedOtherParticles) {
  const RegionMesh m = square_mesh(500);
  EXPECT_TRUE(same_bits(uniform_particles(m.vertices, m.triangles, 2000, 5), uniform_particles(m.vertices, m.triangles, 2000, 5)));
  EXPECT_FALSE(same_bits(uniform_particles(m.vertices, m.triangles, 2000, 5), uniform_particles(m.vertices, m.triangles, 2000, 6)));
  EXPECT_TRUE(same_bits(blue_noise_particles(m.vertices, m.triangles, 1000, 5), blue_noise_particles(m.vertices, m.triangles, 1000, 5)));
}

TEST(Particles, BlueNoiseKeepsParticlesApartWithTheExactCount) {
  const RegionMesh m = square_mesh(400);
  const Particles blue = blue_noise_particles(m.vertices, m.triangles, 1000, 2);
  const Particles white = uniform_particles(m.vertices, m.triangles, 1000, 2);
  ASSERT_EQ(blue.size(), 1000);
  const double spacing = std::sqrt(1.0 / 1000.0);  // the mean spacing on the unit square
  const double blue_min = min_neighbour_distance(positions(m.vertices, m.triangles, blue));
  const double white_min = min_neighbour_distance(positions(m.vertices, m.triangles, white));
  EXPECT_GT(blue_min, 0.5 * spacing) << "blue noise let two particles come close";
  EXPECT_LT(white_min, 0.1 * spacing);  // the uniform ones do clump: the comparison means something
}

TEST(Particles, ToneSelectionCompensatesForOverlap) {
  // Darkness rising left to right; keep ratio per strip follows ln(1 − c t) / ln(1 − c).
  const RegionMesh m = square_mesh(400);
  const Particles all = uniform_particles(m.vertices, m.triangles, 200000, 9);
  const Points2 xy = positions(m.vertices, m.triangles, all);
  const Eigen::VectorXf darkness = xy.col(0).cast<float>();
  const double c = 0.9;
  const Particles kept = select_by_tone(all, darkness, c);
  const Points2 kxy = positions(m.vertices, m.triangles, kept);
  for (int strip = 0; strip < 10; ++strip) {
    const double lo = strip / 10.0, hi = lo + 0.1;
    const double n_all = ((xy.col(0).array() >= lo) && (xy.col(0).array() < hi)).cast<double>().sum();
    const double n_kept = ((kxy.col(0).array() >= lo) && (kxy.col(0).array() < hi)).cast<double>().sum();
    double expected = 0.0;  // the keep probability averaged over the strip
    for (int s = 0; s < 100; ++s) expected += std::log1p(-c * (lo + (s + 0.5) * 0.001)) / std::log1p(-c) / 100.0;
    EXPECT_NEAR(n_kept / n_all, expected, 0.02) << "strip " << strip;
  }
  EXPECT_THROW(select_by_tone(all, Eigen::VectorXf::Zero(3), c), std::invalid_argument);
  EXPECT_THROW(select_by_tone(all, darkness, 1.0), std::invalid_argument);
}

TEST(Particles, MappingFollowsTheDeformedTriangles) {
  const RegionMesh m = square_mesh(300);
  const Particles p = uniform_particles(m.vertices, m.triangles, 5000, 4);
  Eigen::Matrix2d A;
  A << 1.3, -0.4, 0.2, 0.8;
  const Eigen::RowVector2d shift(3.0, -1.0);
  const Points2 moved = (m.vertices * A.transpose()).rowwise() + shift;
  const Points2 rest_xy = positions(m.vertices, m.triangles, p);
  const Points2 moved_xy = positions(moved, m.triangles, p);
  const Points2 expected = (rest_xy * A.transpose()).rowwise() + shift;
  EXPECT_LT((moved_xy - expected).cwiseAbs().maxCoeff(), 1e-12);
  const auto J = triangle_jacobians(m.vertices, moved, m.triangles);
  EXPECT_LT((J.col(0).array() - 1.3).abs().maxCoeff(), 1e-9);
  EXPECT_LT((J.col(1).array() + 0.4).abs().maxCoeff(), 1e-9);
  EXPECT_LT((J.col(2).array() - 0.2).abs().maxCoeff(), 1e-9);
  EXPECT_LT((J.col(3).array() - 0.8).abs().maxCoeff(), 1e-9);
  Points2 lost = moved;
  lost(5, 1) = std::nan("");
  EXPECT_TRUE(livecanvas::test::refused_with([&] { triangle_jacobians(m.vertices, lost, m.triangles); },
                                             {"triangle jacobians: deformed vertex 5 is not finite"}));
  Particles broken = p;
  broken.triangle(7) = static_cast<int>(m.triangles.rows());
  Points2 out;
  EXPECT_THROW(map_particles(m.vertices, m.triangles, broken, out), std::invalid_argument);
}

TEST(Particles, BlueNoiseOnAMeshWhoseAreaOverflowsIsRefusedNotEndless) {
  // Found by fuzz_meshes: a mesh 1e200 across has an infinite area, so the blue-noise spacing and
  // weights were NaN; NaN is never equal to itself, and the elimination skipped every entry for
  // ever. Now a message; uniform particles still place.
  Points2 V(3, 2);
  V << 0, 0, 1e200, 0, 0, 1e200;
  Triangles3 F(1, 3);
  F << 0, 1, 2;
  EXPECT_TRUE(refused_with([&] { blue_noise_particles(V, F, 20, 1); }, {"too large for its spacing"}));
  EXPECT_EQ(uniform_particles(V, F, 20, 1).size(), 20);
}

TEST(Particles, SubsetMappingEqualsMappingAllThenPicking) {
  const RegionMesh m = square_mesh(300);
  const Particles p = uniform_particles(m.vertices, m.triangles, 3000, 6);
  const Points2 all = positions(m.vertices, m.triangles, p);
  Eigen::VectorXi pick(5);
  pick << 2999, 0, 17, 17, 1500;  // any order, repeats allowed
  Points2 some;
  map_particle_subset(m.vertices, m.triangles, p.triangle, p.barycentric, pick, some);
  ASSERT_EQ(some.rows(), 5);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(some.row(k), all.row(pick(k))) << k;
  Eigen::VectorXi bad(1);
  bad << 3000;
  EXPECT_THROW(map_particle_subset(m.vertices, m.triangles, p.triangle, p.barycentric, bad, some), std::invalid_argument);
}

TEST(Particles, MappingArraysInPlaceEqualsMappingTheParticles) {
  const RegionMesh m = square_mesh(300);
  const Particles p = uniform_particles(m.vertices, m.triangles, 3000, 7);
  const Points2 all = positions(m.vertices, m.triangles, p);
  Points2 in_place;
  map_particle_arrays(m.vertices, m.triangles, p.triangle, p.barycentric, in_place);
  ASSERT_EQ(in_place.rows(), all.rows());
  EXPECT_EQ(in_place, all);
  Eigen::VectorXi bad = p.triangle;
  bad(9) = -1;
  EXPECT_TRUE(refused_with([&] { map_particle_arrays(m.vertices, m.triangles, bad, p.barycentric, in_place); },
                           {"particle 9 names triangle -1"}));
  EXPECT_TRUE(refused_with([&] { map_particle_arrays(m.vertices, m.triangles, p.triangle, p.barycentric.topRows(5), in_place); },
                           {"barycentric rows do not match"}));
  // Rows with a stride (three columns of a wider array) are refused, not read as if packed.
  Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> wide(p.size(), 4);
  wide.leftCols<3>() = p.barycentric;
  const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>> strided = wide.leftCols<3>();
  EXPECT_TRUE(refused_with([&] { map_particle_arrays(m.vertices, m.triangles, p.triangle, strided, in_place); },
                           {"one contiguous array"}));
  Eigen::VectorXi pick(2);
  pick << 0, 1;
  EXPECT_TRUE(refused_with([&] { map_particle_subset(m.vertices, m.triangles, p.triangle, strided, pick, in_place); },
                           {"one contiguous array"}));
  EXPECT_EQ(in_place, all);  // untouched by the refusals
}

TEST(Particles, LocateFindsTheTriangleAndBarycentricsOfPoints) {
  const RegionMesh m = square_mesh(300);
  const Particles p = uniform_particles(m.vertices, m.triangles, 3000, 8);
  Points2 points = positions(m.vertices, m.triangles, p);
  points.conservativeResize(points.rows() + 1, 2);
  points.row(points.rows() - 1) << 2.0, 2.0;  // outside: dropped
  Eigen::VectorXi source;
  const Particles found = locate_particles(m.vertices, m.triangles, points, 1, &source);
  ASSERT_EQ(found.size(), 3000);
  ASSERT_EQ(source.size(), 3000);
  const Points2 back = positions(m.vertices, m.triangles, found);
  for (Eigen::Index k = 0; k < 3000; ++k)
    ASSERT_LT((back.row(k) - points.row(source(k))).norm(), 1e-12) << "particle " << k << " is not at its source point";
  // Same points back (the particles come sorted by triangle: compare as sorted sets).
  auto sorted_rows = [](Points2 P) {
    std::vector<std::pair<double, double>> rows;
    for (Eigen::Index i = 0; i < P.rows(); ++i) rows.emplace_back(P(i, 0), P(i, 1));
    std::sort(rows.begin(), rows.end());
    return rows;
  };
  const auto a = sorted_rows(positions(m.vertices, m.triangles, found)), b = sorted_rows(points.topRows(3000));
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max({worst, std::abs(a[i].first - b[i].first), std::abs(a[i].second - b[i].second)});
  EXPECT_LT(worst, 1e-12);
}

TEST(Particles, LocatedPointsAreTheLocatedParticlesInPointOrderOnAnyThreadCount) {
  const RegionMesh m = square_mesh(300);
  // A grid of 300 × 300 points over and around the square (several runs of points), some outside.
  Points2 points(90000, 2);
  for (int j = 0; j < 300; ++j)
    for (int i = 0; i < 300; ++i) points.row(j * 300 + i) << -0.1 + 1.2 * (i + 0.5) / 300, -0.1 + 1.2 * (j + 0.5) / 300;
  Eigen::VectorXi source;
  const Particles particles = locate_particles(m.vertices, m.triangles, points, 1, &source);
  const LocatedPoints located = locate_points(m.vertices, m.triangles, points, 1);
  ASSERT_EQ(located.point.size(), particles.size());
  ASSERT_LT(located.point.size(), 90000);  // the points outside are left out
  EXPECT_TRUE(std::is_sorted(located.point.data(), located.point.data() + located.point.size()));
  std::vector<Eigen::Index> at(90000, -1);  // where each point's particle went
  for (Eigen::Index k = 0; k < source.size(); ++k) at[source(k)] = k;
  for (Eigen::Index k = 0; k < located.point.size(); ++k) {
    const Eigen::Index p = at[located.point(k)];
    ASSERT_GE(p, 0) << "point " << located.point(k) << " has no particle";
    ASSERT_EQ(located.triangle(k), particles.triangle(p));
    ASSERT_EQ(std::memcmp(&located.barycentric(k, 0), &particles.barycentric(p, 0), 3 * sizeof(double)), 0);
  }
  for (int threads : {2, 7}) {
    const LocatedPoints again = locate_points(m.vertices, m.triangles, points, threads);
    EXPECT_EQ(again.point, located.point) << threads << " threads";
    EXPECT_EQ(again.triangle, located.triangle) << threads << " threads";
    EXPECT_EQ(std::memcmp(again.barycentric.data(), located.barycentric.data(), located.barycentric.size() * sizeof(double)), 0);
  }
  EXPECT_TRUE(refused_with([&] { locate_points(m.vertices, m.triangles, points, -1); }, {"thread count must be >= 0"}));
  points(5, 1) = std::nan("");
  EXPECT_TRUE(refused_with([&] { locate_points(m.vertices, m.triangles, points); }, {"locate points: a point is not finite"}));
  EXPECT_TRUE(refused_with([&] { locate_particles(m.vertices, m.triangles, points, 1); }, {"locate particles: a point is not finite"}));
}

TEST(Particles, BadInputIsRefusedClearly) {
  const RegionMesh m = square_mesh(100);
  EXPECT_THROW(uniform_particles(m.vertices, m.triangles, -1, 1), std::invalid_argument);
  EXPECT_THROW(uniform_particles(m.vertices, m.triangles, 60'000'000, 1), std::invalid_argument);
  Points2 bad = m.vertices;
  bad(0, 0) = std::nan("");
  EXPECT_TRUE(refused_with([&] { uniform_particles(bad, m.triangles, 10, 1); }, {"uniform particles", "vertex 0 is not finite"}));
  Triangles3 wrong = m.triangles;
  wrong(2, 1) = -4;
  EXPECT_TRUE(refused_with([&] { uniform_particles(m.vertices, wrong, 10, 1); }, {"triangle 2 names vertex -4 of"}));
  Points2 flat(3, 2);
  flat << 0, 0, 1, 0, 2, 0;
  Triangles3 one(1, 3);
  one << 0, 1, 2;
  EXPECT_TRUE(refused_with([&] { uniform_particles(flat, one, 10, 1); }, {"no area"}));
}

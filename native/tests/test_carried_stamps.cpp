#include "livecanvas/carried_stamps.h"
#include "livecanvas/mesh_region.h"
#include "livecanvas/particles.h"
#include "invalid_argument.h"
#include "shapes.h"

#include <Eigen/LU>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

using namespace livecanvas;
using livecanvas::test::rectangle;
using livecanvas::test::refused_with;

namespace {

struct Scene {
  RegionMesh mesh;
  Points2 moved;  // the mesh sheared, turned and moved: a frame of a drag
  StampAxes jacobians;
  Particles particles;
  Eigen::VectorXi order;  // a draw order: every other particle, backwards
  Eigen::VectorXi triangle;
  Barycentric barycentric;
  StampAxes rest;
};

Scene make_scene() {
  Scene s;
  MeshRegionSettings settings;
  settings.vertex_budget = 300;
  settings.seed = 3;
  s.mesh = mesh_region({rectangle(0, 0, 2, 1)}, settings);
  s.moved = s.mesh.vertices;
  for (Eigen::Index i = 0; i < s.moved.rows(); ++i) {
    const double x = s.mesh.vertices(i, 0), y = s.mesh.vertices(i, 1);
    s.moved.row(i) << 300.0 + 120.0 * x - 40.0 * y + 9.0 * x * y, 200.0 + 30.0 * x + 110.0 * y - 7.0 * x * x;
  }
  s.jacobians = triangle_jacobians(s.mesh.vertices, s.moved, s.mesh.triangles);
  s.particles = uniform_particles(s.mesh.vertices, s.mesh.triangles, 4000, 5);
  const Eigen::Index k = s.particles.size() / 2;
  s.order.resize(k);
  s.triangle.resize(k);
  s.barycentric.resize(k, 3);
  s.rest.resize(k, 4);
  for (Eigen::Index i = 0; i < k; ++i) {
    const int j = static_cast<int>(s.particles.size() - 1 - 2 * i);
    s.order(i) = j;
    s.triangle(i) = s.particles.triangle(j);
    s.barycentric.row(i) = s.particles.barycentric.row(j);
    const double angle = 0.37 * static_cast<double>(i), length = 9.0 + static_cast<double>(i % 7), width = 0.5 * length;
    s.rest.row(i) << std::cos(angle) * length, std::sin(angle) * length, std::cos(angle) * width, std::sin(angle) * width;
  }
  return s;
}

}  // namespace

TEST(CarriedStamps, CentresAreTheParticlesMappedAndAxesTheRestRectanglesCarried) {
  const Scene s = make_scene();
  Points2 centers;
  StampAxes axes;
  carried_stamps(s.moved, s.mesh.triangles, s.jacobians, s.triangle, s.barycentric, s.rest, centers, axes);
  ASSERT_EQ(centers.rows(), s.order.size());
  ASSERT_EQ(axes.rows(), s.order.size());
  // The same numbers, to the bit, as mapping the particles in that order.
  Points2 mapped;
  map_particle_subset(s.moved, s.mesh.triangles, s.particles.triangle, s.particles.barycentric, s.order, mapped);
  EXPECT_EQ(std::memcmp(centers.data(), mapped.data(), sizeof(double) * mapped.size()), 0);
  // u = J·(c, s)·length, v = J·(−s, c)·width, each a sum of two rounded products.
  for (Eigen::Index i = 0; i < axes.rows(); ++i) {
    const auto m = s.jacobians.row(s.triangle(i));
    const double cl = s.rest(i, 0), sl = s.rest(i, 1), cw = s.rest(i, 2), sw = s.rest(i, 3);
    const volatile double p[8] = {m(0) * cl, m(1) * sl, m(2) * cl, m(3) * sl, m(1) * cw, m(0) * sw, m(3) * cw, m(2) * sw};
    ASSERT_EQ(axes(i, 0), p[0] + p[1]) << i;
    ASSERT_EQ(axes(i, 1), p[2] + p[3]) << i;
    ASSERT_EQ(axes(i, 2), p[4] - p[5]) << i;
    ASSERT_EQ(axes(i, 3), p[6] - p[7]) << i;
  }
  // What the axes mean: the mesh is affine on each triangle, so u is where the triangle's map
  // takes the rest point one rectangle length along the stroke, less the centre (v likewise).
  for (Eigen::Index i = 0; i < axes.rows(); i += 97) {
    const auto f = s.mesh.triangles.row(s.triangle(i));
    const Eigen::RowVector2d a = s.mesh.vertices.row(f(0)), b = s.mesh.vertices.row(f(1)), c = s.mesh.vertices.row(f(2));
    const Eigen::RowVector2d A = s.moved.row(f(0)), B = s.moved.row(f(1)), C = s.moved.row(f(2));
    const Eigen::RowVector2d centre = s.barycentric(i, 0) * a + s.barycentric(i, 1) * b + s.barycentric(i, 2) * c;
    auto image = [&](const Eigen::RowVector2d& q) {  // the affine map of the triangle at q
      Eigen::Matrix2d E;
      E << b(0) - a(0), c(0) - a(0), b(1) - a(1), c(1) - a(1);
      const Eigen::Vector2d w = E.inverse() * (q - a).transpose();
      return Eigen::RowVector2d(A + w(0) * (B - A) + w(1) * (C - A));
    };
    const Eigen::RowVector2d along(s.rest(i, 0), s.rest(i, 1)), across(-s.rest(i, 3), s.rest(i, 2));
    const Eigen::RowVector2d u = image(centre + along) - image(centre), v = image(centre + across) - image(centre);
    EXPECT_LT((axes.row(i).head<2>() - u).norm(), 1e-9 * u.norm()) << i;
    EXPECT_LT((axes.row(i).tail<2>() - v).norm(), 1e-9 * v.norm()) << i;
  }
}

TEST(CarriedStamps, NoStampsGiveEmptyOutputs) {
  const Scene s = make_scene();
  Points2 centers(3, 2);
  StampAxes axes(3, 4);
  carried_stamps(s.moved, s.mesh.triangles, s.jacobians, Eigen::VectorXi(0), Barycentric(0, 3), StampAxes(0, 4), centers, axes);
  EXPECT_EQ(centers.rows(), 0);
  EXPECT_EQ(axes.rows(), 0);
}

TEST(CarriedStamps, BadInputIsRefusedClearlyAndLeavesTheOutputs) {
  const Scene s = make_scene();
  Points2 centers(1, 2);
  centers << 7.0, 8.0;
  StampAxes axes(1, 4);
  axes << 1.0, 2.0, 3.0, 4.0;
  auto call = [&](const Points2& V, const Triangles3& F, const StampAxes& J, const Eigen::VectorXi& t, const Barycentric& b,
                  const StampAxes& r) { return [&, V, F, J, t, b, r] { carried_stamps(V, F, J, t, b, r, centers, axes); }; };
  const Triangles3& F = s.mesh.triangles;
  EXPECT_TRUE(refused_with(call(s.moved, F, s.jacobians, s.triangle, s.barycentric.topRows(3), s.rest),
                           {"carried stamps", "barycentric rows"}));
  EXPECT_TRUE(refused_with(call(s.moved, F, s.jacobians, s.triangle, s.barycentric, s.rest.topRows(3)), {"rest rectangles"}));
  EXPECT_TRUE(refused_with(call(s.moved, F, s.jacobians.topRows(2), s.triangle, s.barycentric, s.rest),
                           {"2 triangle maps for"}));
  Points2 nan_vertex = s.moved;
  nan_vertex(4, 1) = std::nan("");
  EXPECT_TRUE(refused_with(call(nan_vertex, F, s.jacobians, s.triangle, s.barycentric, s.rest), {"not finite"}));
  Triangles3 bad_face = F;
  bad_face(2, 1) = static_cast<int>(s.moved.rows());
  EXPECT_TRUE(refused_with(call(s.moved, bad_face, s.jacobians, s.triangle, s.barycentric, s.rest), {"names vertex"}));
  Eigen::VectorXi bad_triangle = s.triangle;
  bad_triangle(5) = -1;
  EXPECT_TRUE(refused_with(call(s.moved, F, s.jacobians, bad_triangle, s.barycentric, s.rest),
                           {"stamp 5 names triangle -1"}));
  EXPECT_EQ(centers(0, 0), 7.0);
  EXPECT_EQ(axes(0, 3), 4.0);
}

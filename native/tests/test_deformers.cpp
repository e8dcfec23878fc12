#include "livecanvas/deformer.h"
#include "livecanvas/mesh_region.h"
#include "invalid_argument.h"
#include "shapes.h"

#include <gtest/gtest.h>
#include <random>

using namespace livecanvas;
using namespace livecanvas::test;

namespace {

struct Bar {
  Points2 V;
  Triangles3 F;
  HandleSets handles;  // 0: left end, 1: right end, 2: a middle patch
};

Bar bar(double length = 10.0, int vertices = 600) {
  MeshRegionSettings s;
  s.vertex_budget = vertices;
  s.seed = 3;
  const RegionMesh m = mesh_region({rectangle(0, 0, length, 1)}, s);
  Bar b{m.vertices, m.triangles, HandleSets(3)};
  for (Eigen::Index i = 0; i < b.V.rows(); ++i) {
    if (b.V(i, 0) < 0.6) b.handles[0].push_back(static_cast<int>(i));
    else if (b.V(i, 0) > length - 0.6) b.handles[1].push_back(static_cast<int>(i));
    else if (std::abs(b.V(i, 0) - length / 2) < 0.3) b.handles[2].push_back(static_cast<int>(i));
  }
  return b;
}

Eigen::Matrix<double, 2, 3> rigid(double angle, double tx, double ty, double scale = 1.0) {
  Eigen::Matrix<double, 2, 3> T;
  T << scale * std::cos(angle), -scale * std::sin(angle), tx, scale * std::sin(angle), scale * std::cos(angle), ty;
  return T;
}

HandleTransforms same_for_all(const Eigen::Matrix<double, 2, 3>& T, int handles) {
  HandleTransforms out(2 * handles, 3);
  for (int h = 0; h < handles; ++h) out.middleRows<2>(2 * h) = T;
  return out;
}

Points2 apply(const Eigen::Matrix<double, 2, 3>& T, const Points2& V) {
  return (V * T.leftCols<2>().transpose()).rowwise() + T.col(2).transpose();
}

// Mean relative change of edge lengths: 0 for a rigid motion.
double edge_distortion(const Points2& rest, const Points2& U, const Triangles3& F) {
  double sum = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int i = F(f, k), j = F(f, (k + 1) % 3);
      const double r = (rest.row(i) - rest.row(j)).norm();
      sum += std::abs((U.row(i) - U.row(j)).norm() - r) / r;
    }
  return sum / (3.0 * F.rows());
}

Points2 solve(DeformerKind kind, const Bar& b, const HandleTransforms& T, const DeformerSettings& s = {}) {
  DeformerData d;
  deformer_precompute(kind, b.V, b.F, b.handles, s, d);
  Points2 U;
  deformer_solve_transforms(d, T, U);
  return U;
}

}  // namespace

TEST(Deformers, RigidMotionOfAllHandlesIsReproducedExactly) {
  const Bar b = bar();
  const Eigen::Matrix<double, 2, 3> T = rigid(0.7, 3.0, -2.0);
  const Points2 expected = apply(T, b.V);
  for (DeformerKind kind : {DeformerKind::Arap, DeformerKind::Tps, DeformerKind::Feature}) {
    const Points2 U = solve(kind, b, same_for_all(T, 3));
    EXPECT_LT((U - expected).cwiseAbs().maxCoeff(), 1e-9) << "deformer " << static_cast<int>(kind) << " off by "
                                                          << (U - expected).cwiseAbs().maxCoeff();
  }
}

TEST(Deformers, EveryVertexInAHandleIsJustTheHandlesMaps) {
  // Found by fuzz_meshes: with no free vertex left, ARAP's affine-response precompute made
  // blocks of an empty matrix (a null pointer offset, UBSan). Each vertex follows its handle.
  Points2 V(3, 2);
  V << 0, 0, 1, 0, 0, 1;
  Triangles3 F(1, 3);
  F << 0, 1, 2;
  const HandleSets handles = {{0, 1}, {2}};
  HandleTransforms T(4, 3);
  T << 1, 0, 2, 0, 1, 3, 1, 0, -1, 0, 1, 0.5;
  for (const bool fold_free : {false, true}) {
    DeformerSettings s;
    s.arap.fold_free = fold_free;
    DeformerData d;
    deformer_precompute(DeformerKind::Arap, V, F, handles, s, d);
    Points2 U;
    deformer_solve_transforms(d, T, U);
    Points2 expected(3, 2);
    expected << 2, 3, 3, 3, -1, 1.5;
    EXPECT_LT((U - expected).cwiseAbs().maxCoeff(), 1e-12) << U;
  }
}

TEST(Deformers, SingleHandleMovesTheMeshWithItsOwnMap) {
  Bar b = bar();
  b.handles = {b.handles[2]};
  const Eigen::Matrix<double, 2, 3> T = rigid(1.2, -1.0, 4.0, 1.5);  // rotation and scale
  for (DeformerKind kind : {DeformerKind::Arap, DeformerKind::Tps, DeformerKind::Feature}) {
    const Points2 U = solve(kind, b, T);
    EXPECT_LT((U - apply(T, b.V)).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Deformers, TpsSolvesFromTheHandlesMapsWithoutTheTargetMap) {
  // The bar's three handles hold many vertices each: a frame from maps is the #V by 9
  // response, and no #V by #C map is made for it (the bind's largest cost before).
  const Bar b = bar();
  DeformerData d;
  deformer_precompute(DeformerKind::Tps, b.V, b.F, b.handles, {}, d);
  ASSERT_GT(d.layout.constrained.size(), 9u);
  EXPECT_EQ(d.tps.affine_response.rows(), b.V.rows());
  EXPECT_EQ(d.tps.affine_response.cols(), 9);
  Points2 U;
  deformer_solve_transforms(d, same_for_all(rigid(0.3, 1.0, 2.0), 3), U);
  EXPECT_EQ(d.tps.target_map->matrix.size(), 0);
  // Handles of one vertex each: the response would be wider than the map, which is used.
  Bar single = b;
  // One vertex of each handle, the highest of handle 2 and the lowest of handle 0: not on one line.
  const auto extreme = [&](int h, double sign) {
    int best = b.handles[h][0];
    for (int v : b.handles[h])
      if (sign * b.V(v, 1) > sign * b.V(best, 1)) best = v;
    return best;
  };
  const int fourth = extreme(0, -1.0);
  single.handles = {{b.handles[0][0] == fourth ? b.handles[0][1] : b.handles[0][0]}, {b.handles[1][0]}, {extreme(2, 1.0)}, {fourth}};
  DeformerData s;
  deformer_precompute(DeformerKind::Tps, single.V, single.F, single.handles, {}, s);
  EXPECT_EQ(s.tps.affine_response.size(), 0);
  HandleTransforms T = same_for_all(rigid(0.3, 1.0, 2.0), 4);
  T(7, 2) += 0.5;  // the fourth handle moved on its own
  deformer_solve_transforms(s, T, U);
  EXPECT_EQ(s.tps.target_map->matrix.cols(), 4);
  // TPS passes through its controls: the lone vertex lands where its own map sends it.
  const Points2 lone = b.V.row(fourth);
  const Points2 expected = apply(rigid(0.3, 1.0, 2.0), lone).rowwise() + Eigen::RowVector2d(0.0, 0.5);
  EXPECT_LT((U.row(fourth) - expected.row(0)).norm(), 1e-8);
}

TEST(Deformers, TpsInterpolatesControlsAndReproducesAffineMaps) {
  const Bar b = bar();
  DeformerData d;
  deformer_precompute(DeformerKind::Tps, b.V, b.F, b.handles, {}, d);
  // Arbitrary targets: the control points land exactly on them.
  Points2 targets(d.layout.constrained.size(), 2);
  for (Eigen::Index k = 0; k < targets.rows(); ++k)
    targets.row(k) = b.V.row(d.layout.constrained[k]) + Eigen::RowVector2d(std::sin(3.0 * k), std::cos(5.0 * k));
  Points2 U;
  deformer_solve(d, targets, U);
  for (Eigen::Index k = 0; k < targets.rows(); ++k) EXPECT_LT((U.row(d.layout.constrained[k]) - targets.row(k)).norm(), 1e-8);
  // An affine (shearing, non-uniformly scaling) map of the controls is reproduced everywhere.
  Eigen::Matrix<double, 2, 3> A;
  A << 1.3, 0.4, 2.0, -0.2, 0.7, 1.0;
  deformer_solve(d, apply(A, Points2(targets.rows(), 2) = [&] {
                   Points2 r(targets.rows(), 2);
                   for (Eigen::Index k = 0; k < r.rows(); ++k) r.row(k) = b.V.row(d.layout.constrained[k]);
                   return r;
                 }()),
                 U);
  EXPECT_LT((U - apply(A, b.V)).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Deformers, SingleFeatureLineGivesASimilarityTransform) {
  Bar b = bar();
  b.handles = {b.handles[0], b.handles[1]};
  HandleTransforms T(4, 3);
  T.topRows<2>() = rigid(0.0, 0.0, 0.0);
  T.bottomRows<2>() = rigid(0.0, -2.0, 3.0);  // the right end moves: the line rotates and shrinks
  DeformerSettings settings;
  settings.feature.uniform_scale = true;
  DeformerData d;
  deformer_precompute(DeformerKind::Feature, b.V, b.F, b.handles, settings, d);
  Points2 U;
  deformer_solve_transforms(d, T, U);
  // The similarity that maps the rest line onto the moved line.
  const Eigen::RowVector2d ps = d.feature.lines.block<1, 2>(0, 0), qs = d.feature.lines.block<1, 2>(0, 2);
  const Eigen::RowVector2d pd = ps, qd = qs + Eigen::RowVector2d(-2.0, 3.0);
  Points2 line_rest(2, 2), line_target(2, 2);
  line_rest << ps, qs;
  line_target << pd, qd;
  const Eigen::Matrix<double, 2, 3> S = fit_affine(line_rest, line_target);
  EXPECT_NEAR(S(0, 0), S(1, 1), 1e-12);
  EXPECT_NEAR(S(0, 1), -S(1, 0), 1e-12);
  EXPECT_LT((U - apply(S, b.V)).cwiseAbs().maxCoeff(), 1e-9);

  // As in the thesis (eq. 3.6), a line that keeps its length maps the mesh rigidly ...
  const double angle = 0.4;
  Eigen::Matrix<double, 2, 3> R = rigid(angle, 0.0, 0.0);
  R.col(2) = ps.transpose() - R.leftCols<2>() * ps.transpose();  // rotate about ps
  T.topRows<2>() = R;
  T.bottomRows<2>() = R;
  deformer_precompute(DeformerKind::Feature, b.V, b.F, b.handles, {}, d);
  deformer_solve_transforms(d, T, U);
  EXPECT_LT((U - apply(R, b.V)).cwiseAbs().maxCoeff(), 1e-9);
  // ... and a stretched one keeps distances from the line (the thesis's Beier–Neely).
  T.topRows<2>() = rigid(0.0, 0.0, 0.0);
  T.bottomRows<2>() = rigid(0.0, 5.0, 0.0);  // stretch along the bar
  deformer_solve_transforms(d, T, U);
  const Eigen::RowVector2d q2 = qs + Eigen::RowVector2d(5.0, 0.0);
  auto signed_distance = [](const Eigen::RowVector2d& x, const Eigen::RowVector2d& p, const Eigen::RowVector2d& q) {
    const Eigen::RowVector2d e = (q - p).normalized();
    return (x - p)(0) * -e(1) + (x - p)(1) * e(0);
  };
  for (Eigen::Index i = 0; i < b.V.rows(); ++i)
    EXPECT_NEAR(signed_distance(U.row(i), ps, q2), signed_distance(b.V.row(i), ps, qs), 1e-9);
}

TEST(Deformers, ArapKeepsShapesBetterThanTpsOnABentBar) {
  const Bar b = bar();
  HandleTransforms T(6, 3);
  T.middleRows<2>(0) = rigid(0.0, 0.0, 0.0);
  // Bend: the right end swings up by 90° about the bar's middle, the middle patch stays.
  const Eigen::Vector2d pivot(5.0, 0.5);
  Eigen::Matrix<double, 2, 3> R = rigid(M_PI / 2, 0.0, 0.0);
  R.col(2) = pivot - R.leftCols<2>() * pivot;
  T.middleRows<2>(2) = R;
  T.middleRows<2>(4) = rigid(0.0, 0.0, 0.0);
  const Points2 arap = solve(DeformerKind::Arap, b, T), tps = solve(DeformerKind::Tps, b, T);
  const double da = edge_distortion(b.V, arap, b.F), dt = edge_distortion(b.V, tps, b.F);
  std::cout << "bent bar, mean edge-length distortion: ARAP " << da << ", TPS " << dt << "\n";
  EXPECT_LT(da, 0.5 * dt);
}

TEST(Deformers, ArapScaleAdjustmentUndoesStepOneScaling) {
  // Pulling the two ends apart: step 1 (rotation + uniform scale) inflates the middle, step 2
  // brings the triangles back towards rest size.
  const Bar b = bar();
  HandleTransforms T(6, 3);
  T.middleRows<2>(0) = rigid(0.0, -1.0, 0.0);
  T.middleRows<2>(2) = rigid(0.0, 1.0, 0.0);
  T.middleRows<2>(4) = rigid(0.0, 0.0, 0.0);
  DeformerData d;
  deformer_precompute(DeformerKind::Arap, b.V, b.F, b.handles, {}, d);
  const Points2 targets = handle_targets(b.V, d.layout, T);
  Points2 step1, full;
  arap_solve_scale_free(d.arap, targets, step1);
  arap_solve(d.arap, targets, full);
  EXPECT_LT(edge_distortion(b.V, full, b.F), edge_distortion(b.V, step1, b.F));
}

TEST(Deformers, ClearErrorsForBadHandles) {
  const Bar b = bar();
  DeformerData d;
  auto precompute = [&](DeformerKind kind, const HandleSets& h) {
    return [&, kind, h] { deformer_precompute(kind, b.V, b.F, h, {}, d); };
  };
  EXPECT_TRUE(refused_with(precompute(DeformerKind::Arap, {b.handles[0], {}}), {"handle 1 has no vertices"}));
  EXPECT_TRUE(refused_with(precompute(DeformerKind::Arap, {b.handles[0], {b.handles[0][0]}}), {"is in two handles (0 and 1)"}));
  EXPECT_TRUE(refused_with(precompute(DeformerKind::Arap, {{0}, {0 + 100000}}), {"but the mesh has"}));
  EXPECT_TRUE(refused_with(precompute(DeformerKind::Tps, {{b.handles[0][0]}, {b.handles[1][0]}}), {"TPS needs at least 3"}));
  // Two points fix ARAP.
  EXPECT_NO_THROW(deformer_precompute(DeformerKind::Arap, b.V, b.F, {{b.handles[0][0]}, {b.handles[1][0]}}, {}, d));
  // Coincident handles.
  Bar twin = b;
  twin.V.row(1) = twin.V.row(0);
  EXPECT_TRUE(refused_with([&] { deformer_precompute(DeformerKind::Arap, twin.V, twin.F, {{0}, {1}}, {}, d); },
                           {"same point"}));
}

TEST(Deformers, ArapRefusesAPieceWithoutHandles) {
  // Two disjoint squares, handles only on the first.
  MeshRegionSettings s;
  s.vertex_budget = 200;
  const RegionMesh m = mesh_region({rectangle(0, 0, 1, 1), rectangle(3, 0, 4, 1)}, s);
  HandleSets h(2);
  for (Eigen::Index i = 0; i < m.vertices.rows(); ++i) {
    if (m.vertices(i, 0) < 0.2) h[0].push_back(static_cast<int>(i));
    if (m.vertices(i, 0) > 0.8 && m.vertices(i, 0) < 1.5) h[1].push_back(static_cast<int>(i));
  }
  DeformerData d;
  EXPECT_TRUE(refused_with([&] { deformer_precompute(DeformerKind::Arap, m.vertices, m.triangles, h, {}, d); },
                           {"not held by any handle"}));
}

TEST(Deformers, ArapSkipsZeroAreaTriangles) {
  Bar b = bar(10.0, 300);
  Triangles3 F(b.F.rows() + 1, 3);
  F.topRows(b.F.rows()) = b.F;
  F.row(b.F.rows()) << b.F(0, 0), b.F(0, 0), b.F(0, 1);  // degenerate
  DeformerData d;
  deformer_precompute(DeformerKind::Arap, b.V, F, b.handles, {}, d);
  EXPECT_EQ(d.arap.skipped_degenerate, 1);
  Points2 U;
  deformer_solve_transforms(d, same_for_all(rigid(0.3, 1, 1), 3), U);
  EXPECT_TRUE(U.allFinite());
}

namespace {

// The thesis's energies, written out directly: E1 (eq. 3.11 over every triangle corner) and
// E2 (eq. 3.22 against the fitted, rescaled step-1 triangles).
double energy1(const Points2& V, const Triangles3& F, const Points2& U) {
  double total = 0.0;
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int i0 = F(t, k), i1 = F(t, (k + 1) % 3), i2 = F(t, (k + 2) % 3);
      const Eigen::Vector2d es = V.row(i1) - V.row(i0), ds = V.row(i2) - V.row(i0), ps(-es(1), es(0));
      const double x = ds.dot(es) / es.squaredNorm(), y = ds.dot(ps) / es.squaredNorm();
      const Eigen::Vector2d e = U.row(i1) - U.row(i0), p(-e(1), e(0));
      total += (Eigen::Vector2d(U.row(i2) - U.row(i0)) - x * e - y * p).squaredNorm();
    }
  return total;
}

// Eq. 3.21 solved as written: the least-squares fit through the 6 by 4 matrix M.
Eigen::Vector4d fit_by_normal_equations(double x, double y, const Eigen::Matrix<double, 6, 1>& v) {
  Eigen::Matrix<double, 6, 4> M;
  M << 1, 0, 0, 0,
       0, 1, 0, 0,
       0, 0, 1, 0,
       0, 0, 0, 1,
       1 - x, y, x, -y,
       -y, 1 - x, y, x;
  return (M.transpose() * M).inverse() * M.transpose() * v;
}

double energy2(const ArapData& d, const Points2& mid, const Points2& U) {
  double e = 0.0;
  for (Eigen::Index t = 0; t < d.triangles.rows(); ++t) {
    Eigen::Matrix<double, 6, 1> v;
    for (int k = 0; k < 3; ++k) v.segment<2>(2 * k) = mid.row(d.triangles(t, k)).transpose();
    const Eigen::Vector4d w = fit_by_normal_equations(d.rel(t, 0), d.rel(t, 1), v);
    Eigen::Vector2d p[3];
    p[0] = w.head<2>();
    p[1] = w.tail<2>();
    const Eigen::Vector2d ed = p[1] - p[0];
    p[2] = p[0] + d.rel(t, 0) * ed + d.rel(t, 1) * Eigen::Vector2d(-ed(1), ed(0));
    const double s = d.rest_length(t) / ed.norm();
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d a = U.row(d.triangles(t, k)), b = U.row(d.triangles(t, (k + 1) % 3));
      e += ((a - b) - s * (p[k] - p[(k + 1) % 3])).squaredNorm();
    }
  }
  return e;
}

}  // namespace

TEST(Deformers, ArapStepsMinimiseTheThesisEnergies) {
  // A disc squashed between two rigid caps; any small move of the free vertices must raise
  // each step's energy.
  MeshRegionSettings s;
  s.density = 120;
  s.seed = 1;
  const RegionMesh m = mesh_region({circle(0, 0, 1, 48)}, s);
  std::vector<int> caps;
  for (Eigen::Index i = 0; i < m.vertices.rows(); ++i)
    if (std::abs(m.vertices(i, 1)) > 0.8) caps.push_back(static_cast<int>(i));
  ArapData d;
  arap_precompute(m.vertices, m.triangles, caps, d);
  Points2 targets(caps.size(), 2);
  for (std::size_t k = 0; k < caps.size(); ++k) {
    targets.row(k) = m.vertices.row(caps[k]);
    if (targets(k, 1) > 0) targets(k, 1) -= 0.4;
  }
  Points2 mid, U;
  arap_solve_scale_free(d, targets, mid);
  arap_solve(d, targets, U);
  const double e1 = energy1(m.vertices, m.triangles, mid), e2 = energy2(d, mid, U);
  std::mt19937 random(5);
  std::normal_distribution<double> noise(0.0, 1e-3);
  for (int trial = 0; trial < 10; ++trial) {
    Points2 a = mid, b = U;
    for (Eigen::Index i = 0; i < a.rows(); ++i)
      if (d.free_of[i] >= 0) {
        a.row(i) += Eigen::RowVector2d(noise(random), noise(random));
        b.row(i) += Eigen::RowVector2d(noise(random), noise(random));
      }
    EXPECT_GT(energy1(m.vertices, m.triangles, a), e1);
    EXPECT_GT(energy2(d, mid, b), e2);
  }
}

TEST(Deformers, ArapClosedFormFitMatchesTheNormalEquations) {
  // F⁻¹ = I − (aaᵀ + bbᵀ)/(1 + |a|²) must give eq. 3.21's least-squares fit for any triangle.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double x = u(rng), y = u(rng);
    Eigen::Matrix<double, 6, 1> v;
    for (int k = 0; k < 6; ++k) v(k) = u(rng);
    const double shrink = 1.0 / (1.0 + (1 - x) * (1 - x) + x * x + 2 * y * y);
    const Eigen::Vector4d closed = arap_fit_triangle(x, y, shrink, v), direct = fit_by_normal_equations(x, y, v);
    EXPECT_LT((closed - direct).norm(), 1e-12 * (1.0 + direct.norm())) << "x=" << x << " y=" << y;
  }
}

TEST(Deformers, ArapFromHandleMapsMatchesTheFactorSolve) {
  // Step 1 from precomputed responses to the handles' maps (what the add-on runs each frame)
  // must agree with solving step 1 through G' for the same targets, for maps that are not
  // rigid, nor the same for every handle.
  const Bar b = bar();
  DeformerData d;
  deformer_precompute(DeformerKind::Arap, b.V, b.F, b.handles, {}, d);
  ASSERT_FALSE(d.arap.group_first.empty()) << "three handles on 600 vertices should use the responses";
  ASSERT_EQ(d.arap.step1_response.cols(), 9);
  std::mt19937 random(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    HandleTransforms T(6, 3);
    for (int h = 0; h < 3; ++h) {
      T.middleRows<2>(2 * h) = rigid(u(random), 5 * u(random), 5 * u(random), 1.0 + 0.5 * u(random));
      T(2 * h, 1) += 0.3 * u(random);  // a shear
    }
    const Points2 targets = handle_targets(b.V, d.layout, T);
    Points2 via_maps, via_factor, mid_factor;
    deformer_solve_transforms(d, T, via_maps);
    arap_solve(d.arap, targets, via_factor);
    EXPECT_LT((via_maps - via_factor).cwiseAbs().maxCoeff(), 1e-10) << "trial " << trial;
  }
  // Wrong number of maps: a clear error.
  Points2 U;
  HandleTransforms two(4, 3);
  two << 1, 0, 0, 0, 1, 0, 1, 0, 0, 0, 1, 0;
  EXPECT_THROW(arap_solve_affine(d.arap, two, handle_targets(b.V, d.layout, same_for_all(rigid(0, 0, 0), 3)), U),
               std::invalid_argument);
}

TEST(Deformers, ArapKeepsTheFactorSolveWhenResponsesWouldReadMore) {
  // One handle per vertex group of a few vertices, many groups: the responses would be larger
  // than the factor, so step 1 stays with the factor, and the solve is the same.
  const Bar b = bar(10.0, 300);
  HandleSets many;
  for (int i = 0; i < 60; ++i) many.push_back({i});
  DeformerData d;
  deformer_precompute(DeformerKind::Arap, b.V, b.F, many, {}, d);
  EXPECT_TRUE(d.arap.group_first.empty());
  HandleTransforms T = same_for_all(rigid(0.3, 1.0, -2.0), 60);
  Points2 U;
  deformer_solve_transforms(d, T, U);
  EXPECT_LT((U - apply(rigid(0.3, 1.0, -2.0), b.V)).cwiseAbs().maxCoeff(), 1e-9);
}

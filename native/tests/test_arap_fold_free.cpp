// ArapSettings::fold_free on the poses of issue 14 §3: a blob held by three rigid patches,
// one lifted and turned like a bent joint, one pushed towards it.
#include "livecanvas/arap.h"
#include "livecanvas/deformer.h"
#include "livecanvas/inverted_triangles.h"
#include "livecanvas/mesh_region.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace livecanvas;

namespace {

// A wobbly ellipse (the quickstart's hand-drawn outline, closed), about 300 vertices and 525
// triangles, with three round patches of handle vertices.
struct Blob {
  Points2 V;
  Triangles3 F;
  HandleSets handles;
  Eigen::Vector2d centre[3];
};

Blob blob(const Eigen::Vector2d (&centres)[3], double radius) {
  Loop loop(64, 2);
  for (int i = 0; i < 64; ++i) {
    const double t = 2 * M_PI * i / 64, r = 1.0 + 0.08 * std::sin(3 * t) + 0.04 * std::cos(7 * t);
    loop.row(i) << 1.3 * r * std::cos(t), r * std::sin(t);
  }
  MeshRegionSettings s;
  s.vertex_budget = 306;
  s.seed = 1;
  const RegionMesh m = mesh_region({loop}, s);
  Blob b{m.vertices, m.triangles, HandleSets(3), {centres[0], centres[1], centres[2]}};
  for (Eigen::Index i = 0; i < b.V.rows(); ++i)
    for (int h = 0; h < 3; ++h)
      if ((b.V.row(i).transpose() - centres[h]).norm() < radius) b.handles[h].push_back(static_cast<int>(i));
  return b;
}

// The end pose, scaled by amount in [0, 1] for the frames on the way: handle 0 stays,
// handle 1 rises by 0.5 and turns by 29° about its centre, handle 2 moves 0.3 towards handle
// 1's new centre.
HandleTransforms bend(const Blob& b, double amount) {
  const double a = amount * 29.0 * M_PI / 180.0, c = std::cos(a), s = std::sin(a);
  const Eigen::Vector2d p = b.centre[1], lifted = p + Eigen::Vector2d(0.0, amount * 0.5);
  HandleTransforms T(6, 3);
  T.row(0) << 1, 0, 0;
  T.row(1) << 0, 1, 0;
  T.row(2) << c, -s, lifted(0) - (c * p(0) - s * p(1));
  T.row(3) << s, c, lifted(1) - (s * p(0) + c * p(1));
  const Eigen::Vector2d toward = amount * 0.3 * (lifted - b.centre[2]).normalized();
  T.row(4) << 1, 0, toward(0);
  T.row(5) << 0, 1, toward(1);
  return T;
}

Points2 solve(const Blob& b, const HandleTransforms& T, bool fold_free) {
  DeformerSettings s;
  s.arap.fold_free = fold_free;
  DeformerData d;
  deformer_precompute(DeformerKind::Arap, b.V, b.F, b.handles, s, d);
  Points2 U;
  deformer_solve_transforms(d, T, U);
  return U;
}

// Largest distance of a handle vertex from where its handle's map sends it.
double handle_error(const Blob& b, const HandleTransforms& T, const Points2& U) {
  const HandleLayout layout = layout_handles(b.V, b.handles);
  const Points2 targets = handle_targets(b.V, layout, T);
  double worst = 0.0;
  for (std::size_t k = 0; k < layout.constrained.size(); ++k)
    worst = std::max(worst, (U.row(layout.constrained[k]) - targets.row(k)).norm());
  return worst;
}

const Eigen::Vector2d kJointPatches[3] = {{-0.8, 0.0}, {0.8, 0.0}, {0.0, 0.0}};  // middle patch
const Eigen::Vector2d kShoulderPatches[3] = {{-0.8, 0.0}, {0.8, 0.0}, {0.0, 0.5}};  // top patch

}  // namespace

TEST(ArapFoldFree, TheBentJointFoldsWithTwoStepArapAndNotWithFoldFree) {
  for (const auto* centres : {&kJointPatches, &kShoulderPatches}) {
    const Blob b = blob(*centres, 0.25);
    const HandleTransforms T = bend(b, 1.0);
    const Points2 before = solve(b, T, false), after = solve(b, T, true);
    // Meaningful only if today's ARAP does fold this pose.
    EXPECT_GT(count_inverted_triangles(b.V, before, b.F), 0) << smallest_area_ratio(b.V, before, b.F);
    EXPECT_EQ(count_inverted_triangles(b.V, after, b.F), 0) << smallest_area_ratio(b.V, after, b.F);
    EXPECT_LT(handle_error(b, T, after), 1e-12);  // handles are hard constraints
  }
}

TEST(ArapFoldFree, EveryFrameOfTheBendIsFoldFree) {
  const Blob b = blob(kJointPatches, 0.25);
  for (int frame = 1; frame <= 8; ++frame) {
    const Points2 U = solve(b, bend(b, frame / 8.0), true);
    EXPECT_EQ(count_inverted_triangles(b.V, U, b.F), 0) << "frame " << frame;
  }
}

TEST(ArapFoldFree, ASquashBetweenTwoCloseHandlesDoesNotFold) {
  // The middle patch pushed 0.45 to the right, into the lifted right one: ARAP turns the
  // strip between them over.
  const Blob b = blob(kJointPatches, 0.15);
  HandleTransforms T = bend(b, 1.0);
  T(4, 2) = 0.45, T(5, 2) = 0.25;
  const Points2 before = solve(b, T, false), after = solve(b, T, true);
  EXPECT_GT(count_inverted_triangles(b.V, before, b.F), 0);
  EXPECT_EQ(count_inverted_triangles(b.V, after, b.F), 0) << smallest_area_ratio(b.V, after, b.F);
  EXPECT_LT(handle_error(b, T, after), 1e-12);
}

TEST(ArapFoldFree, RigidMotionsStayExact) {
  const Blob b = blob(kJointPatches, 0.25);
  const double a = 0.9, c = std::cos(a), s = std::sin(a);
  HandleTransforms T(6, 3);
  for (int h = 0; h < 3; ++h) T.middleRows<2>(2 * h) << c, -s, 2.0, s, c, -1.5;
  const Points2 expected = (b.V * T.topLeftCorner<2, 2>().transpose()).rowwise() + T.block<2, 1>(0, 2).transpose();
  const Points2 U = solve(b, T, true);
  EXPECT_LT((U - expected).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(ArapFoldFree, SoundPosesAreLeftAsTheTwoStepsMadeThem) {
  // A gentle pose: no triangle near the barrier, so fold-free changes nothing, bit for bit.
  const Blob b = blob(kJointPatches, 0.25);
  const HandleTransforms T = bend(b, 0.25);
  const Points2 plain = solve(b, T, false);
  ASSERT_GT(smallest_area_ratio(b.V, plain, b.F), ArapSettings().min_area_ratio);
  EXPECT_EQ(solve(b, T, true), plain);
}

TEST(ArapFoldFree, DeterministicAndReentrant) {
  const Blob b = blob(kShoulderPatches, 0.25);
  const HandleTransforms T = bend(b, 1.0);
  DeformerSettings s;
  s.arap.fold_free = true;
  DeformerData d;
  deformer_precompute(DeformerKind::Arap, b.V, b.F, b.handles, s, d);
  Points2 first, again, other;
  deformer_solve_transforms(d, T, first);
  deformer_solve_transforms(d, bend(b, 0.5), other);  // a different frame in between
  deformer_solve_transforms(d, T, again);
  EXPECT_EQ(first, again);
  // Targets straight to arap_solve (no affine response) repair the same two-step result.
  const HandleLayout layout = layout_handles(b.V, b.handles);
  ArapData direct;
  arap_precompute(b.V, b.F, layout.constrained, direct, s.arap);
  Points2 U;
  arap_solve(direct, handle_targets(b.V, layout, T), U);
  EXPECT_LT((U - first).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(ArapFoldFree, RefusesBadSettings) {
  const Blob b = blob(kJointPatches, 0.25);
  const HandleLayout layout = layout_handles(b.V, b.handles);
  ArapData d;
  ArapSettings s;
  s.fold_free = true;
  s.min_area_ratio = 0.0;
  EXPECT_THROW(arap_precompute(b.V, b.F, layout.constrained, d, s), std::invalid_argument);
  s.min_area_ratio = 1.0;
  EXPECT_THROW(arap_precompute(b.V, b.F, layout.constrained, d, s), std::invalid_argument);
  s.min_area_ratio = 0.25;
  s.max_iterations = -1;
  EXPECT_THROW(arap_precompute(b.V, b.F, layout.constrained, d, s), std::invalid_argument);
}

// A 16 × 9 card held by its two short ends, pulled to twice its length and further, frame by
// frame: the two-step solve folds a few triangles at the corners of the patches; the repair
// once diverged on some of these frames (positions ~1e20, thousands of triangles inverted)
// when its softened barrier rounded to zero.
TEST(ArapFoldFree, StretchingACardToTwiceItsLengthStaysFiniteOnEveryFrame) {
  Loop rect(4, 2);
  rect << -8, -4.5, 8, -4.5, 8, 4.5, -8, 4.5;
  MeshRegionSettings ms;
  ms.vertex_budget = 2000;
  ms.seed = 1;
  const RegionMesh m = mesh_region({rect}, ms);
  HandleSets handles(2);
  Eigen::Vector2d mean[2] = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  for (Eigen::Index i = 0; i < m.vertices.rows(); ++i) {
    const double x = m.vertices(i, 0);
    const int h = x < -7.5 ? 0 : x > 7.5 ? 1 : -1;
    if (h < 0) continue;
    handles[h].push_back(static_cast<int>(i));
    mean[h] += m.vertices.row(i).transpose();
  }
  for (int h = 0; h < 2; ++h) mean[h] /= static_cast<double>(handles[h].size());
  DeformerSettings s;
  s.arap.fold_free = true;
  DeformerData d;
  deformer_precompute(DeformerKind::Arap, m.vertices, m.triangles, handles, s, d);
  DeformerSettings plain_settings;
  DeformerData plain;
  deformer_precompute(DeformerKind::Arap, m.vertices, m.triangles, handles, plain_settings, plain);
  for (int frame = 0; frame < 25; ++frame) {
    HandleTransforms T(4, 3);
    T.row(0) << 1, 0, mean[0](0);
    T.row(1) << 0, 1, mean[0](1);
    T.row(2) << 1, 0, mean[1](0) + 0.02 * (frame + 1);
    T.row(3) << 0, 1, mean[1](1);
    Points2 U, two_step;
    deformer_solve_transforms(d, T, U);
    deformer_solve_transforms(plain, T, two_step);
    ASSERT_TRUE(U.allFinite()) << "frame " << frame;
    EXPECT_LT(U.cwiseAbs().maxCoeff(), 17.0) << "frame " << frame;
    EXPECT_LE(count_inverted_triangles(m.vertices, U, m.triangles),
              count_inverted_triangles(m.vertices, two_step, m.triangles))
        << "frame " << frame;
  }
}

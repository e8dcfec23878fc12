// The deformers (ARAP with and without fold-free repair, TPS, feature lines: precompute and
// solve, from targets and from handle maps) and the particles (generation, tone selection,
// location and mapping) on arbitrary small meshes: degenerate and flipped triangles, handles
// on one vertex or repeated, NaN targets and maps.
#include "fuzz_input.h"
#include "livecanvas/carried_stamps.h"
#include "livecanvas/deformer.h"
#include "livecanvas/inverted_triangles.h"
#include "livecanvas/particles.h"

using namespace livecanvas;

namespace {

Triangles3 triangles(fuzz::Input& in, int vertices) {
  const int n = in.range(0, 24);
  Triangles3 f(n, 3);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) f(i, k) = in.range(-1, vertices);
  return f;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Input in(data, size);
  const int nv = in.range(0, 20);
  const Points2 V = in.points(nv, 8.0);
  const Triangles3 F = triangles(in, nv);
  if (in.flag()) {
    HandleSets handles(static_cast<std::size_t>(in.range(0, 4)));
    for (auto& h : handles)
      for (int k = in.range(0, 4); k > 0; --k) h.push_back(in.range(-1, nv));
    const DeformerKind kind = static_cast<DeformerKind>(in.range(0, 2));
    DeformerSettings s;
    s.tps_regularization = in.flag() ? in.number(1.0) : 0.0;
    s.arap.fold_free = in.flag();
    s.arap.max_iterations = in.range(-1, 20);
    s.arap.min_area_ratio = in.flag() ? in.number(1.0) : 0.25;
    s.feature.a = in.flag() ? in.number(1.0) : 0.05;
    s.feature.b = in.flag() ? in.number(2.0) : 2.0;
    s.feature.p = in.flag() ? in.number(1.0) : 0.5;
    s.feature.uniform_scale = in.flag();
    for (int k = in.range(0, 3); k > 0; --k) s.feature_lines.emplace_back(in.range(-1, 4), in.range(-1, 4));
    fuzz::expect_clean([&] {
      DeformerData d;
      deformer_precompute(kind, V, F, handles, s, d);
      const int groups = static_cast<int>(d.layout.first.size()) - 1;
      HandleTransforms T(2 * std::max(groups, 0) + (in.flag() ? 2 : 0), 3);
      for (Eigen::Index r = 0; r < T.rows(); ++r)
        for (int c = 0; c < 3; ++c) T(r, c) = in.number(2.0);
      Points2 U;
      deformer_solve_transforms(d, T, U);
      count_inverted_triangles(V, U, F);
      smallest_area_ratio(V, U, F);
      deformer_solve(d, in.points(static_cast<int>(d.layout.constrained.size()) + (in.flag() ? 1 : 0), 8.0), U);
    });
  } else {
    const std::int64_t count = in.range(-1, 300);
    const std::uint64_t seed = in.byte();
    fuzz::expect_clean([&] {
      const Particles p = in.flag() ? blue_noise_particles(V, F, count, seed) : uniform_particles(V, F, count, seed);
      Eigen::VectorXf darkness(p.triangle.size() + (in.flag() ? 1 : 0));
      for (Eigen::Index i = 0; i < darkness.size(); ++i) darkness(i) = static_cast<float>(in.number(1.0));
      fuzz::expect_clean([&] { select_by_tone(p, darkness, in.number(1.0)); });
      Points2 positions;
      map_particles(in.flag() ? V : in.points(nv, 8.0), F, p, positions);
      fuzz::expect_clean([&] { triangle_jacobians(V, in.points(nv + (in.flag() ? 1 : 0), 8.0), F); });
      fuzz::expect_clean([&] { locate_particles(V, F, in.points(in.range(0, 20), 8.0), seed); });
      fuzz::expect_clean([&] { locate_points(V, F, in.points(in.range(0, 20), 8.0), in.range(-1, 3)); });
      fuzz::expect_clean([&] {
        // Stamps on arbitrary triangles (some out of range), maps and rectangles.
        const int k = in.range(0, 12);
        Eigen::VectorXi triangle(k);
        Barycentric bary(k, 3);
        StampAxes rest(k, 4), maps(F.rows() + (in.flag() ? 1 : 0), 4);
        for (int i = 0; i < k; ++i) {
          triangle(i) = in.range(-1, static_cast<int>(F.rows()));
          for (int c = 0; c < 3; ++c) bary(i, c) = in.number(1.0);
          for (int c = 0; c < 4; ++c) rest(i, c) = in.number(1e3);
        }
        for (Eigen::Index i = 0; i < maps.size(); ++i) maps.data()[i] = in.number(1e3);
        Points2 centers;
        StampAxes axes;
        carried_stamps(in.flag() ? V : in.points(nv, 8.0), F, maps, triangle, bary, rest, centers, axes);
      });
    });
  }
  return 0;
}

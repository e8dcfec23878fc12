#include "livecanvas/deformer.h"

#include <stdexcept>
#include <string>

namespace livecanvas {
namespace {

Eigen::RowVector2d handle_centroid(const Points2& points, const HandleLayout& layout, int h, bool by_vertex_index) {
  Eigen::RowVector2d sum(0.0, 0.0);
  for (int k = layout.first[h]; k < layout.first[h + 1]; ++k) sum += points.row(by_vertex_index ? layout.constrained[k] : k);
  return sum / static_cast<double>(layout.first[h + 1] - layout.first[h]);
}

Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> lines_between(const DeformerData& d, const Points2& points, bool rest) {
  const auto& pairs = d.feature_pairs;
  Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> lines(pairs.size(), 4);
  for (std::size_t l = 0; l < pairs.size(); ++l) {
    lines.block<1, 2>(l, 0) = handle_centroid(points, d.layout, pairs[l].first, rest);
    lines.block<1, 2>(l, 2) = handle_centroid(points, d.layout, pairs[l].second, rest);
  }
  return lines;
}

void apply(const Eigen::Matrix<double, 2, 3>& T, const Points2& rest, Points2& U) {
  U = (rest * T.leftCols<2>().transpose()).rowwise() + T.col(2).transpose();
}

// The chosen deformer's own precompute, for two handles or more.
void precompute_kind(DeformerKind kind, const Points2& V, const Triangles3& F, const DeformerSettings& settings,
                     int h_count, DeformerData& data) {
  Points2 controls(data.layout.constrained.size(), 2);
  for (std::size_t k = 0; k < data.layout.constrained.size(); ++k) controls.row(k) = V.row(data.layout.constrained[k]);
  switch (kind) {
    case DeformerKind::Arap:
      arap_precompute(V, F, data.layout.constrained, data.arap, settings.arap);
      // Handles move their vertices by affine maps: step 1 from its response to the maps.
      arap_precompute_affine_response(V, data.layout.first, data.arap);
      break;
    case DeformerKind::Tps: {
      // Handles move their controls by affine maps: a frame from the response to the maps.
      tps_precompute(V, controls, settings.tps_regularization, data.tps);
      tps_precompute_affine_response(controls, data.layout.first, 0, data.tps);
      break;
    }
    case DeformerKind::Feature: {
      data.feature_pairs = settings.feature_lines;
      if (data.feature_pairs.empty())
        for (int h = 0; h + 1 < h_count; ++h) data.feature_pairs.emplace_back(h, h + 1);
      for (const auto& [p, q] : data.feature_pairs) {
        if (p < 0 || q < 0 || p >= h_count || q >= h_count || p == q)
          throw std::invalid_argument("feature line (" + std::to_string(p) + ", " + std::to_string(q) + ") must join two different handles");
      }
      feature_warp_precompute(V, lines_between(data, V, true), settings.feature, data.feature);
      break;
    }
  }
}

}  // namespace

void deformer_precompute(DeformerKind kind, const Points2& V, const Triangles3& F, const HandleSets& handles,
                         const DeformerSettings& settings, DeformerData& data) {
  if (!V.allFinite()) throw std::invalid_argument("a rest vertex is not finite");
  data = DeformerData();
  data.kind = kind;
  data.rest = V;
  data.triangles = F;
  data.layout = layout_handles(V, handles);
  const int h_count = static_cast<int>(handles.size());
  data.single_handle = h_count == 1;  // the handle's own map moves everything
  if (!data.single_handle) precompute_kind(kind, V, F, settings, h_count, data);
  // After the deformer's own checks, which name its own faults first.
  data.rest_areas = rest_areas(V, F);
}

void deformer_solve(const DeformerData& data, const Points2& targets, Points2& U) {
  if (targets.rows() != static_cast<Eigen::Index>(data.layout.constrained.size()))
    throw std::invalid_argument("need " + std::to_string(data.layout.constrained.size()) + " handle vertex targets, got " +
                                std::to_string(targets.rows()));
  if (!targets.allFinite()) throw std::invalid_argument("a handle target is not finite");
  if (data.single_handle) {
    Points2 rest(targets.rows(), 2);
    for (Eigen::Index k = 0; k < targets.rows(); ++k) rest.row(k) = data.rest.row(data.layout.constrained[k]);
    apply(fit_affine(rest, targets), data.rest, U);
    return;
  }
  switch (data.kind) {
    case DeformerKind::Arap: arap_solve(data.arap, targets, U); break;
    case DeformerKind::Tps: tps_solve(data.tps, targets, U); break;
    case DeformerKind::Feature: feature_warp_solve(data.feature, lines_between(data, targets, false), U); break;
  }
}

void deformer_solve_transforms(const DeformerData& data, const HandleTransforms& transforms, Points2& U) {
  const Points2 targets = handle_targets(data.rest, data.layout, transforms);
  if (data.single_handle) {
    apply(transforms.topRows<2>(), data.rest, U);
    return;
  }
  if (data.kind == DeformerKind::Arap) {
    arap_solve_affine(data.arap, transforms, targets, U);
    return;
  }
  if (data.kind == DeformerKind::Tps) {
    tps_solve_affine(data.tps, transforms, targets, U);
    return;
  }
  deformer_solve(data, targets, U);
}

}  // namespace livecanvas

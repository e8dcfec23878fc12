#pragma once
// The three mesh deformers of thesis §3.3 behind one interface, so that the add-on can switch
// them per object:
//   DeformerData data;
//   deformer_precompute(kind, V, F, handles, settings, data);   // once per rest mesh + handles
//   deformer_solve(data, targets, U);                             // per frame
// A single handle moves the whole mesh with its own map, whatever the deformer.
#include "livecanvas/arap.h"
#include "livecanvas/feature_warp.h"
#include "livecanvas/handles.h"
#include "livecanvas/inverted_triangles.h"
#include "livecanvas/thin_plate_spline.h"

#include <string>

namespace livecanvas {

enum class DeformerKind { Arap, Tps, Feature };

struct DeformerSettings {
  double tps_regularization = 0.0;
  ArapSettings arap;  // fold_free: repair the triangles ARAP would turn inside out
  FeatureWarpParameters feature;
  // Feature lines as pairs of handle indices; empty = consecutive handles (0-1, 1-2, ...).
  std::vector<std::pair<int, int>> feature_lines;
};

struct DeformerData {
  DeformerKind kind = DeformerKind::Arap;
  Points2 rest;
  Triangles3 triangles;  // #F by 3 as given, for the inverted-triangle count of a solve
  RestAreas rest_areas;  // of rest and triangles, made once for that count
  HandleLayout layout;
  bool single_handle = false;
  std::vector<std::pair<int, int>> feature_pairs;  // handle index pairs actually used
  ArapData arap;
  TpsData tps;
  FeatureWarpData feature;
};

// Inputs:
//   kind      which deformer
//   V         #V by 2 rest positions
//   F         #F by 3 triangles
//   handles   #H vertex index lists (at least one)
void deformer_precompute(DeformerKind kind, const Points2& V, const Triangles3& F, const HandleSets& handles,
                         const DeformerSettings& settings, DeformerData& data);

// Inputs:
//   targets  #C by 2 positions of the constrained vertices, in data.layout.constrained order
// Output:
//   U        #V by 2 deformed positions
void deformer_solve(const DeformerData& data, const Points2& targets, Points2& U);

// As deformer_solve, from each handle's affine map (#H*2 by 3); a single handle's map is
// applied to the whole mesh exactly (rotation and scale included).
void deformer_solve_transforms(const DeformerData& data, const HandleTransforms& transforms, Points2& U);

}  // namespace livecanvas

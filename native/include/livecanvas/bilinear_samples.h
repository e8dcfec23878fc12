#pragma once
// Bilinear samples of a reference image at texture coordinates: where the strokes, particles
// and plans take their colours. Bit for bit what the add-on's numpy version computes
// (addon/livecanvas/core/references.py sample_image_bilinear: double arithmetic, products
// rounded before they are added, the result rounded to float once), on several threads.
#include "livecanvas/points.h"

#include <Eigen/Core>

namespace livecanvas {

// The largest image side sampled: past Blender's own (65536), well inside int.
constexpr int kMaxBilinearSide = 1 << 20;

// #N by 4 floats, one RGBA sample per row.
using Samples4 = Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor>;

// Inputs:
//   rgba     #height by #width by 4 floats, linear RGBA, row-major, row 0 at the bottom
//            (Blender's order)
//   width, height   in [1, kMaxBilinearSide]
//   uv       #N by 2 texture coordinates: (0, 0) the image's bottom-left corner, (1, 1) its
//            top-right; pixel centres at ((i + ½) / width, (j + ½) / height); beyond the
//            pixel centres at the edges (±infinity too) the edge pixels extend, as a reference
//            does not tile
//   threads  >= 0 (at most 1024 are used); 0 = hardware concurrency. Each sample is its own,
//            so the result is the same for any count.
// Returns the #N by 4 samples.
// Throws std::invalid_argument for a null image, a size out of range, a NaN coordinate (its
//   row named) or a negative thread count.
Samples4 bilinear_samples(const float* rgba, int width, int height, const Points2& uv, int threads);

}  // namespace livecanvas

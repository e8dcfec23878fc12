#pragma once
// The FACES style: every triangle flat-filled with its colour, antialiased, composited "over"
// a premultiplied float RGBA frame.
//
// Coverage is counted on a regular grid of samples per pixel with exact integer edge functions
// (vertices snapped to 1/256 px) and a top-left fill rule, so triangles that share an edge
// split its samples exactly: a mesh shows no seams and no double-covered pixels.
#include "livecanvas/points.h"

#include <Eigen/Core>

namespace livecanvas {

// A frame: #H rows (row 0 at the bottom, as in Blender's render result) of #W RGBA pixels.
struct Frame {
  int width = 0, height = 0;
  float* rgba = nullptr;  // width * height * 4 floats, premultiplied linear RGBA
};

// Inputs:
//   V                  #V by 2 vertex positions in pixels (x right, y up; pixel (i, j) covers
//                      [i, i+1] × [j, j+1])
//   F                  #F by 3 vertex indices, either winding
//   colors             #F by 4 premultiplied linear RGBA, one per triangle
//   samples_per_axis   1, 2, 4 or 8 (samples per pixel = its square)
//   threads            0 = all cores; the same bits on any count
// Output:
//   frame              the object's coverage layer is composited over it
// Throws std::invalid_argument for non-finite coordinates, bad indices, sample or thread counts;
//   the frame is untouched then.
void composite_faces(const Points2& V,
                     const Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>& F,
                     const Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor>& colors,
                     int samples_per_axis, Frame& frame, int threads = 0);

}  // namespace livecanvas

#pragma once
// Full-frame compositing: one premultiplied float RGBA frame "over" another, e.g. a style's
// layer over the render.
#include "livecanvas/composite_faces.h"

namespace livecanvas {

// Inputs:
//   src      the layer on top: the Frame of composite_faces.h (premultiplied linear RGBA),
//            the same width and height as dst, its pixels not overlapping dst's
//   threads  worker threads (>= 0; at most 1024 are used); 0 = hardware concurrency. Each
//            pixel is independent, so the result is bit-identical for any count.
// Output:
//   dst      dst = src + dst·(1 − src.a) per channel and pixel
// Throws std::invalid_argument for frames without pixels (or larger than 32768 px per side),
//   mismatched sizes, overlapping pixel buffers or a negative thread count; dst is untouched
//   then.
void composite_over(Frame& dst, const Frame& src, int threads);

// The same with the result in a frame of its own, so a frame kept from one render to the next
// (the paper) is read, never copied first:
//   below    the frame underneath (premultiplied), the size of src; it may be out itself
//   src      the layer on top, sharing no pixels with below or out
// Output:
//   out      out = src + below·(1 − src.a), bit for bit what copying below into out and
//            compositing src over it gives
// Throws as above, and when below and out share some pixels without being the same frame.
void composite_over(const Frame& below, const Frame& src, int threads, Frame& out);

}  // namespace livecanvas

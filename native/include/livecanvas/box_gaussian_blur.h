#pragma once
// An almost-Gaussian blur whose cost per pixel does not grow with σ (while σ is below the
// image's sides; past them, with the edge extension it reads): a cascade of box filters
// (Wells 1986) whose widths are picked so that their variances add up to σ² (Kovesi 2010). For
// wide kernels, where a sampled Gaussian's 6σ taps per pixel would dominate: PAINTERLY's large
// brushes at high plan resolutions.
#include <vector>

namespace livecanvas {

// The cascade's passes. Four give a smooth bell with the Gaussian's variance and a support of
// about ±3.4σ (a sampled Gaussian's is ±3σ); it is flatter on top: 5 % of the peak below it at
// the centre in one dimension, 9 % in two, and nowhere further off.
constexpr int kBoxPasses = 4;

// The odd widths (>= 1) of `passes` box filters whose variance Σ (w² − 1)/12 is as near σ² as
// two odd widths two apart allow (within half a step, (w + 1)/6): the narrower width for the
// first passes, two more for the others. sigma in [0, 1e6]; passes >= 1. Throws
// std::invalid_argument otherwise.
std::vector<int> box_widths_for_gaussian(double sigma, int passes = kBoxPasses);

// Inputs:
//   pixels    #height by #width by #channels floats, row-major, blurred in place
//   width, height   in [1, 32768]
//   channels  in [1, 16]
//   sigma     the Gaussian's standard deviation in px: finite and >= 0 (0 leaves the pixels as
//             they are); above max(width, height) it is taken as that
//   threads   >= 0: blocks of rows, then of columns, are blurred on up to this many threads
//             (0 = all cores), the same bits on any count
// Output:
//   pixels    each channel blurred along the rows, then along the columns, by the boxes of
//             box_widths_for_gaussian(sigma), the image extended past its edges by its edge
//             pixels (as a Gaussian with clamped edges reads it). Sums are kept in double and
//             summed afresh every box width, so a region of one value keeps exactly that value
//             at three times the kernel's reach (3 Σ w/2) from anything else; nearer, a value
//             that should be 0 may come out as a residue of ~1e-16 of the values around it.
//             The same bits on every run and any thread count.
// Throws std::invalid_argument for a null pointer, sizes or channels out of range, a bad sigma
//   or a negative thread count, and std::bad_alloc without the memory for two padded blocks of
//   rows per thread; pixels are untouched then. Cancelled (cancel.h) once the calling thread's
//   flag is set, the pixels then part-blurred.
void box_gaussian_blur(float* pixels, int width, int height, int channels, double sigma, int threads = 1);

}  // namespace livecanvas

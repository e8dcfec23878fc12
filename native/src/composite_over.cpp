#include "livecanvas/composite_over.h"

#include "parallel_tiles.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace livecanvas {

namespace {

// out = src + below·(1 − src.a) over `pixels` pixels, where below is out itself when kInPlace
// (and the below argument unused). One body, two instantiations, so that each keeps __restrict
// on pointers that never overlap (composite_over checks) and the fixed four-channel body stays
// in SIMD registers; the loop is bound by memory, not arithmetic.
template <bool kInPlace>
void over_span(float* __restrict out, const float* __restrict below, const float* __restrict src, std::size_t pixels) {
  for (std::size_t p = 0; p < pixels; ++p) {
    const float* s = src + 4 * p;
    float* d = out + 4 * p;
    const float* b = kInPlace ? d : below + 4 * p;
    const float keep = 1.0f - s[3];
    d[0] = s[0] + b[0] * keep;
    d[1] = s[1] + b[1] * keep;
    d[2] = s[2] + b[2] * keep;
    d[3] = s[3] + b[3] * keep;
  }
}

// Whether two frames of one size have pixels in common.
bool share_pixels(const Frame& a, const Frame& b) {
  const auto a0 = reinterpret_cast<std::uintptr_t>(a.rgba), b0 = reinterpret_cast<std::uintptr_t>(b.rgba);
  const std::uintptr_t bytes = static_cast<std::uintptr_t>(a.width) * static_cast<std::uintptr_t>(a.height) * 4 * sizeof(float);
  return a0 < b0 + bytes && b0 < a0 + bytes;
}

void check_same_size(const Frame& a, const char* a_name, const Frame& src) {
  if (a.width != src.width || a.height != src.height)
    throw std::invalid_argument(std::string("composite_over needs frames of one size: ") + a_name + " is " +
                                std::to_string(a.width) + " by " + std::to_string(a.height) + ", src " +
                                std::to_string(src.width) + " by " + std::to_string(src.height));
}

// span(first float, pixels) over bands of whole rows, handed out one at a time, so that a
// thread that is slowed down (or never starts) leaves its share to the others. 32 rows of 4K
// are 2 MB: far more work than handing one out costs. Which thread does a band has no effect
// on its pixels.
template <class Span>
void in_bands(const Frame& frame, int workers, Span span) {
  constexpr std::size_t kBandRows = 32;
  const std::size_t width = static_cast<std::size_t>(frame.width);
  draw_detail::parallel_ranges(static_cast<std::size_t>(frame.height), kBandRows, workers,
                               [&](int, std::size_t j0, std::size_t j1) { span(4 * j0 * width, (j1 - j0) * width); });
}

int workers_for(int threads) {
  DrawSettings settings;
  settings.threads = threads;
  return draw_detail::thread_count(settings);
}

}  // namespace

void composite_over(Frame& dst, const Frame& src, int threads) {
  draw_detail::check_frame(dst);
  draw_detail::check_frame(src);
  check_same_size(dst, "dst", src);
  const int workers = workers_for(threads);
  if (share_pixels(dst, src)) throw std::invalid_argument("composite_over: src and dst share pixels");
  in_bands(dst, workers,
           [&](std::size_t first, std::size_t pixels) { over_span<true>(dst.rgba + first, nullptr, src.rgba + first, pixels); });
}

void composite_over(const Frame& below, const Frame& src, int threads, Frame& out) {
  draw_detail::check_frame(below);
  draw_detail::check_frame(src);
  draw_detail::check_frame(out);
  check_same_size(below, "the frame below", src);
  check_same_size(out, "dst", src);  // the frame written, as the Python binding names it
  const int workers = workers_for(threads);
  if (share_pixels(out, src) || share_pixels(below, src))
    throw std::invalid_argument("composite_over: src shares pixels with the frame below or out");
  if (below.rgba == out.rgba) {
    in_bands(out, workers,
             [&](std::size_t first, std::size_t pixels) { over_span<true>(out.rgba + first, nullptr, src.rgba + first, pixels); });
    return;
  }
  if (share_pixels(below, out)) throw std::invalid_argument("composite_over: the frame below and out share some pixels");
  in_bands(out, workers, [&](std::size_t first, std::size_t pixels) {
    over_span<false>(out.rgba + first, below.rgba + first, src.rgba + first, pixels);
  });
}

}  // namespace livecanvas

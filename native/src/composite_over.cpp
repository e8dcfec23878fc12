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

// dst = src + dst·(1 − src.a) over `pixels` pixels. __restrict (the buffers never overlap,
// composite_over checks) and the fixed four-channel body let the compiler keep it in SIMD
// registers; the loop is bound by memory, not arithmetic.
void over_span(float* __restrict dst, const float* __restrict src, std::size_t pixels) {
  for (std::size_t p = 0; p < pixels; ++p) {
    const float* s = src + 4 * p;
    float* d = dst + 4 * p;
    const float keep = 1.0f - s[3];
    d[0] = s[0] + d[0] * keep;
    d[1] = s[1] + d[1] * keep;
    d[2] = s[2] + d[2] * keep;
    d[3] = s[3] + d[3] * keep;
  }
}

}  // namespace

void composite_over(Frame& dst, const Frame& src, int threads) {
  draw_detail::check_frame(dst);
  draw_detail::check_frame(src);
  if (dst.width != src.width || dst.height != src.height)
    throw std::invalid_argument("composite_over needs frames of one size: dst is " + std::to_string(dst.width) + " by " +
                                std::to_string(dst.height) + ", src " + std::to_string(src.width) + " by " +
                                std::to_string(src.height));
  DrawSettings settings;
  settings.threads = threads;
  const int workers = draw_detail::thread_count(settings);
  const std::size_t pixels = static_cast<std::size_t>(dst.width) * static_cast<std::size_t>(dst.height);
  const auto d0 = reinterpret_cast<std::uintptr_t>(dst.rgba), s0 = reinterpret_cast<std::uintptr_t>(src.rgba);
  const std::uintptr_t bytes = pixels * 4 * sizeof(float);
  if (d0 < s0 + bytes && s0 < d0 + bytes) throw std::invalid_argument("composite_over: src and dst share pixels");

  // Bands of whole rows, handed out one at a time, so that a thread that is slowed down (or
  // never starts) leaves its share to the others. 32 rows of 4K are 2 MB: far more work than
  // handing one out costs. Which thread does a band has no effect on its pixels.
  constexpr std::size_t kBandRows = 32;
  const std::size_t width = static_cast<std::size_t>(dst.width);
  draw_detail::parallel_ranges(static_cast<std::size_t>(dst.height), kBandRows, workers, [&](int, std::size_t j0, std::size_t j1) {
    over_span(dst.rgba + 4 * j0 * width, src.rgba + 4 * j0 * width, (j1 - j0) * width);
  });
}

}  // namespace livecanvas

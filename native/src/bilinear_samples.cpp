#include "livecanvas/bilinear_samples.h"

#include "parallel_tiles.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

// Products rounded before they are added, as numpy rounds them.
#include "no_fused_multiply_add.h"

namespace livecanvas {

Samples4 bilinear_samples(const float* rgba, int width, int height, const Points2& uv, int threads) {
  if (!rgba) throw std::invalid_argument("bilinear samples: the image is null");
  if (width < 1 || height < 1 || width > kMaxBilinearSide || height > kMaxBilinearSide)
    throw std::invalid_argument("bilinear samples: image size must be in [1, 1048576] per side, got " + std::to_string(width) +
                                " by " + std::to_string(height));
  const int resolved = draw_detail::thread_count(DrawSettings{threads});
  const Eigen::Index n = uv.rows();
  for (Eigen::Index k = 0; k < n; ++k)
    if (std::isnan(uv(k, 0)) || std::isnan(uv(k, 1)))
      throw std::invalid_argument("bilinear samples: texture coordinate " + std::to_string(k) + " is not a number");

  Samples4 out(n, 4);
  const double W = width, H = height;
  const std::size_t row = static_cast<std::size_t>(width) * 4;
  constexpr std::size_t kChunk = 16384;
  draw_detail::parallel_ranges(static_cast<std::size_t>(n), kChunk, resolved, [&](int, std::size_t k0, std::size_t k1) {
    for (std::size_t k = k0; k < k1; ++k) {
      const Eigen::Index e = static_cast<Eigen::Index>(k);
      // Pixel centres sit at (i + ½) / W; clamped to them, which also takes ±infinity.
      const double x = std::clamp(uv(e, 0) * W - 0.5, 0.0, W - 1.0);
      const double y = std::clamp(uv(e, 1) * H - 0.5, 0.0, H - 1.0);
      const int x0 = std::min(static_cast<int>(std::floor(x)), width - 1);
      const int y0 = std::min(static_cast<int>(std::floor(y)), height - 1);
      const int x1 = std::min(x0 + 1, width - 1), y1 = std::min(y0 + 1, height - 1);
      const double fx = x - x0, fy = y - y0;
      const float* p00 = rgba + static_cast<std::size_t>(y0) * row + static_cast<std::size_t>(x0) * 4;
      const float* p01 = rgba + static_cast<std::size_t>(y0) * row + static_cast<std::size_t>(x1) * 4;
      const float* p10 = rgba + static_cast<std::size_t>(y1) * row + static_cast<std::size_t>(x0) * 4;
      const float* p11 = rgba + static_cast<std::size_t>(y1) * row + static_cast<std::size_t>(x1) * 4;
      for (int c = 0; c < 4; ++c) {
        const double top = static_cast<double>(p00[c]) * (1.0 - fx) + static_cast<double>(p01[c]) * fx;
        const double bottom = static_cast<double>(p10[c]) * (1.0 - fx) + static_cast<double>(p11[c]) * fx;
        out(e, c) = static_cast<float>(top * (1.0 - fy) + bottom * fy);
      }
    }
  });
  return out;
}

}  // namespace livecanvas

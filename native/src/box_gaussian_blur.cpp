#include "livecanvas/box_gaussian_blur.h"

#include "parallel_tiles.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace livecanvas {
namespace {

constexpr int kMaxSide = 32768;
constexpr int kMaxChannels = 16;
// Samples side by side in one cascade: a block of rows (for the horizontal passes) or of
// columns (vertical) with all their channels, so that every step of a running sum is a short
// vector operation over contiguous doubles.
constexpr int kBlock = 16;
// Widths stay far inside int (a box of σ = 1e6 is about 1.7e6 px wide).
constexpr double kMaxSigma = 1e6;

// The box cascade along one axis, in place in a: count samples of `lanes` doubles each, the
// signal extended past both ends by `pad` = Σ half-widths copies of its end samples (already
// written in a). b is scratch of a's size. Each pass leaves a valid region narrower by its
// half-width on each side; after the last, [pad, pad + count) is the blurred signal, in a.
void cascade(std::vector<double>& a, std::vector<double>& b, std::size_t total, std::size_t lanes,
             const std::vector<int>& widths, std::vector<double>& sum) {
  std::size_t lo = 0, hi = total;  // the valid samples of a
  for (const int width : widths) {
    const std::size_t m = static_cast<std::size_t>(width / 2);
    if (m == 0) continue;
    const double w = width;
    // out[i] = Σ a[i − m … i + m] / w for i in [lo + m, hi − m), by a running sum, summed
    // afresh every width samples: a running sum that has passed a change keeps a rounding
    // residue (~1e-16 of the values it passed) after it, and a fresh sum over a window of one
    // value is exact, so a wide enough flat region comes out exactly flat (PAINTERLY's strokes
    // stop where the gradient vanishes).
    const std::size_t first = lo + m;
    for (std::size_t i = first; i + m < hi; ++i) {
      double* out = &b[i * lanes];
      if ((i - first) % static_cast<std::size_t>(width) == 0) {
        std::fill(sum.begin(), sum.begin() + static_cast<std::ptrdiff_t>(lanes), 0.0);
        for (std::size_t t = i - m; t <= i + m; ++t)
          for (std::size_t l = 0; l < lanes; ++l) sum[l] += a[t * lanes + l];
      } else {
        const double* in = &a[(i + m) * lanes];
        const double* outgoing = &a[(i - m - 1) * lanes];
        for (std::size_t l = 0; l < lanes; ++l) sum[l] += in[l] - outgoing[l];
      }
      for (std::size_t l = 0; l < lanes; ++l) out[l] = sum[l] / w;
    }
    lo += m;
    hi -= m;
    a.swap(b);
  }
}

}  // namespace

std::vector<int> box_widths_for_gaussian(double sigma, int passes) {
  if (!std::isfinite(sigma) || sigma < 0.0 || sigma > kMaxSigma)
    throw std::invalid_argument("box widths for a Gaussian: sigma must be in [0, 1e6], got " + std::to_string(sigma));
  if (passes < 1) throw std::invalid_argument("box widths for a Gaussian: passes must be >= 1, got " + std::to_string(passes));
  const double n = passes, variance12 = 12.0 * sigma * sigma;
  int narrow = static_cast<int>(std::floor(std::sqrt(variance12 / n + 1.0)));
  if (narrow % 2 == 0) --narrow;
  narrow = std::max(narrow, 1);
  // How many passes take the narrow width: m (w² − 1) + (n − m)((w + 2)² − 1) = 12σ².
  const double wl = narrow;
  const double ideal = (n * (wl * wl + 4.0 * wl + 3.0) - variance12) / (4.0 * wl + 4.0);
  const int m = static_cast<int>(std::clamp(std::round(ideal), 0.0, n));
  std::vector<int> widths(static_cast<std::size_t>(passes), narrow + 2);
  std::fill(widths.begin(), widths.begin() + m, narrow);
  return widths;
}

void box_gaussian_blur(float* pixels, int width, int height, int channels, double sigma, int threads) {
  if (!pixels) throw std::invalid_argument("box Gaussian blur: the pixels are null");
  if (width < 1 || height < 1 || width > kMaxSide || height > kMaxSide)
    throw std::invalid_argument("box Gaussian blur: image size must be in [1, 32768] per side, got " + std::to_string(width) +
                                " by " + std::to_string(height));
  if (channels < 1 || channels > kMaxChannels)
    throw std::invalid_argument("box Gaussian blur: channels must be in [1, 16], got " + std::to_string(channels));
  if (!std::isfinite(sigma) || sigma < 0.0)
    throw std::invalid_argument("box Gaussian blur: sigma must be finite and >= 0, got " + std::to_string(sigma));
  if (threads < 0)
    throw std::invalid_argument("box Gaussian blur: threads must be >= 0 (0 = all cores), got " + std::to_string(threads));
  // Past the image's size the edge-extended image is all the kernel sees for most of its taps;
  // the cap keeps the padded signals within a few times the image.
  const std::vector<int> widths = box_widths_for_gaussian(std::min(sigma, static_cast<double>(std::max(width, height))));
  std::size_t pad = 0;
  for (const int w : widths) pad += static_cast<std::size_t>(w / 2);
  if (pad == 0) return;

  const std::size_t C = static_cast<std::size_t>(channels), W = static_cast<std::size_t>(width);
  const std::size_t longest = std::max(W, static_cast<std::size_t>(height));
  // Each block of rows or columns is blurred on its own, so runs of blocks go to the threads,
  // each with its own buffers: the same bits on any thread count.
  const int slots = std::min(draw_detail::thread_count(DrawSettings{threads}), draw_detail::chunk_count(longest, kBlock));
  // Every thread's buffers at their largest before any pixel changes: running out of memory
  // leaves the pixels as they were, and the threads never allocate.
  const std::size_t most = (longest + 2 * pad) * static_cast<std::size_t>(kBlock) * C;
  struct Scratch {
    std::vector<double> a, b, sum;
  };
  std::vector<Scratch> scratch(static_cast<std::size_t>(slots));
  for (Scratch& buffers : scratch) {
    buffers.a.reserve(most);
    buffers.b.reserve(most);
    buffers.sum.resize(static_cast<std::size_t>(kBlock) * C);
  }
  // Blurs the `group` members first … first + group − 1 side by side with one thread's buffers.
  const auto blur_block = [&](std::vector<double>& a, std::vector<double>& b, std::vector<double>& sum,
                              std::size_t count, std::size_t first, std::size_t group, auto&& at) {
    const std::size_t lanes = group * C, total = count + 2 * pad;
    a.resize(total * lanes);
    b.resize(total * lanes);
    for (std::size_t s = 0; s < total; ++s) {
      const std::size_t from = s < pad ? 0 : std::min(s - pad, count - 1);  // the edges extended
      for (std::size_t k = 0; k < group; ++k) {
        const float* p = at(from, first + k);
        for (std::size_t c = 0; c < C; ++c) a[s * lanes + k * C + c] = p[c];
      }
    }
    cascade(a, b, total, lanes, widths, sum);
    for (std::size_t s = 0; s < count; ++s)
      for (std::size_t k = 0; k < group; ++k) {
        float* p = at(s, first + k);
        for (std::size_t c = 0; c < C; ++c) p[c] = static_cast<float>(a[(s + pad) * lanes + k * C + c]);
      }
  };
  // One axis: `count` samples along each of `members` rows or columns, kBlock of them side by
  // side per cascade; at(s, k) is where sample s of member k starts in pixels.
  const auto blur_axis = [&](std::size_t count, std::size_t members, auto&& at) {
    const std::size_t blocks = static_cast<std::size_t>(draw_detail::chunk_count(members, kBlock));
    const std::size_t per_slot = (blocks + static_cast<std::size_t>(slots) - 1) / static_cast<std::size_t>(slots);
    draw_detail::parallel_ranges(blocks, per_slot, slots, [&](int slot, std::size_t block_begin, std::size_t block_end) {
      std::vector<double>& a = scratch[static_cast<std::size_t>(slot)].a;
      std::vector<double>& b = scratch[static_cast<std::size_t>(slot)].b;
      std::vector<double>& sum = scratch[static_cast<std::size_t>(slot)].sum;
      for (std::size_t first = block_begin * kBlock; first < std::min(members, block_end * kBlock); first += kBlock) {
        blur_block(a, b, sum, count, first, std::min<std::size_t>(kBlock, members - first), at);
      }
    });
  };

  // Along the rows (samples are columns, members rows), then along the columns.
  blur_axis(W, static_cast<std::size_t>(height), [&](std::size_t s, std::size_t row) {
    return pixels + (row * W + s) * C;
  });
  blur_axis(static_cast<std::size_t>(height), W, [&](std::size_t s, std::size_t column) {
    return pixels + (s * W + column) * C;
  });
}

}  // namespace livecanvas

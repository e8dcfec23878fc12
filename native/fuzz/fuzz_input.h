#pragma once
// Reads a fuzzer's bytes as the values a harness needs. Past the end every read gives zero, so
// any input is a complete test. Coordinates are mostly small and on a grid (so that shapes
// touch, overlap and repeat, where geometry code breaks), sometimes the values that break
// arithmetic: NaN, infinities, huge, tiny and negative ones.
#include "livecanvas/points.h"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace livecanvas::fuzz {

class Input {
 public:
  Input(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::uint8_t byte() { return at_ < size_ ? data_[at_++] : 0; }
  bool flag() { return byte() & 1; }
  bool empty() const { return at_ >= size_; }

  // An int in [lo, hi].
  int range(int lo, int hi) {
    const unsigned span = static_cast<unsigned>(hi - lo) + 1u;
    const unsigned v = (static_cast<unsigned>(byte()) << 8) | byte();
    return lo + static_cast<int>(v % span);
  }

  // A value for a coordinate or size: one byte chooses how it is made.
  double number(double scale = 16.0) {
    const std::uint8_t kind = byte();
    if (kind < 200) return (static_cast<double>(range(0, 255)) - 128.0) * scale / 128.0;  // on a grid
    switch (kind % 8) {
      case 0: return std::numeric_limits<double>::quiet_NaN();
      case 1: return std::numeric_limits<double>::infinity();
      case 2: return -std::numeric_limits<double>::infinity();
      case 3: return 1e300;
      case 4: return 1e-300;
      case 5: return -1e12;
      case 6: return 0.0;
      default: {
        double d;
        std::uint8_t raw[8];
        for (auto& b : raw) b = byte();
        std::memcpy(&d, raw, 8);
        return d;  // any bit pattern
      }
    }
  }

  float unit() { return static_cast<float>(byte()) / 255.0f; }

  // #n by 2 points.
  Points2 points(int n, double scale = 16.0) {
    Points2 p(n, 2);
    for (int i = 0; i < n; ++i) p(i, 0) = number(scale), p(i, 1) = number(scale);
    return p;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

// Runs f; std::invalid_argument is the library's answer to bad input (the harness checks
// nothing more), anything else escapes and the fuzzer reports it.
template <class F>
void expect_clean(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument&) {
  }
}

}  // namespace livecanvas::fuzz

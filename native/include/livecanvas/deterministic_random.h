#pragma once
// A random stream whose values are the same on every compiler and standard library:
// std::uniform_real_distribution is implementation-defined, so we convert the bits ourselves.
#include <cstdint>
#include <random>

namespace livecanvas {

class DeterministicRandom {
 public:
  explicit DeterministicRandom(std::uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace livecanvas

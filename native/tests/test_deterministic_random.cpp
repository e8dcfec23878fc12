#include "livecanvas/deterministic_random.h"

#include <gtest/gtest.h>

#include <cstdint>

using namespace livecanvas;

// The C++ standard fixes mt19937_64's output: its 10000th value from the default seed 5489
// is 9981545732273789042. uniform() keeps its top 53 bits, so its values are fixed too.
TEST(DeterministicRandom, ValuesAreFixedByTheStandardNotTheLibrary) {
  DeterministicRandom r(5489);
  for (int i = 0; i < 9999; ++i) r.uniform();
  const double expected = static_cast<double>(std::uint64_t{9981545732273789042u} >> 11) * 0x1.0p-53;
  EXPECT_EQ(r.uniform(), expected);
}

TEST(DeterministicRandom, SameSeedSameStreamOtherSeedOtherStream) {
  DeterministicRandom a(7), b(7), c(8);
  int differ = 0;
  for (int i = 0; i < 100; ++i) {
    const double x = a.uniform(), y = b.uniform(), z = c.uniform();
    EXPECT_EQ(x, y);
    differ += x != z;
  }
  EXPECT_GT(differ, 95);
}

TEST(DeterministicRandom, UniformStaysInItsHalfOpenRangeAndFillsIt) {
  DeterministicRandom r(1);
  double lo = 1.0, hi = 0.0, sum = 0.0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double x = r.uniform(-2.0, 3.0);
    ASSERT_GE(x, -2.0);
    ASSERT_LT(x, 3.0);
    lo = std::min(lo, x);
    hi = std::max(hi, x);
    sum += x;
  }
  EXPECT_LT(lo, -1.99);
  EXPECT_GT(hi, 2.99);
  EXPECT_NEAR(sum / n, 0.5, 0.02);  // the mean of U(-2, 3); σ of the estimate is 0.0046
}

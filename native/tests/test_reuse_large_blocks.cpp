#include "livecanvas/reuse_large_blocks.h"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstdlib>
#include <cstring>
#include <string>

using namespace livecanvas;

// ctest runs these twice: as they are (glibc malloc) and with jemalloc preloaded, saying so
// in LIVECANVAS_EXPECT_JEMALLOC (native/tests/CMakeLists.txt). Each run asserts its own
// answer, so neither can pass by finding the other allocator.
namespace {

bool expect_jemalloc() {
  const char* flag = std::getenv("LIVECANVAS_EXPECT_JEMALLOC");
  return flag != nullptr && std::string(flag) == "1";
}

long minor_faults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

// Through a volatile pointer, so the compiler cannot pair calloc with free and drop both.
void* (*volatile zeroed_alloc)(std::size_t, std::size_t) = std::calloc;

struct BlockUse {
  long faults = 0;         // page faults taken while the block was allocated and written
  bool read_zero = false;  // calloc's promise held: every byte read 0 before the write
};

// A calloc'd block of `bytes`, checked for zeros, filled, freed: what a render result pass
// goes through each frame.
BlockUse use_a_zeroed_block(std::size_t bytes) {
  const long before = minor_faults();
  auto* block = static_cast<unsigned char*>(zeroed_alloc(1, bytes));
  EXPECT_NE(block, nullptr);
  BlockUse use;
  if (block == nullptr) return use;
  use.read_zero = true;
  for (std::size_t i = 0; i < bytes; ++i) use.read_zero = use.read_zero && block[i] == 0;
  std::memset(block, 0x5a, bytes);
  use.faults = minor_faults() - before;
  std::free(block);
  return use;
}

constexpr std::size_t kBlock = 48u << 20;  // above jemalloc's 8 MB oversize threshold
constexpr long kPages = kBlock / 4096;

}  // namespace

TEST(ReuseLargeBlocks, KeptBlocksComeBackWarmAndZeroedThenGoBackToTheOS) {
  const LargeBlockReuse kept = keep_large_blocks();
  if (!expect_jemalloc()) {
    EXPECT_FALSE(kept.active);
    EXPECT_NE(kept.detail.find("does not allocate with jemalloc"), std::string::npos) << kept.detail;
    EXPECT_FALSE(release_large_blocks().active);
    return;
  }
  ASSERT_TRUE(kept.active) << kept.detail;
  EXPECT_EQ(kept.allocator.rfind("jemalloc 5.", 0), 0u) << kept.allocator;
  EXPECT_GT(kept.threshold, 0u);
  EXPECT_TRUE(keep_large_blocks().active);  // idempotent

  use_a_zeroed_block(kBlock);  // the first use may fault: the block is new
  for (int frame = 0; frame < 3; ++frame) {
    const BlockUse use = use_a_zeroed_block(kBlock);
    EXPECT_TRUE(use.read_zero) << "a reused block must still read as zeros (calloc), frame " << frame;
    EXPECT_LT(use.faults, kPages / 20) << "a kept block should come back without page faults, frame " << frame;
  }

  const LargeBlockReuse released = release_large_blocks();
  EXPECT_FALSE(released.active);
  EXPECT_NE(released.detail.find("released"), std::string::npos) << released.detail;
  EXPECT_FALSE(large_block_reuse().active);
  const BlockUse cold = use_a_zeroed_block(kBlock);
  EXPECT_TRUE(cold.read_zero);
  EXPECT_GT(cold.faults, kPages / 2) << "after release, jemalloc should hand the pages to the OS again";

  EXPECT_TRUE(keep_large_blocks().active) << "keeping again after a release";
  release_large_blocks();
}

#include "livecanvas_host/keep_freed_memory.h"

#include <dlfcn.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/types.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

using namespace livecanvas;

// ctest runs these twice: as they are (glibc malloc) and with jemalloc preloaded, saying so
// in LIVECANVAS_EXPECT_JEMALLOC (native/tests/CMakeLists.txt). Each run asserts its own
// answer, so neither can pass by finding the other allocator.
namespace {

bool expect_jemalloc() {
  const char* flag = std::getenv("LIVECANVAS_EXPECT_JEMALLOC");
  return flag != nullptr && std::string(flag) == "1";
}

// Without jemalloc preloaded the process allocates with glibc's malloc, unless a sanitizer's
// runtime owns malloc (then there is nothing to keep).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitizerMalloc = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
constexpr bool kSanitizerMalloc = true;
#else
constexpr bool kSanitizerMalloc = false;
#endif
#else
constexpr bool kSanitizerMalloc = false;
#endif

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

// Above jemalloc's 8 MB oversize threshold (a render result pass), and a mid-size block
// (a numpy temporary of 100k doubles is 800 KB) that only calloc's clearing hands back.
constexpr std::size_t kSizes[] = {48u << 20, 1u << 20};

}  // namespace

TEST(KeepFreedMemory, KeptBlocksComeBackWarmAndZeroedThenGoBackToTheOS) {
  const FreedMemoryState kept = keep_freed_memory();
  if (!expect_jemalloc() && kSanitizerMalloc) {
    EXPECT_FALSE(kept.active);
    EXPECT_NE(kept.detail.find("found no jemalloc to tune"), std::string::npos) << kept.detail;
    EXPECT_NE(kept.detail.find("malloc is not glibc's either"), std::string::npos) << kept.detail;
    EXPECT_FALSE(release_freed_memory().active);
    return;
  }
  ASSERT_TRUE(kept.active) << kept.detail;
  if (expect_jemalloc()) {
    EXPECT_EQ(kept.allocator.rfind("jemalloc 5.", 0), 0u) << kept.allocator;
    EXPECT_GE(kept.arenas, 2) << "the main thread's arena and the oversize one, at least";
  } else {
    EXPECT_EQ(kept.allocator.rfind("glibc 2.", 0), 0u) << kept.allocator;
    EXPECT_NE(kept.detail.find("glibc's malloc is kept"), std::string::npos) << kept.detail;
  }
  EXPECT_TRUE(keep_freed_memory().active);  // again: takes in new arenas, keeps the rest

  for (const std::size_t bytes : kSizes) {
    const long pages = static_cast<long>(bytes / 4096);
    use_a_zeroed_block(bytes);  // the first use may fault: the block is new
    for (int frame = 0; frame < 3; ++frame) {
      const BlockUse use = use_a_zeroed_block(bytes);
      EXPECT_TRUE(use.read_zero) << "a reused block must still read as zeros (calloc), " << bytes << " bytes";
      EXPECT_LT(use.faults, pages / 20) << "a kept block should come back without page faults, " << bytes << " bytes";
    }
  }

  const FreedMemoryState released = release_freed_memory();
  EXPECT_FALSE(released.active);
  EXPECT_EQ(released.arenas, 0);
  EXPECT_NE(released.detail.find("released"), std::string::npos) << released.detail;
  EXPECT_FALSE(freed_memory_state().active);
  for (const std::size_t bytes : kSizes) {
    const BlockUse cold = use_a_zeroed_block(bytes);
    EXPECT_TRUE(cold.read_zero);
    EXPECT_GT(cold.faults, static_cast<long>(bytes / 4096) / 2)
        << "after release, the allocator should hand the pages to the OS again, " << bytes << " bytes";
  }

  EXPECT_TRUE(keep_freed_memory().active) << "keeping again after a release";
  release_freed_memory();
}

namespace {

using MallctlFn = int (*)(const char*, void*, std::size_t*, void*, std::size_t);

// jemalloc's own answer for one ssize_t setting, or false where it has none (an arena not
// started).
bool read_decay(MallctlFn mallctl, const std::string& name, ssize_t& value) {
  std::size_t size = sizeof(value);
  return mallctl(name.c_str(), &value, &size, nullptr, 0) == 0;
}

int started_arenas(MallctlFn mallctl) {
  unsigned count = 0;
  std::size_t size = sizeof(count);
  mallctl("arenas.narenas", &count, &size, nullptr, 0);
  int started = 0;
  for (unsigned arena = 0; arena < count; ++arena) {
    ssize_t decay = 0;
    started += read_decay(mallctl, "arena." + std::to_string(arena) + ".dirty_decay_ms", decay) ? 1 : 0;
  }
  return started;
}

void allocate_on_a_new_thread() {
  std::thread([] { use_a_zeroed_block(1u << 20); }).join();
}

}  // namespace

TEST(KeepFreedMemory, ArenasStartedWhileKeptDecayAgainAfterRelease) {
  if (!expect_jemalloc()) GTEST_SKIP() << "jemalloc's arenas: the run with jemalloc preloaded checks this";
  auto mallctl = reinterpret_cast<MallctlFn>(dlsym(RTLD_DEFAULT, "mallctl"));
  ASSERT_NE(mallctl, nullptr);
  ssize_t default_before = 0;
  ASSERT_TRUE(read_decay(mallctl, "arenas.dirty_decay_ms", default_before));
  ASSERT_NE(default_before, -1);

  ASSERT_TRUE(keep_freed_memory().active);
  const int before = started_arenas(mallctl);
  allocate_on_a_new_thread();  // jemalloc starts an arena for a new thread while it has spare ones
  const FreedMemoryState again = keep_freed_memory();  // takes that arena in
  allocate_on_a_new_thread();  // and one it does not take in
  EXPECT_GT(started_arenas(mallctl), before) << "the test needs new threads to start new arenas";
  EXPECT_GT(again.arenas, 0);
  release_freed_memory();

  ssize_t default_after = 0;
  ASSERT_TRUE(read_decay(mallctl, "arenas.dirty_decay_ms", default_after));
  EXPECT_EQ(default_after, default_before);
  unsigned count = 0;
  std::size_t size = sizeof(count);
  mallctl("arenas.narenas", &count, &size, nullptr, 0);
  for (unsigned arena = 0; arena < count; ++arena) {
    ssize_t decay = 0;
    if (read_decay(mallctl, "arena." + std::to_string(arena) + ".dirty_decay_ms", decay)) {
      EXPECT_NE(decay, -1) << "arena " << arena << " was left never handing memory back";
    }
  }
}

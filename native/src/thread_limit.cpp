#include "livecanvas/thread_limit.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <thread>

namespace livecanvas {
namespace {
// More threads than this only add start-up cost; the result is the same for any count.
constexpr int kMostThreads = 1024;
thread_local int t_limit = 0;
}  // namespace

int threads_for(int threads) {
  if (threads < 0) throw std::invalid_argument("thread count must be >= 0 (0 = hardware concurrency), got " + std::to_string(threads));
  if (threads > 0) return std::min(threads, kMostThreads);
  const int all = static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, static_cast<unsigned>(kMostThreads)));
  return t_limit > 0 ? std::min(all, t_limit) : all;
}

int current_thread_limit() { return t_limit; }

int checked_thread_limit(int limit) {
  if (limit < 1) throw std::invalid_argument("thread limit must be >= 1, got " + std::to_string(limit));
  return limit;
}

ThreadLimitScope::ThreadLimitScope(int limit) : previous_(t_limit) { t_limit = checked_thread_limit(limit); }

ThreadLimitScope::~ThreadLimitScope() { t_limit = previous_; }

}  // namespace livecanvas

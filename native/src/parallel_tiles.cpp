#include "parallel_tiles.h"

#include "livecanvas/cancel.h"
#include "livecanvas/thread_limit.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <new>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>

namespace livecanvas {
namespace draw_detail {

void check_frame(const Frame& frame) {
  if (frame.width <= 0 || frame.height <= 0 || !frame.rgba) throw std::invalid_argument("the frame has no pixels");
  if (frame.width > 32768 || frame.height > 32768)
    throw std::invalid_argument("frames larger than 32768 px per side are not supported");
}

int thread_count(const DrawSettings& settings) { return threads_for(settings.threads); }

void parallel_chunks(int chunks, int threads, const std::function<void(int)>& work) {
  std::atomic<int> next{0};
  // The caller's flag: the worker threads have none of their own.
  const CancelFlag* flag = current_cancel_flag();
  // An exception escaping a std::thread ends the process: the first one is kept for the caller.
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&]() {
    for (int c; !failed.load(std::memory_order_relaxed) && !cancelled(flag) &&
                (c = next.fetch_add(1, std::memory_order_relaxed)) < chunks;) {
      try {
        work(c);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        failed.store(true, std::memory_order_relaxed);
      }
    }
  };
  std::vector<std::thread> pool;
  int helpers = std::max(0, std::min(threads, chunks) - 1);
  try {
    pool.reserve(static_cast<std::size_t>(helpers));  // so that starting a thread cannot fail to store it
  } catch (const std::bad_alloc&) {
    helpers = 0;
  }
  for (int t = 0; t < helpers; ++t) {
    try {
      pool.emplace_back(worker);
    } catch (const std::system_error&) {
      break;
    }
  }
  worker();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  if (cancelled(flag)) throw Cancelled();
}

void run_tiles(const TileBins& bins, int threads, const std::function<void(int)>& work, bool every_tile) {
  const auto load = [&](int t) { return bins.first[t + 1] - bins.first[t]; };
  std::vector<int> todo;
  for (std::size_t t = 0; t + 1 < bins.first.size(); ++t)
    if (every_tile || load(static_cast<int>(t)) > 0) todo.push_back(static_cast<int>(t));
  // Busiest tiles first, so that no thread is left with a heavy tile at the end. Which thread
  // does a tile has no effect on its pixels.
  std::stable_sort(todo.begin(), todo.end(), [&](int p, int q) { return load(p) > load(q); });
  parallel_chunks(static_cast<int>(todo.size()), threads, [&](int k) { work(todo[k]); });
}

}  // namespace draw_detail
}  // namespace livecanvas

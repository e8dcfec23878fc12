#pragma once
// How many threads native work runs on. Every call that takes a thread count treats 0 as "all
// cores"; a caller can cap that for the calls its own thread makes (a render that Blender's
// Render Properties > Performance or `blender -b -t N` pins to N threads) by making a limit
// current for the duration of the work, as cancel.h does with a flag. An explicit count
// (> 0) is taken as asked. No result depends on the count, only the speed.

namespace livecanvas {

// The threads a call given `threads` works on: `threads` itself when > 0 (at most 1024); for
// 0 the hardware concurrency (at least 1), at most the calling thread's limit when one is
// current. Throws std::invalid_argument for a negative count.
int threads_for(int threads);

// The calling thread's limit on "all cores", or 0 when none is current.
int current_thread_limit();

// `limit` when it can be a limit (>= 1); std::invalid_argument otherwise. ThreadLimitScope checks
// with it, and so can a caller that holds a limit before making it current.
int checked_thread_limit(int limit);

// Makes `limit` (>= 1; std::invalid_argument otherwise) the calling thread's limit until the
// scope ends; the limit before it comes back then. Threads the work starts are its own and need
// none: they are given their counts.
class ThreadLimitScope {
 public:
  explicit ThreadLimitScope(int limit);
  ~ThreadLimitScope();
  ThreadLimitScope(const ThreadLimitScope&) = delete;
  ThreadLimitScope& operator=(const ThreadLimitScope&) = delete;

 private:
  int previous_;
};

}  // namespace livecanvas

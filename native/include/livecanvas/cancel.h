#pragma once
// Stopping long work early (Esc during a render). A caller makes a CancelFlag, makes it the
// current one of its thread for the duration of the work (CancelScope), and sets it from any
// thread; the loops that can take long (every tile loop of the drawing, the painterly, mosaic
// and stipple planners) check it between pieces of work and throw Cancelled. What they were
// making is then incomplete and must be dropped: the caller discards the frame.
#include <atomic>
#include <stdexcept>

namespace livecanvas {

struct Cancelled : std::runtime_error {
  Cancelled() : std::runtime_error("cancelled") {}
};

struct CancelFlag {
  std::atomic<bool> requested{false};
  void cancel() { requested.store(true, std::memory_order_relaxed); }
};

// The current thread's flag, or null (work started outside any scope is never cancelled).
const CancelFlag* current_cancel_flag();

// Makes `flag` the current one of this thread until the scope ends.
class CancelScope {
 public:
  explicit CancelScope(const CancelFlag* flag);
  ~CancelScope();
  CancelScope(const CancelScope&) = delete;
  CancelScope& operator=(const CancelScope&) = delete;

 private:
  const CancelFlag* previous_;
};

inline bool cancelled(const CancelFlag* flag) { return flag && flag->requested.load(std::memory_order_relaxed); }

// Throws Cancelled when the current thread's flag is set.
inline void throw_if_cancelled() {
  if (cancelled(current_cancel_flag())) throw Cancelled();
}

}  // namespace livecanvas

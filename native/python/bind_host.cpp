#include "bind.h"
#include "converters.h"

#include "livecanvas/draw_stamps.h"
#include "livecanvas/draw_strokes.h"
#include "livecanvas_host/keep_freed_memory.h"

namespace livecanvas::python {

namespace {

// The host allocator's state as the add-on shows it (keep_freed_memory.h).
py::dict freed_memory_dict(const FreedMemoryState& state) {
  py::dict d;
  d["active"] = state.active;
  d["arenas"] = state.arenas;
  d["allocator"] = state.allocator;
  d["detail"] = state.detail;
  return d;
}

}  // namespace

void bind_host(py::module_& m) {
  m.def("keep_freed_memory", [] { return freed_memory_dict(keep_freed_memory()); },
        "Keep the process's freed memory (jemalloc's arenas, or glibc malloc's heap) for reuse instead of handing it "
        "back to the OS, so that frame-sized buffers come back without page faults; takes in jemalloc arenas started "
        "since the last call. Returns {active, arenas, allocator, detail} (arenas: jemalloc's, 0 for glibc); changes "
        "nothing (active False, detail says why) where the allocator is neither jemalloc 5 nor glibc's malloc.");
  m.def("release_freed_memory", [] { return freed_memory_dict(release_freed_memory()); },
        "Undo keep_freed_memory and hand the kept pages back to the OS now.");
  m.def("freed_memory_state", [] { return freed_memory_dict(freed_memory_state()); },
        "The state keep_freed_memory / release_freed_memory left, changing nothing.");
  m.def("release_thread_buffers", [] {
        release_kept_stamps();
        release_kept_segments();
      }, "Give back the buffers the calling thread keeps between frames (prepared stamps, stroke segments).");
}

}  // namespace livecanvas::python

#pragma once
// The host process's freed memory kept for reuse while rendering, instead of handed back to
// the OS.
//
// Why: Blender on Linux allocates with jemalloc, configured to hand freed pages back to the OS
// within ~4 s (its background thread does so), and at once for "oversize" blocks (8 MB or
// more, which get an arena of their own); and where a reused block must read as zeros
// (calloc), jemalloc hands its pages back rather than clearing them. Pages handed back are
// faulted in again one 4 KB page at a time where they are next written. Every frame's render
// result is such a block, allocated afresh for each frame, as are numpy's per-frame
// temporaries, so every frame would pay those faults again. Kept pages are reused warm.
//
// How, with jemalloc's public mallctl interface, on every arena in use:
//   - arena.<i>.dirty_decay_ms = -1 (and arenas.dirty_decay_ms for arenas created later):
//     freed pages stay until released (jemalloc's eager purge of oversize blocks on free
//     happens only while decay is enabled);
//   - arena.<i>.extent_hooks = a copy of jemalloc's own default hooks (the same functions):
//     under hooks that are not its built-in table, jemalloc clears reused blocks with memset
//     instead of handing their pages back.
// Release puts both back and purges those arenas, so the kept pages go to the OS at once.
//
// Where the process allocates with glibc's malloc instead (the bpy module, a Blender built
// without jemalloc), a block of 32 MB or more gets an mmap of its own, unmapped on free, so
// the same faults come back every frame. There, with mallopt: M_MMAP_MAX = 0 (large blocks
// from the heap; a thread's heap too small for one still maps it) and M_TRIM_THRESHOLD =
// INT_MAX (freed memory at the heap's top is not handed back). Release puts glibc's defaults
// back and calls malloc_trim(0). Either mallopt also fixes glibc's self-adjusting mmap
// threshold where it stands, for the life of the process.
//
// What is kept is bounded by the process's peak use while active. Nothing here throws: where
// the allocator is neither (a preloaded one, a sanitizer's runtime, hooks someone else
// installed on a jemalloc arena), the calls change nothing there and say why.
#include <string>

namespace livecanvas {

struct FreedMemoryState {
  bool active = false;    // freed pages of `arenas` arenas are being kept
  int arenas = 0;         // jemalloc arenas kept (new ones are taken in at the next keep call)
  std::string allocator;  // e.g. "jemalloc 5.3.0-0-g54eaed1d8b56…"; empty if none was found
  std::string detail;     // what was done, or why nothing was
};

// Starts keeping freed memory, or takes in arenas created since the last call. Thread-safe.
FreedMemoryState keep_freed_memory();

// Restores jemalloc's own hooks and decay on the kept arenas and purges them, so the kept
// pages go back to the OS now. Idempotent; thread-safe; a no-op when nothing is kept.
FreedMemoryState release_freed_memory();

// The current state, changing nothing.
FreedMemoryState freed_memory_state();

}  // namespace livecanvas

#pragma once
// Large freed blocks of the host process kept for reuse, instead of handed back to the OS.
//
// Why: Blender on Linux allocates with jemalloc, which sends "oversize" blocks (8 MB or more
// by default) to an arena of their own and returns their pages to the OS as soon as they are
// freed; and where a reused block must read as zeros (calloc), it returns the pages too
// rather than clearing them. Every frame's render result is such a block (33 MB for a 1080p
// RGBA pass, 133 MB at 4K), allocated afresh for each frame, so every copy into it first
// takes a page fault per 4 KB page: on the development VM ~90 ms per pass and frame, about as
// long as drawing 100k stamps. Kept blocks are reused warm.
//
// How, with jemalloc's public mallctl interface, on the oversize arena only:
//   - arena.<i>.dirty_decay_ms = -1: freed oversize blocks are kept (jemalloc purges them
//     eagerly on free only while decay is enabled);
//   - arena.<i>.extent_hooks = a copy of that arena's own default hooks (the same functions):
//     jemalloc clears reused blocks with memset, not by returning pages, under hooks that are
//     not its built-in table.
// Release puts both back and purges the arena, handing the kept pages to the OS at once.
//
// Nothing here throws: where the process's allocator is not jemalloc 5 with an oversize
// arena (glibc malloc, a jemalloc configured without one, hooks someone else installed), the
// calls change nothing and say why.
#include <cstddef>
#include <string>

namespace livecanvas {

struct LargeBlockReuse {
  bool active = false;         // freed blocks of `threshold` bytes or more are being kept
  std::string allocator;       // e.g. "jemalloc 5.3.0-0-g54eaed1d8b56…"; empty if none found
  std::string detail;          // what was done, or why nothing was
  unsigned arena = 0;          // jemalloc's arena for oversize blocks (when found)
  std::size_t threshold = 0;   // its size threshold in bytes (when found)
};

// Starts keeping the oversize arena's freed blocks. Idempotent; thread-safe.
LargeBlockReuse keep_large_blocks();

// Restores jemalloc's own hooks and decay on that arena and purges it, so the kept pages go
// back to the OS now. Idempotent; thread-safe; a no-op when nothing is kept.
LargeBlockReuse release_large_blocks();

// The current state, changing nothing.
LargeBlockReuse large_block_reuse();

}  // namespace livecanvas

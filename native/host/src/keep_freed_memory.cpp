#include "livecanvas_host/keep_freed_memory.h"

#include <dlfcn.h>
#include <sys/types.h>
#if defined(__GLIBC__)
#include <gnu/libc-version.h>
#include <malloc.h>
#endif

#include <climits>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <string>

namespace livecanvas {

namespace {

// jemalloc's public entry points, looked up in the running process rather than linked: the
// library must load (and do nothing) where the allocator is something else.
using MallctlFn = int (*)(const char* name, void* old_value, std::size_t* old_size, void* new_value,
                          std::size_t new_size);
using MallocxFn = void* (*)(std::size_t size, int flags);
using DallocxFn = void (*)(void* ptr, int flags);

// jemalloc 5's extent_hooks_t: nine function pointers (alloc, dalloc, destroy, commit,
// decommit, purge_lazy, purge_forced, split, merge). Only copied, never called from here.
struct ExtentHooks {
  void* functions[9];
};

struct Jemalloc {
  MallctlFn mallctl = nullptr;
  MallocxFn mallocx = nullptr;
  DallocxFn dallocx = nullptr;
  std::string version;
};

// One copy serves every arena: they all start with the same built-in table. Static: jemalloc
// holds the pointer while memory is kept, and this library is never unloaded.
ExtentHooks same_hooks_elsewhere;
const ExtentHooks* builtin_table = nullptr;  // the table it copies

struct KeptArena {
  ExtentHooks* hooks;  // what it had: jemalloc's built-in table
  ssize_t dirty_decay_ms;
};

std::mutex state_mutex;  // guards everything below
FreedMemoryState state{false, 0, "", "nothing is kept yet (keep_freed_memory has not been called)"};
std::map<unsigned, KeptArena> kept;
bool default_decay_changed = false;
ssize_t original_default_decay_ms = 0;

template <typename T>
bool read_ctl(const Jemalloc& je, const std::string& name, T& value) {
  std::size_t size = sizeof(T);
  return je.mallctl(name.c_str(), &value, &size, nullptr, 0) == 0 && size == sizeof(T);
}

template <typename T>
bool write_ctl(const Jemalloc& je, const std::string& name, T value) {
  return je.mallctl(name.c_str(), nullptr, nullptr, &value, sizeof(T)) == 0;
}

// The jemalloc this process allocates with, or why there is none to tune. `version` is left
// empty when mallctl is missing: then the allocator is not jemalloc (or hides its symbols).
bool find_jemalloc(Jemalloc& je, std::string& why) {
  je.mallctl = reinterpret_cast<MallctlFn>(dlsym(RTLD_DEFAULT, "mallctl"));
  je.mallocx = reinterpret_cast<MallocxFn>(dlsym(RTLD_DEFAULT, "mallocx"));
  je.dallocx = reinterpret_cast<DallocxFn>(dlsym(RTLD_DEFAULT, "dallocx"));
  if (je.mallctl == nullptr || je.mallocx == nullptr || je.dallocx == nullptr) {
    why = "found no jemalloc to tune: mallctl and mallocx are not visible in this process (another allocator, or one linked in hidden)";
    return false;
  }
  const char* version = nullptr;
  if (!read_ctl(je, "version", version) || version == nullptr) {
    why = "mallctl(\"version\") failed, so the allocator is not a jemalloc this code knows";
    return false;
  }
  je.version = version;
  if (std::strncmp(version, "5.", 2) != 0) {
    why = "jemalloc " + je.version + " is not version 5, whose extent hooks this relies on";
    return false;
  }
  return true;
}

// jemalloc makes its arena for oversize blocks on the first one: make one (through its own
// mallocx) so that arena exists to be kept before the first frame needs it. Once is enough:
// the arena stays for the life of the process (keep runs every frame; state_mutex held).
void make_the_oversize_arena(const Jemalloc& je) {
  static bool made = false;
  if (made) return;
  made = true;
  std::size_t threshold = 0;
  if (!read_ctl(je, "opt.oversize_threshold", threshold) || threshold == 0) return;
  if (void* probe = je.mallocx(threshold, 0)) je.dallocx(probe, 0);
}

// Whether `hooks` is jemalloc's built-in table (it lies in jemalloc's own image), not hooks
// another library installed: those may find their own state from the table's address, which
// a copy would break.
bool is_builtin_table(const Jemalloc& je, const void* hooks) {
  Dl_info mine{}, theirs{};
  return dladdr(reinterpret_cast<void*>(je.mallctl), &mine) != 0 && dladdr(hooks, &theirs) != 0 &&
         mine.dli_fbase == theirs.dli_fbase;
}

std::string arena_ctl(unsigned arena, const char* leaf) {
  return "arena." + std::to_string(arena) + "." + leaf;
}

// glibc's malloc (the bpy module's, or a Blender built without jemalloc): whether it serves
// this process's malloc calls. Asked of glibc itself: a block allocated here must show in its
// own counters (mallinfo2), which a preloaded allocator or a sanitizer's runtime leaves alone.
// (Comparing symbol addresses cannot tell: in an executable built without PIE, `malloc` resolves
// to the executable's own stub.) `version` is glibc's; `why` is added to when it is not.
bool glibc_malloc_in_use(std::string& version, std::string& why) {
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 33))
  static const bool serves = [] {
    // Through a volatile pointer, so that the compiler cannot drop the malloc and free pair.
    void* (*volatile allocate)(std::size_t) = std::malloc;
    constexpr std::size_t kProbe = 1u << 20;
    const struct mallinfo2 before = mallinfo2();
    void* probe = allocate(kProbe);
    const struct mallinfo2 after = mallinfo2();
    std::free(probe);
    return probe != nullptr && after.uordblks + after.hblkhd >= before.uordblks + before.hblkhd + kProbe;
  }();
  if (serves) {
    version = gnu_get_libc_version();
    return true;
  }
  why += "; malloc is not glibc's either (another allocator, or a sanitizer's)";
#else
  why += "; not built against glibc 2.33 or newer either";
#endif
  (void)version;
  return false;
}

// glibc's defaults (malloc.c: DEFAULT_MMAP_MAX, DEFAULT_TRIM_THRESHOLD), put back on release.
constexpr int kGlibcMmapMax = 65536;
constexpr int kGlibcTrimThreshold = 128 * 1024;
bool glibc_kept = false;

// glibc hands a block of 32 MB or more (a 1080p RGBA float pass is 33 MB) to its own mmap, and
// munmaps it on free: each frame's passes fault in afresh. Keeping means taking such blocks
// from the heap instead (M_MMAP_MAX 0; a thread's heap too small for one still maps it) and
// not trimming what is freed at the heap's top (M_TRIM_THRESHOLD): the next frame's blocks
// come back warm, calloc clearing them with memset. Setting either one also fixes glibc's
// self-adjusting mmap threshold at the value it has reached, for the life of the process.
FreedMemoryState keep_glibc(const std::string& version) {
#if defined(__GLIBC__)
  if (!glibc_kept && mallopt(M_MMAP_MAX, 0) == 1 && mallopt(M_TRIM_THRESHOLD, INT_MAX) == 1) glibc_kept = true;
#endif
  return {glibc_kept, 0, "glibc " + version + " malloc",
          glibc_kept ? "freed memory of glibc's malloc is kept for reuse until released (large blocks from its heap, none trimmed)"
                     : "glibc's mallopt refused the settings that keep freed memory"};
}

FreedMemoryState release_glibc() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_MAX, kGlibcMmapMax);
  mallopt(M_TRIM_THRESHOLD, kGlibcTrimThreshold);
  malloc_trim(0);
#endif
  glibc_kept = false;
  FreedMemoryState released = state;
  released.active = false;
  released.detail = "released: glibc's malloc maps large blocks and trims its heap again, and was trimmed";
  return released;
}

}  // namespace

FreedMemoryState keep_freed_memory() {
  std::lock_guard<std::mutex> lock(state_mutex);
  Jemalloc je;
  std::string why;
  if (!find_jemalloc(je, why)) {
    std::string glibc_version;
    if (je.version.empty() && glibc_malloc_in_use(glibc_version, why)) {
      state = keep_glibc(glibc_version);
      return state;
    }
    state = {false, 0, je.version.empty() ? "" : "jemalloc " + je.version, why};
    return state;
  }
  make_the_oversize_arena(je);
  unsigned count = 0;
  if (!read_ctl(je, "arenas.narenas", count)) {
    state = {false, 0, "jemalloc " + je.version, "mallctl(\"arenas.narenas\") failed"};
    return state;
  }
  int foreign = 0;
  for (unsigned arena = 0; arena < count; ++arena) {
    if (kept.count(arena) != 0) continue;
    ssize_t decay = 0;
    ExtentHooks* hooks = nullptr;
    // Arenas jemalloc has not started yet answer neither; the next call takes them in.
    if (!read_ctl(je, arena_ctl(arena, "dirty_decay_ms"), decay)) continue;
    if (!read_ctl(je, arena_ctl(arena, "extent_hooks"), hooks) || hooks == nullptr) continue;
    if (builtin_table == nullptr && is_builtin_table(je, hooks)) {
      same_hooks_elsewhere = *hooks;
      builtin_table = hooks;
    }
    if (hooks != builtin_table) {
      ++foreign;
      continue;
    }
    if (!write_ctl(je, arena_ctl(arena, "dirty_decay_ms"), ssize_t(-1))) continue;
    if (!write_ctl(je, arena_ctl(arena, "extent_hooks"), &same_hooks_elsewhere)) {
      write_ctl(je, arena_ctl(arena, "dirty_decay_ms"), decay);
      continue;
    }
    // An arena started while memory was kept took the never-decay default from us: what it
    // should go back to is the default from before.
    kept[arena] = {hooks, decay == -1 && default_decay_changed ? original_default_decay_ms : decay};
  }
  if (!default_decay_changed && read_ctl(je, "arenas.dirty_decay_ms", original_default_decay_ms) &&
      write_ctl(je, "arenas.dirty_decay_ms", ssize_t(-1))) {
    default_decay_changed = true;
  }
  state.active = !kept.empty();
  state.arenas = static_cast<int>(kept.size());
  state.allocator = "jemalloc " + je.version;
  state.detail = state.active ? "freed memory of " + std::to_string(kept.size()) +
                                    " jemalloc arenas is kept for reuse until released"
                              : "no jemalloc arena could be kept";
  if (foreign > 0) state.detail += "; " + std::to_string(foreign) + " arenas have hooks someone else installed, left alone";
  return state;
}

FreedMemoryState release_freed_memory() {
  std::lock_guard<std::mutex> lock(state_mutex);
  if (glibc_kept) {
    state = release_glibc();
    return state;
  }
  if (!state.active && !default_decay_changed) return state;
  Jemalloc je;
  std::string why;
  if (!find_jemalloc(je, why)) {  // cannot happen once active: the allocator does not change
    state.detail = why;
    return state;
  }
  for (const auto& [arena, was] : kept) {
    write_ctl(je, arena_ctl(arena, "extent_hooks"), was.hooks);
    write_ctl(je, arena_ctl(arena, "dirty_decay_ms"), was.dirty_decay_ms);
    je.mallctl(arena_ctl(arena, "purge").c_str(), nullptr, nullptr, nullptr, 0);
  }
  if (default_decay_changed) {
    write_ctl(je, "arenas.dirty_decay_ms", original_default_decay_ms);
    default_decay_changed = false;
    // Arenas started since the last keep call took the never-decay default: give them the
    // original one (and purge them) too.
    unsigned count = 0;
    read_ctl(je, "arenas.narenas", count);
    for (unsigned arena = 0; arena < count; ++arena) {
      ssize_t decay = 0;
      if (kept.count(arena) != 0 || !read_ctl(je, arena_ctl(arena, "dirty_decay_ms"), decay) || decay != -1) continue;
      write_ctl(je, arena_ctl(arena, "dirty_decay_ms"), original_default_decay_ms);
      je.mallctl(arena_ctl(arena, "purge").c_str(), nullptr, nullptr, nullptr, 0);
    }
  }
  state.detail = "released: " + std::to_string(kept.size()) +
                 " arenas have jemalloc's own hooks and decay again, and were purged";
  kept.clear();
  state.active = false;
  state.arenas = 0;
  return state;
}

FreedMemoryState freed_memory_state() {
  std::lock_guard<std::mutex> lock(state_mutex);
  return state;
}

}  // namespace livecanvas

#include "livecanvas/reuse_large_blocks.h"

#include <dlfcn.h>
#include <sys/types.h>

#include <cstring>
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

std::mutex state_mutex;
LargeBlockReuse state{false, "", "keep_large_blocks has not been called", 0, 0};  // guarded by state_mutex
ExtentHooks* original_hooks = nullptr;
ssize_t original_dirty_decay_ms = 0;
// The copy jemalloc points at while blocks are kept. Static: jemalloc may hold the pointer
// for the life of the process, and this library is never unloaded.
ExtentHooks same_hooks_elsewhere;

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
    why = "the process does not allocate with jemalloc (no mallctl/mallocx found), so there is nothing to tune";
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

// The arena jemalloc gives blocks of `threshold` bytes: allocated once through jemalloc's own
// mallocx (so the pointer is certainly jemalloc's) and looked up.
bool find_oversize_arena(const Jemalloc& je, std::size_t threshold, unsigned& arena) {
  void* probe = je.mallocx(threshold, 0);
  if (probe == nullptr) return false;
  std::size_t size = sizeof(arena);
  const bool found = je.mallctl("arenas.lookup", &arena, &size, &probe, sizeof(probe)) == 0;
  je.dallocx(probe, 0);
  return found;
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

}  // namespace

LargeBlockReuse keep_large_blocks() {
  std::lock_guard<std::mutex> lock(state_mutex);
  if (state.active) return state;
  Jemalloc je;
  LargeBlockReuse now;
  if (!find_jemalloc(je, now.detail)) {
    now.allocator = je.version.empty() ? "" : "jemalloc " + je.version;
    return state = now;
  }
  now.allocator = "jemalloc " + je.version;
  std::size_t threshold = 0;
  if (!read_ctl(je, "opt.oversize_threshold", threshold) || threshold == 0) {
    now.detail = "this jemalloc has no arena of its own for oversize blocks (opt.oversize_threshold 0 or absent)";
    return state = now;
  }
  unsigned arena = 0;
  if (!find_oversize_arena(je, threshold, arena)) {
    now.detail = "could not find the arena of a " + std::to_string(threshold) + "-byte block (arenas.lookup)";
    return state = now;
  }
  now.threshold = threshold;
  now.arena = arena;
  ExtentHooks* hooks = nullptr;
  if (!read_ctl(je, arena_ctl(arena, "extent_hooks"), hooks) || hooks == nullptr) {
    now.detail = "could not read the oversize arena's extent hooks";
    return state = now;
  }
  if (!is_builtin_table(je, hooks)) {
    now.detail = "the oversize arena has extent hooks installed by someone else; left alone";
    return state = now;
  }
  ssize_t decay = 0;
  if (!read_ctl(je, arena_ctl(arena, "dirty_decay_ms"), decay)) {
    now.detail = "could not read the oversize arena's dirty_decay_ms";
    return state = now;
  }
  same_hooks_elsewhere = *hooks;
  if (!write_ctl(je, arena_ctl(arena, "dirty_decay_ms"), ssize_t(-1))) {
    now.detail = "could not set the oversize arena's dirty_decay_ms";
    return state = now;
  }
  if (!write_ctl(je, arena_ctl(arena, "extent_hooks"), &same_hooks_elsewhere)) {
    write_ctl(je, arena_ctl(arena, "dirty_decay_ms"), decay);
    now.detail = "could not set the oversize arena's extent hooks";
    return state = now;
  }
  original_hooks = hooks;
  original_dirty_decay_ms = decay;
  now.active = true;
  now.detail = "freed blocks of " + std::to_string(threshold) + " bytes or more (arena " + std::to_string(arena) +
               ") are kept for reuse until released";
  return state = now;
}

LargeBlockReuse release_large_blocks() {
  std::lock_guard<std::mutex> lock(state_mutex);
  if (!state.active) return state;
  Jemalloc je;
  std::string why;
  if (!find_jemalloc(je, why)) {  // cannot happen once active: the allocator does not change
    state.detail = why;
    return state;
  }
  const unsigned arena = state.arena;
  write_ctl(je, arena_ctl(arena, "extent_hooks"), original_hooks);
  write_ctl(je, arena_ctl(arena, "dirty_decay_ms"), original_dirty_decay_ms);
  je.mallctl(arena_ctl(arena, "purge").c_str(), nullptr, nullptr, nullptr, 0);
  state.active = false;
  state.detail = "released: arena " + std::to_string(arena) + " has jemalloc's own hooks and decay again, purged";
  return state;
}

LargeBlockReuse large_block_reuse() {
  std::lock_guard<std::mutex> lock(state_mutex);
  return state;
}

}  // namespace livecanvas

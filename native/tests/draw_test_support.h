#pragma once
// What the drawing tests share: a frame they own, settings with a thread count, and random
// numbers that are the same with every standard library.
#include "livecanvas/composite_faces.h"
#include "livecanvas/deterministic_random.h"
#include "livecanvas/draw_dots.h"

#include <malloc.h>
#include <unistd.h>

#include <cstddef>
#include <cstdio>
#include <vector>

namespace livecanvas::test {

// Bytes the process's malloc has handed out and not had back (glibc's count, where the
// tests run without a sanitizer): to see a kept buffer go back.
inline std::size_t heap_in_use() {
  const struct mallinfo2 info = mallinfo2();
  return info.uordblks + info.hblkhd;
}

// Bytes of address space the process has mapped (/proc/self/statm's first field): blocks the
// draw calls keep outside malloc (stamps on huge pages) show here, and go when unmapped.
inline std::size_t mapped_bytes() {
  std::size_t pages = 0;
  if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%zu", &pages) != 1) pages = 0;
    std::fclose(f);
  }
  return pages * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

// The sanitizers' allocators keep freed memory in quarantine, and glibc's counts do not
// see them.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kPlainMalloc = false;
#else
constexpr bool kPlainMalloc = true;
#endif

// A premultiplied float RGBA frame, row 0 at the bottom.
struct Image {
  int w, h;
  std::vector<float> px;
  Image(int w_, int h_, float fill = 0.0f) : w(w_), h(h_), px(static_cast<std::size_t>(w_) * h_ * 4, fill) {}
  Frame frame() { return Frame{w, h, px.data()}; }
  float* at(int i, int j) { return &px[(static_cast<std::size_t>(j) * w + i) * 4]; }
  const float* at(int i, int j) const { return &px[(static_cast<std::size_t>(j) * w + i) * 4]; }
  float alpha(int i, int j) const { return at(i, j)[3]; }
  // Sum of channel c over the frame.
  double total(int c) const {
    double s = 0.0;
    for (std::size_t k = static_cast<std::size_t>(c); k < px.size(); k += 4) s += px[k];
    return s;
  }
  double total_alpha() const { return total(3); }
  double column_alpha(int i) const {
    double s = 0.0;
    for (int j = 0; j < h; ++j) s += alpha(i, j);
    return s;
  }
};

inline DrawSettings threads(int n) {
  DrawSettings s;
  s.threads = n;
  return s;
}

using Rng = DeterministicRandom;

}  // namespace livecanvas::test

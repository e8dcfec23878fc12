#pragma once
// Internal, shared by the draw_*.cpp files and composite_over.cpp: the frame is cut into
// kTile × kTile tiles, primitives are binned by tile in input order, and each tile is done
// wholly by one thread, so that every pixel sees the same primitives in the same order with
// the same arithmetic whatever the thread count. Header-inline where it runs per pixel.
#include "livecanvas/composite_faces.h"
#include "livecanvas/draw_dots.h"  // DrawSettings

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <functional>
#include <iterator>
#include <vector>

namespace livecanvas {
namespace draw_detail {

constexpr int kTile = 64;  // tile side in pixels

// Throws std::invalid_argument unless the frame has pixels and at most 32768 per side.
void check_frame(const Frame& frame);

// threads_for(settings.threads) (thread_limit.h): all cores for 0, within the caller's limit.
int thread_count(const DrawSettings& settings);

// Primitives binned by tile, in primitive order: tile t lists items[first[t] .. first[t+1]).
struct TileBins {
  std::vector<std::size_t> first;
  std::vector<int> items;
};

// The side × side tiles of a width × height frame (side > 0: kTile unless a caller's
// primitives want another).
struct TileGrid {
  int width, height, side, tiles_x, tiles_y;
  TileGrid(int w, int h, int tile_side = kTile)
      : width(w), height(h), side(tile_side), tiles_x((w + side - 1) / side), tiles_y((h + side - 1) / side) {}
  int count() const { return tiles_x * tiles_y; }
  // Inclusive pixel bounds of tile t.
  void bounds(int t, int& x0, int& x1, int& y0, int& y1) const {
    x0 = (t % tiles_x) * side;
    y0 = (t / tiles_x) * side;
    x1 = std::min(x0 + side, width) - 1;
    y1 = std::min(y0 + side, height) - 1;
  }
};

// Runs work(c) for c = 0 … chunks−1 on up to `threads` threads (this one included; fewer if
// threads cannot be started: running out of them is no error, the others take the chunks).
// Which thread does a chunk must not change what it computes. Once the calling thread's cancel
// flag is set (cancel.h) no chunk starts, and Cancelled is thrown. Once work throws (bad_alloc
// in a chunk's own buffers, say), no chunk starts, and that exception is thrown here after
// every thread has finished; the chunks' results are then incomplete.
void parallel_chunks(int chunks, int threads, const std::function<void(int)>& work);

// How many runs of `chunk` indices (chunk > 0) cover the indices 0 … count−1.
inline int chunk_count(std::size_t count, std::size_t chunk) { return static_cast<int>((count + chunk - 1) / chunk); }

// The chunk that cuts `count` indices into about four runs a thread (threads >= 1), so that a run
// slower than the others leaves no thread idle for long; at least `shortest` (>= 1) indices.
inline std::size_t four_runs_a_thread(std::size_t count, int threads, std::size_t shortest) {
  const std::size_t runs = 4 * static_cast<std::size_t>(threads);
  return std::max(shortest, (count + runs - 1) / runs);
}

// Cuts the indices 0 … count−1 into runs of `chunk` (chunk > 0) and runs work(c, begin, end)
// for each run c = [begin, end) through parallel_chunks: a run's results kept in its own slot
// c and combined in run order afterwards depend on no thread count.
template <class Work>
void parallel_ranges(std::size_t count, std::size_t chunk, int threads, const Work& work) {
  parallel_chunks(chunk_count(count, chunk), threads, [&](int c) {
    const std::size_t begin = static_cast<std::size_t>(c) * chunk;
    work(c, begin, std::min(count, begin + chunk));
  });
}

// Runs work(begin, end, list) for the runs of parallel_ranges, each run appending what it finds
// to its own list, and returns the lists in run order: read in that order, they give the same
// sequence whatever the thread count.
template <class T, class Work>
std::vector<std::vector<T>> parallel_lists(std::size_t count, std::size_t chunk, int threads, const Work& work) {
  std::vector<std::vector<T>> lists(static_cast<std::size_t>(chunk_count(count, chunk)));
  parallel_ranges(count, chunk, threads, [&](int c, std::size_t begin, std::size_t end) {
    work(begin, end, lists[static_cast<std::size_t>(c)]);
  });
  return lists;
}

// How many items the lists hold together.
template <class T>
std::size_t total_size(const std::vector<std::vector<T>>& lists) {
  std::size_t total = 0;
  for (const auto& list : lists) total += list.size();
  return total;
}

// The lists joined in order into one.
template <class T>
std::vector<T> joined(std::vector<std::vector<T>>&& lists) {
  std::vector<T> all;
  all.reserve(total_size(lists));
  for (auto& list : lists) {
    // Moved, not copied: items such as planned strokes own their own vectors.
    all.insert(all.end(), std::make_move_iterator(list.begin()), std::make_move_iterator(list.end()));
    std::vector<T>().swap(list);
  }
  return all;
}

// Bins primitives 0 … count−1 into `tiles` tiles on up to `threads` threads: visit(k, add)
// must call add(t) for each tile t that primitive k touches, the same way each time (it is
// called twice: to count, then to fill, so that the lists are allocated once), and may run on
// any thread. Runs of primitives are counted and filled in parallel, each into its own place,
// so every tile lists its primitives in primitive order whatever the thread count.
template <class Visit>
TileBins bin_by_tile(int tiles, std::size_t count, int threads, const Visit& visit) {
  const std::size_t T = static_cast<std::size_t>(tiles);
  // A run per thread or so, and at most 4M (run, tile) counters (32 MB) for huge frames.
  const std::size_t runs_wanted = std::min<std::size_t>(static_cast<std::size_t>(std::max(1, 2 * threads)),
                                                        std::max<std::size_t>(1, (std::size_t{1} << 22) / std::max<std::size_t>(T, 1)));
  const std::size_t chunk = std::max<std::size_t>(16384, (count + runs_wanted - 1) / runs_wanted);
  const int runs = chunk_count(count, chunk);
  // at[r·T + t]: how many of run r's primitives touch tile t; then where the first goes.
  std::vector<std::size_t> at(static_cast<std::size_t>(runs) * T, 0);
  parallel_ranges(count, chunk, threads, [&](int r, std::size_t begin, std::size_t end) {
    std::size_t* mine = at.data() + static_cast<std::size_t>(r) * T;
    for (std::size_t k = begin; k < end; ++k) visit(k, [&](int t) { ++mine[t]; });
  });
  TileBins bins;
  bins.first.assign(T + 1, 0);
  std::size_t total = 0;
  for (std::size_t t = 0; t < T; ++t) {
    bins.first[t] = total;
    for (std::size_t r = 0; r < static_cast<std::size_t>(runs); ++r) {
      std::size_t& slot = at[r * T + t];
      const std::size_t n = slot;
      slot = total;
      total += n;
    }
  }
  bins.first[T] = total;
  bins.items.resize(total);
  parallel_ranges(count, chunk, threads, [&](int r, std::size_t begin, std::size_t end) {
    std::size_t* mine = at.data() + static_cast<std::size_t>(r) * T;
    for (std::size_t k = begin; k < end; ++k) visit(k, [&](int t) { bins.items[mine[t]++] = static_cast<int>(k); });
  });
  return bins;
}

// Bins primitives by the tiles their pixel box touches, on up to `threads` threads: each has
// int members x0, x1, y0, y1 (inclusive, clipped to the frame); one with x0 > x1 is empty and
// in no tile.
template <class Primitive>
TileBins bin_by_box(const TileGrid& grid, const Primitive* primitives, std::size_t count, int threads) {
  return bin_by_tile(grid.count(), count, threads, [&](std::size_t k, auto&& add) {
    const Primitive& p = primitives[k];
    if (p.x0 > p.x1) return;
    for (int ty = p.y0 / grid.side; ty <= p.y1 / grid.side; ++ty)
      for (int tx = p.x0 / grid.side; tx <= p.x1 / grid.side; ++tx) add(ty * grid.tiles_x + tx);
  });
}

// Runs work(t) once for every tile t whose bin is not empty (every tile where every_tile
// says), on up to `threads` threads (fewer if threads cannot be started); each tile is done
// wholly by one thread. What work throws is thrown here, as parallel_chunks does.
void run_tiles(const TileBins& bins, int threads, const std::function<void(int)>& work, bool every_tile = false);

// Sets the tile's pixels to 0 (transparent).
inline void clear_tile(const Frame& frame, int tx0, int tx1, int ty0, int ty1) {
  const std::size_t bytes = static_cast<std::size_t>(tx1 - tx0 + 1) * 4 * sizeof(float);
  for (int j = ty0; j <= ty1; ++j) std::memset(frame.rgba + (static_cast<std::size_t>(j) * frame.width + tx0) * 4, 0, bytes);
}

// Sets every pixel of the frame to 0: a blank frame's draw call with nothing to draw.
inline void clear_frame(const Frame& frame) {
  std::memset(frame.rgba, 0, static_cast<std::size_t>(frame.width) * static_cast<std::size_t>(frame.height) * 4 * sizeof(float));
}

// Asks for the tile's pixels to be brought into cache: a tile's rows lie far apart in the
// frame, and waiting for them one miss at a time costs more than the drawing.
inline void prefetch_tile(const Frame& frame, int tx0, int tx1, int ty0, int ty1) {
#if defined(__GNUC__)
  for (int j = ty0; j <= ty1; ++j) {
    const char* p = reinterpret_cast<const char*>(frame.rgba + (static_cast<std::size_t>(j) * frame.width + tx0) * 4);
    const char* end = reinterpret_cast<const char*>(frame.rgba + (static_cast<std::size_t>(j) * frame.width + tx1 + 1) * 4);
    for (; p < end; p += 64) __builtin_prefetch(p, 1, 3);
  }
#else
  (void)frame, (void)tx0, (void)tx1, (void)ty0, (void)ty1;
#endif
}

// A tile made ready for its thread to draw in: on a blank frame (the draw calls' `blank`, see
// draw_stamps.h) cleared, which brings it into that core's cache; else prefetched.
inline void ready_tile(const Frame& frame, int tx0, int tx1, int ty0, int ty1, bool blank) {
  if (blank)
    clear_tile(frame, tx0, tx1, ty0, ty1);
  else
    prefetch_tile(frame, tx0, tx1, ty0, ty1);
}

// The draw calls' tile loop: runs draw(t, x0, x1, y0, y1) for every tile t of the grid whose
// bin is not empty, with its inclusive pixel bounds, after making the tile ready (ready_tile)
// in the thread that draws it. On a blank frame every tile is visited, so that those nothing
// reaches are cleared too. What draw throws is thrown here, as parallel_chunks does.
template <class Draw>
void draw_tiles(const Frame& frame, const TileGrid& grid, const TileBins& bins, int threads, bool blank, const Draw& draw) {
  run_tiles(bins, threads, [&](int t) {
    int x0, x1, y0, y1;
    grid.bounds(t, x0, x1, y0, y1);
    ready_tile(frame, x0, x1, y0, y1, blank);
    draw(t, x0, x1, y0, y1);
  }, blank);
}

// A draw call that found nothing to draw: a blank frame is cleared (it promised a transparent
// frame whatever it held), any other is left as it is.
inline void nothing_to_draw(const Frame& frame, bool blank) {
  if (blank) clear_frame(frame);
}

// Premultiplied "over" of colour src at coverage cov onto one pixel.
inline void over(float* dst, const float* src, float cov) {
  const float keep = 1.0f - src[3] * cov;
  // Spelled out so that the compiler can do the four channels at once.
  const float r = src[0] * cov + dst[0] * keep, g = src[1] * cov + dst[1] * keep;
  const float b = src[2] * cov + dst[2] * keep, a = src[3] * cov + dst[3] * keep;
  dst[0] = r;
  dst[1] = g;
  dst[2] = b;
  dst[3] = a;
}

}  // namespace draw_detail
}  // namespace livecanvas

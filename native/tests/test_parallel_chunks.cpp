// The library's thread pool: what a chunk of parallel work throws reaches the caller, after
// every thread has finished, instead of ending the process (an exception leaving a std::thread
// calls std::terminate, which would take Blender down with it).
#include "parallel_tiles.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

using namespace livecanvas;

TEST(ParallelChunks, WhatAChunkThrowsReachesTheCallerAfterEveryThreadFinished) {
  for (const int threads : {1, 2, 4, 16}) {
    std::atomic<int> running{0}, started{0};
    try {
      draw_detail::parallel_chunks(200, threads, [&](int c) {
        running.fetch_add(1);
        started.fetch_add(1);
        std::this_thread::sleep_for(std::chrono::microseconds(200));
        running.fetch_sub(1);
        if (c == 7) throw std::runtime_error("chunk 7 failed");
      });
      ADD_FAILURE() << "no exception on " << threads << " threads";
    } catch (const std::runtime_error& error) {
      EXPECT_EQ(std::string(error.what()), "chunk 7 failed") << threads;
    }
    EXPECT_EQ(running.load(), 0) << threads << " threads: a chunk still ran after the call returned";
    EXPECT_LT(started.load(), 200) << threads << " threads: chunks kept starting after the failure";
    if (threads == 1) EXPECT_EQ(started.load(), 8);  // chunks 0 … 7 on the calling thread, then none
  }
}

TEST(ParallelChunks, WorkThatDoesNotThrowRunsEveryChunkOnce) {
  std::vector<std::atomic<int>> runs(300);
  draw_detail::parallel_chunks(300, 4, [&](int c) { runs[static_cast<std::size_t>(c)].fetch_add(1); });
  for (const auto& r : runs) EXPECT_EQ(r.load(), 1);
}

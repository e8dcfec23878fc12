add_executable(livecanvas_tests
  test_validate_region.cpp
  test_mesh_region.cpp
  test_region_boolean.cpp
  test_trace_alpha_contours.cpp
  test_composite_faces.cpp
  test_deformers.cpp
  test_particles.cpp
  test_weighted_voronoi_stipples.cpp
  test_draw_dots_lines.cpp
  test_draw_stamps.cpp
  test_draw_strokes.cpp
  test_painterly_strokes.cpp
  test_mosaic_tiles.cpp
  test_keep_freed_memory.cpp
)
target_link_libraries(livecanvas_tests PRIVATE livecanvas_core GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(livecanvas_tests)

# The freed-memory tests again with jemalloc preloaded (the allocator Blender runs with on
# Debian): the plain run above checks the "not jemalloc" answer, this one the reuse itself.
# Not under the sanitizers, whose runtime must own malloc.
find_library(LIVECANVAS_JEMALLOC NAMES libjemalloc.so.2 jemalloc)
if(LIVECANVAS_JEMALLOC AND NOT CMAKE_CXX_FLAGS MATCHES "fsanitize")
  add_test(NAME KeepFreedMemoryUnderJemalloc COMMAND livecanvas_tests --gtest_filter=KeepFreedMemory.*)
  set_tests_properties(KeepFreedMemoryUnderJemalloc PROPERTIES
    ENVIRONMENT "LD_PRELOAD=${LIVECANVAS_JEMALLOC};LIVECANVAS_EXPECT_JEMALLOC=1")
elseif(NOT LIVECANVAS_JEMALLOC)
  message(STATUS "libjemalloc.so.2 not found: KeepFreedMemoryUnderJemalloc is not registered")
endif()

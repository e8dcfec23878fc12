# Tuning of the host process's allocator (Blender's jemalloc), apart from the library: it is
# about the process the module is loaded into, not about drawing, and only the Python module
# links it.
add_library(livecanvas_host STATIC src/keep_freed_memory.cpp)
target_include_directories(livecanvas_host PUBLIC include)
# ${CMAKE_DL_LIBS}: the host's jemalloc is found with dlsym.
target_link_libraries(livecanvas_host PRIVATE ${CMAKE_DL_LIBS})
target_compile_options(livecanvas_host PRIVATE -Wall -Wextra)

if(LIVECANVAS_BUILD_TESTS)
  add_executable(livecanvas_host_tests tests/test_keep_freed_memory.cpp)
  target_link_libraries(livecanvas_host_tests PRIVATE livecanvas_host GTest::gtest_main ${CMAKE_DL_LIBS} Threads::Threads)
  include(GoogleTest)
  gtest_discover_tests(livecanvas_host_tests)

  # The freed-memory tests again with jemalloc preloaded (the allocator Blender runs with on
  # Debian): the plain run above checks the "not jemalloc" answer, this one the reuse itself.
  # Not under the sanitizers, whose runtime must own malloc.
  find_library(LIVECANVAS_JEMALLOC NAMES libjemalloc.so.2 jemalloc)
  if(LIVECANVAS_JEMALLOC AND NOT CMAKE_CXX_FLAGS MATCHES "fsanitize")
    add_test(NAME KeepFreedMemoryUnderJemalloc COMMAND livecanvas_host_tests --gtest_filter=KeepFreedMemory.*)
    set_tests_properties(KeepFreedMemoryUnderJemalloc PROPERTIES
      ENVIRONMENT "LD_PRELOAD=${LIVECANVAS_JEMALLOC};LIVECANVAS_EXPECT_JEMALLOC=1")
  elseif(NOT LIVECANVAS_JEMALLOC)
    message(STATUS "libjemalloc.so.2 not found: KeepFreedMemoryUnderJemalloc is not registered")
  endif()
endif()

cmake_minimum_required(VERSION 3.18)
# The one release number, shared by the native module and the add-on (cmake/addon.cmake).
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/VERSION" LIVECANVAS_VERSION LIMIT_COUNT 1)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/VERSION")
project(livecanvas VERSION ${LIVECANVAS_VERSION} LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)  # CGAL is far too slow unoptimised
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(LIVECANVAS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LIVECANVAS_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(LIVECANVAS_BUILD_PYTHON "Build the Python module and the add-on" ON)
option(LIVECANVAS_BUILD_FUZZ "Build the libFuzzer harnesses (clang, with the sanitizers in CMAKE_CXX_FLAGS)" OFF)
# The Python version of the Blender the add-on is for; the Makefile asks Blender itself.
set(LIVECANVAS_PYTHON_VERSION "3.11" CACHE STRING "Python version of the target Blender")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)

if(LIVECANVAS_BUILD_TESTS)
  enable_testing()  # here, so that ctest runs from the build root
endif()
add_subdirectory(native)

if(LIVECANVAS_BUILD_PYTHON)
  include(cmake/addon.cmake)
endif()

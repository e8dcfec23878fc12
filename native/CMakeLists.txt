# The native library: no Blender and no Python headers here (bindings live in python/).
add_library(livecanvas_core STATIC
  src/cancel.cpp
  src/thread_limit.cpp
  src/region.cpp
  src/validate_region.cpp
  src/oriented_region.cpp
  src/resample_loop.cpp
  src/clip_segment.cpp
  src/constrained_triangles_inside.cpp
  src/random_points_in_region.cpp
  src/lloyd_relax_in_region.cpp
  src/mesh_region.cpp
  src/triangle_quality.cpp
  src/inverted_triangles.cpp
  src/region_boolean.cpp
  src/filled_region.cpp
  src/intelligent_scissors.cpp
  src/trace_alpha_contours.cpp
  src/composite_faces.cpp
  src/check_mesh.cpp
  src/handles.cpp
  src/arap.cpp
  src/thin_plate_spline.cpp
  src/feature_warp.cpp
  src/deformer.cpp
  src/particles.cpp
  src/carried_stamps.cpp
  src/weighted_voronoi_stipples.cpp
  src/parallel_tiles.cpp
  src/draw_dots.cpp
  src/draw_lines.cpp
  src/draw_stamps.cpp
  src/composite_over.cpp
  src/load_texture.cpp
  src/draw_strokes.cpp
  src/smooth_strokes.cpp
  src/bilinear_samples.cpp
  src/box_gaussian_blur.cpp
  src/painterly_strokes.cpp
  src/mosaic_tiles.cpp
)
target_include_directories(livecanvas_core PUBLIC include PRIVATE src)
# OpenImageIO through pkg-config: Debian's CMake package for it insists on command-line tools
# (openimageio-tools) that the library does not need.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(Threads REQUIRED)
target_link_libraries(livecanvas_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE CGAL::CGAL PkgConfig::OIIO)
target_compile_options(livecanvas_core PRIVATE -Wall -Wextra)

if(LIVECANVAS_BUILD_TESTS)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
add_subdirectory(host)
if(LIVECANVAS_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
if(LIVECANVAS_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# The native library: no Blender and no Python headers here (bindings live in python/).
add_library(livecanvas_core STATIC
  src/region.cpp
  src/validate_region.cpp
  src/oriented_region.cpp
  src/resample_loop.cpp
  src/constrained_triangles_inside.cpp
  src/random_points_in_region.cpp
  src/lloyd_relax_in_region.cpp
  src/mesh_region.cpp
  src/triangle_quality.cpp
  src/region_boolean.cpp
  src/trace_alpha_contours.cpp
  src/composite_faces.cpp
  src/handles.cpp
  src/arap.cpp
  src/thin_plate_spline.cpp
  src/feature_warp.cpp
  src/deformer.cpp
  src/particles.cpp
  src/weighted_voronoi_stipples.cpp
  src/draw_dots.cpp
  src/draw_lines.cpp
)
target_include_directories(livecanvas_core PUBLIC include PRIVATE src)
target_link_libraries(livecanvas_core PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL)
target_compile_options(livecanvas_core PRIVATE -Wall -Wextra)

if(LIVECANVAS_BUILD_TESTS)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(LIVECANVAS_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

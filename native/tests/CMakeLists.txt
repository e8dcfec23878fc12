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
)
target_link_libraries(livecanvas_tests PRIVATE livecanvas_core GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(livecanvas_tests)


add_executable(livecanvas_tests
  test_validate_region.cpp
  test_mesh_region.cpp
  test_region_boolean.cpp
  test_filled_region.cpp
  test_intelligent_scissors.cpp
  test_trace_alpha_contours.cpp
  test_composite_faces.cpp
  test_deformers.cpp
  test_particles.cpp
  test_carried_stamps.cpp
  test_cancel.cpp
  test_parallel_chunks.cpp
  test_weighted_voronoi_stipples.cpp
  test_draw_dots_lines.cpp
  test_blank_frames.cpp
  test_draw_stamps.cpp
  test_draw_strokes.cpp
  test_painterly_strokes.cpp
  test_box_gaussian_blur.cpp
  test_bilinear_samples.cpp
  test_mosaic_tiles.cpp
  test_points.cpp
  test_region.cpp
  test_oriented_region.cpp
  test_resample_loop.cpp
  test_triangle_quality.cpp
  test_random_points_in_region.cpp
  test_lloyd_relax_in_region.cpp
  test_handles.cpp
  test_thin_plate_spline.cpp
  test_feature_warp.cpp
  test_arap.cpp
  test_inverted_triangles.cpp
  test_arap_fold_free.cpp
  test_deterministic_random.cpp
  test_composite_over.cpp
  test_load_texture.cpp
)
# OpenImageIO: test_load_texture writes its own image files.
target_link_libraries(livecanvas_tests PRIVATE livecanvas_core GTest::gtest_main PkgConfig::OIIO)
# test_parallel_chunks tests the library's own thread pool (src/parallel_tiles.h), not public API.
target_include_directories(livecanvas_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
include(GoogleTest)
gtest_discover_tests(livecanvas_tests)


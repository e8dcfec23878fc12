add_executable(livecanvas_bench bench_mesh_region.cpp bench_lloyd_vs_cgal.cpp bench_deformers.cpp bench_particles.cpp bench_stipple.cpp bench_stamps.cpp
               bench_strokes.cpp bench_scissors.cpp bench_faces.cpp)
target_link_libraries(livecanvas_bench PRIVATE livecanvas_core CGAL::CGAL benchmark::benchmark)
# The stamp and faces benchmarks' peer: Cairo drawing the same stamps and triangles.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
target_link_libraries(livecanvas_bench PRIVATE PkgConfig::CAIRO)

add_executable(livecanvas_bench bench_mesh_region.cpp bench_lloyd_vs_cgal.cpp bench_deformers.cpp bench_particles.cpp bench_stipple.cpp)
target_link_libraries(livecanvas_bench PRIVATE livecanvas_core CGAL::CGAL benchmark::benchmark)

# libFuzzer harnesses, one per group of native entry points that take user data. Built by
# `make fuzz-build` with clang and AddressSanitizer + UndefinedBehaviorSanitizer (the whole
# core library too, see the Makefile); run by scripts/run_fuzz.py.
foreach(harness fuzz_regions fuzz_draw_calls fuzz_images fuzz_meshes fuzz_textures)
  add_executable(${harness} ${harness}.cpp)
  target_link_libraries(${harness} PRIVATE livecanvas_core)
  target_link_options(${harness} PRIVATE -fsanitize=fuzzer)
endforeach()
# Textures go through third-party readers that may ask for tens of gigabytes on a damaged file:
# there a failed allocation must throw, as in a real process (see throwing_new.cpp).
target_sources(fuzz_textures PRIVATE throwing_new.cpp)

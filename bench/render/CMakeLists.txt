# The renderer's benchmarks: one 640x480 frame with PNG encoding (target 25 ms), and its parts.
add_executable(render_bench bench_render.cpp)
target_link_libraries(render_bench PRIVATE drm1_render benchmark::benchmark_main drm1_warnings)
target_compile_definitions(render_bench PRIVATE DRM1_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

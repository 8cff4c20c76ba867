# Google Benchmark programs; `make bench` runs them and prints the performance table.
file(GLOB DRM1_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(DRM1_BENCH_SOURCES)
  add_executable(world_bench ${DRM1_BENCH_SOURCES})
  target_link_libraries(world_bench PRIVATE drm1_world benchmark::benchmark drm1_warnings)
  target_compile_definitions(world_bench PRIVATE DRM1_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

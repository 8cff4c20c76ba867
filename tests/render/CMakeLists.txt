# The renderer's suite: pixels of chase, sky and parachute views, determinism, the service.
file(GLOB DRM1_RENDER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(render_tests ${DRM1_RENDER_TESTS})
target_link_libraries(render_tests PRIVATE drm1_render GTest::gtest_main drm1_warnings)
target_compile_definitions(render_tests PRIVATE DRM1_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# One llvmpipe thread makes rasterisation order, and so every pixel, repeatable. Mesa keeps
# some allocations until exit: render/renderer.cpp names only Mesa's and LLVM's libraries.
gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS render ENVIRONMENT LP_NUM_THREADS=1)

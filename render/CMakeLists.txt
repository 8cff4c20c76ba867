# The OSMesa renderer (issue 5): draws immutable world snapshots into PNGs on its own thread.
add_library(drm1_render STATIC
  camera.cpp
  capture_scene.cpp
  mesh.cpp
  overlay.cpp
  png.cpp
  render_service.cpp
  renderer.cpp
  terrain_mesh.cpp
  vessel_meshes.cpp)
target_include_directories(drm1_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(drm1_render PUBLIC drm1_world Threads::Threads
                      PRIVATE PkgConfig::OSMESA PkgConfig::PNG drm1_warnings)

# Dev tool: flies the tutorial and writes the example frames under docs/frames.
add_executable(drm1-tutorial-frames tools/tutorial_frames.cpp)
target_link_libraries(drm1-tutorial-frames PRIVATE drm1_render drm1_warnings)
target_compile_definitions(drm1-tutorial-frames PRIVATE DRM1_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

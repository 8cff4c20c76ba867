# The simulation library: deterministic, no I/O, no threads, no clocks, no JSON/Asio/OSMesa.
file(GLOB_RECURSE DRM1_WORLD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(drm1_world STATIC ${DRM1_WORLD_SOURCES})
target_include_directories(drm1_world PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(drm1_world PUBLIC Eigen3::Eigen PRIVATE PkgConfig::BULLET drm1_warnings)

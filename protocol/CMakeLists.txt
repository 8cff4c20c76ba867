# Message types and their JSON encoding; knows nothing of sockets or of the world.
file(GLOB_RECURSE DRM1_PROTOCOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(drm1_protocol STATIC ${DRM1_PROTOCOL_SOURCES})
target_include_directories(drm1_protocol PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(drm1_protocol PUBLIC nlohmann_json::nlohmann_json PRIVATE drm1_warnings)

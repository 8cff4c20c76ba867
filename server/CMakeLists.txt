# drm1-server: one program, subcommands `serve` (the default), `run` (headless) and `montecarlo`.
file(GLOB DRM1_SERVER_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM DRM1_SERVER_LIB_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(drm1_server_lib STATIC ${DRM1_SERVER_LIB_SOURCES})
target_include_directories(drm1_server_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(drm1_server_lib PUBLIC drm1_world drm1_protocol drm1_render Boost::headers Threads::Threads PRIVATE PkgConfig::PNG PkgConfig::SQLITE3 OpenSSL::SSL OpenSSL::Crypto drm1_warnings)

add_executable(drm1-server main.cpp)
target_link_libraries(drm1-server PRIVATE drm1_server_lib Boost::program_options drm1_warnings)

# The server load driver: N clients over loopback against a drm1-server it starts itself.
add_executable(load_driver load_driver.cpp)
target_include_directories(load_driver PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(load_driver PRIVATE nlohmann_json::nlohmann_json Boost::headers Boost::program_options
                      Threads::Threads drm1_warnings)
target_compile_definitions(load_driver PRIVATE DRM1_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           DRM1_SERVER_BINARY="$<TARGET_FILE:drm1-server>")
add_dependencies(load_driver drm1-server)

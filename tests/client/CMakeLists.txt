# client_tests: the bot language, CSV, arguments and base64 as units; drm1-cli against a real
# drm1-server over loopback sockets as integration tests.
file(GLOB DRM1_CLIENT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(client_tests ${DRM1_CLIENT_TESTS})
target_link_libraries(client_tests PRIVATE drm1_client_lib GTest::gtest_main drm1_warnings)
target_compile_definitions(client_tests PRIVATE DRM1_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           DRM1_SERVER_BINARY="$<TARGET_FILE:drm1-server>"
                           DRM1_CLI_BINARY="$<TARGET_FILE:drm1-cli>")
add_dependencies(client_tests drm1-server drm1-cli)
gtest_discover_tests(client_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS client)

# One GoogleTest program per layer; every TEST is registered with CTest on its own.
include(GoogleTest)

file(GLOB DRM1_WORLD_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/world/*.cpp)
add_executable(world_tests ${DRM1_WORLD_TESTS})
target_link_libraries(world_tests PRIVATE drm1_world GTest::gtest_main drm1_warnings)
target_compile_definitions(world_tests PRIVATE DRM1_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(world_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS world)

file(GLOB DRM1_SERVER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/server/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/protocol/*.cpp)
if(DRM1_SERVER_TESTS)
  add_executable(server_tests ${DRM1_SERVER_TESTS})
  # OpenSSL: the HTTPS and wss:// clients of test_server_http_auth.cpp.
  target_link_libraries(server_tests PRIVATE drm1_server_lib GTest::gtest_main OpenSSL::SSL
                                             OpenSSL::Crypto drm1_warnings)
  target_compile_definitions(server_tests PRIVATE DRM1_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             DRM1_SERVER_BINARY="$<TARGET_FILE:drm1-server>")
  add_dependencies(server_tests drm1-server)
  gtest_discover_tests(server_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS server)
endif()

# The client, the renderer, the Docker integration tests, the deploy/ checks and the browser
# application bring their own suites.
foreach(suite client render docker deploy web)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()

# Layering: no code above the world names a concrete vessel class.
add_test(NAME Layering.NoConcreteVesselClassAboveTheWorld
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/no_concrete_vessels.cmake)
set_tests_properties(Layering.NoConcreteVesselClassAboveTheWorld PROPERTIES LABELS layering)

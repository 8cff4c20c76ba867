# drm1-cli and its library: connection, commands and the bot language. Knows only protocol/.
file(GLOB DRM1_CLIENT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM DRM1_CLIENT_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(drm1_client_lib STATIC ${DRM1_CLIENT_SOURCES})
target_include_directories(drm1_client_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(drm1_client_lib PUBLIC drm1_protocol Boost::headers Boost::program_options
                      Threads::Threads PRIVATE OpenSSL::SSL OpenSSL::Crypto drm1_warnings)

add_executable(drm1-cli main.cpp)
target_link_libraries(drm1-cli PRIVATE drm1_client_lib drm1_warnings)

# DRM1 mission server: top-level build. Every dependency is a Debian package found by name.
cmake_minimum_required(VERSION 3.25)
project(drm1 VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(DRM1_WERROR "Treat compiler warnings as errors" ON)
option(DRM1_BUILD_TESTS "Build the GoogleTest suites" ON)
option(DRM1_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(DRM1_BUILD_FUZZ "Build only the libFuzzer targets (tests/fuzz; clang: the fuzz preset)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(PkgConfig REQUIRED)
# Double-precision Bullet: the surface contact model lives in a local frame but still wants doubles.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
# Each mission's telemetry history (server/history.cpp).
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
# Users' token hashes (SHA-256) and TLS on the server's ports (server/users.cpp, server/tls.cpp).
find_package(OpenSSL 3 REQUIRED)
find_package(Threads REQUIRED)

add_library(drm1_warnings INTERFACE)
# -Wno-restrict: GCC 12 reports false overlaps in inlined std::string concatenation (GCC PR 105329).
# -Wno-mismatched-new-delete: with sanitizers on, GCC 12 pairs a C++20 coroutine frame's
# allocation with Asio's awaitable frame operator delete and calls them mismatched; they match.
target_compile_options(drm1_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion -Wno-restrict -Wno-mismatched-new-delete
                       $<$<BOOL:${DRM1_WERROR}>:-Werror>)

if(DRM1_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()

add_subdirectory(protocol)
add_subdirectory(world)
add_subdirectory(server)
add_subdirectory(client_cli)
add_subdirectory(render)

if(DRM1_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(DRM1_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

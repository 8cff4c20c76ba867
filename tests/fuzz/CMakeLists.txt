# libFuzzer targets (clang only: the `fuzz` preset). Each is compiled from the sources it fuzzes
# rather than linked against the project's libraries, so that only those few files need clang's
# coverage instrumentation and the fuzz build stays a minute's work on two cores.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "DRM1_BUILD_FUZZ needs clang++ (cmake --preset fuzz)")
endif()

set(DRM1_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer -g)

function(drm1_fuzz_target name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${DRM1_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${DRM1_FUZZ_FLAGS})
  target_link_libraries(${name} PRIVATE nlohmann_json::nlohmann_json Eigen3::Eigen)
  add_dependencies(drm1_fuzz ${name})
endfunction()

add_custom_target(drm1_fuzz)
set(P ${PROJECT_SOURCE_DIR})
drm1_fuzz_target(fuzz_protocol_line ${P}/protocol/wire.cpp ${P}/server/command_json.cpp
                 ${P}/world/gnc/nav_modes.cpp ${P}/world/gnc/wind_profile.cpp
                 ${P}/world/vessels/keys.cpp ${P}/world/math.cpp
                 ${P}/world/mars/wind.cpp)
drm1_fuzz_target(fuzz_scenario_text ${P}/world/scenario/scenario_text.cpp)
drm1_fuzz_target(fuzz_bot_script ${P}/client_cli/bot.cpp ${P}/client_cli/telemetry.cpp)

# The Monte Carlo's deployment files (deploy/): the manifests hold together, and the shard
# script splits and merges a small Monte Carlo on the host into the whole run's report.
find_program(DRM1_PYTHON3 python3)
if(NOT DRM1_PYTHON3)
  message(STATUS "python3 not found: the deploy/ tests are not registered")
  return()
endif()
add_test(NAME MonteCarlo.DeployManifests
         COMMAND ${DRM1_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_manifests.py ${PROJECT_SOURCE_DIR})
set_tests_properties(MonteCarlo.DeployManifests PROPERTIES LABELS deploy SKIP_RETURN_CODE 77)
add_test(NAME MonteCarlo.ShardScriptOnTheHost
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/shard_script_test.sh --source ${PROJECT_SOURCE_DIR}
                 --server $<TARGET_FILE:drm1-server> --work ${CMAKE_CURRENT_BINARY_DIR}/shard-script)
set_tests_properties(MonteCarlo.ShardScriptOnTheHost PROPERTIES LABELS deploy TIMEOUT 300)

# The Docker integration test: the image, then a whole mission in compose (server, autoland bot,
# capture client). It skips (exit 77) and says so when no Docker engine answers; with
# DRM1_DOCKER_REQUIRED=1 in the environment (CI) it fails instead.
add_test(NAME docker_mission
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mission_test.sh
                 --source ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/mission)
# RUN_SERIAL: the image build wants both cores to itself. The timeout covers a cold build
# (debootstrap, compile, the unit tests inside) and the mission.
set_tests_properties(docker_mission PROPERTIES LABELS docker SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
                     TIMEOUT 2700)

# A Monte Carlo in three shard containers and a merge (deploy/compose, the steps of the
# Kubernetes Job), checked against the same Monte Carlo in one container. Same skip rule; the
# image build is the one above (cached when both run on one tree).
add_test(NAME docker_montecarlo_shards
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/montecarlo_shards_test.sh
                 --source ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/montecarlo)
set_tests_properties(docker_montecarlo_shards PROPERTIES LABELS docker SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
                     TIMEOUT 2700)

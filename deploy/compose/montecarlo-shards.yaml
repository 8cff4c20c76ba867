# A Monte Carlo in three shard containers and a merge, as the Kubernetes Indexed Job in
# deploy/kubernetes runs it (the same drm1-montecarlo-shards steps in the same image), on one
# Docker host. tests/docker/montecarlo_shards_test.sh runs it and checks the merged report
# against a one-container run.
#
#   mkdir -p out/montecarlo && DRM1_UID=$(id -u) DRM1_GID=$(id -g) \
#     docker-compose -f deploy/compose/montecarlo-shards.yaml up
#
# The shards run at once; the merge starts when all three have exited 0 and writes
# merged.json and merged.png next to shard-0.json .. shard-2.json.
#
# Settings (environment or an .env file): DRM1_IMAGE (drm1:latest), DRM1_MC_RUNS (the whole
# Monte Carlo's runs, 30; at least 3), DRM1_MC_SEED (1), DRM1_MC_SCENARIO
# (scenarios/deorbit-autopilot.scn), DRM1_MC_VESSEL (cargo_lander1), DRM1_MC_THREADS (per
# shard, 1), DRM1_REPORTS (the host folder for the reports, out/montecarlo in the source tree), DRM1_UID and
# DRM1_GID (who owns the reports, 10001: the image's user; the folder must be writable by them).

x-montecarlo: &montecarlo
  SHARDS: "3"  # the shard services below
  RUNS: "${DRM1_MC_RUNS:-30}"
  SEED: "${DRM1_MC_SEED:-1}"
  SCENARIO: "${DRM1_MC_SCENARIO:-scenarios/deorbit-autopilot.scn}"
  VESSEL: "${DRM1_MC_VESSEL:-cargo_lander1}"
  THREADS: "${DRM1_MC_THREADS:-1}"
  REPORTS: /reports

x-step: &step
  image: ${DRM1_IMAGE:-drm1:latest}
  # The runs need no network at all.
  network_mode: none
  init: true
  user: "${DRM1_UID:-10001}:${DRM1_GID:-10001}"
  entrypoint: ["drm1-montecarlo-shards"]
  volumes:
    - ${DRM1_REPORTS:-../../out/montecarlo}:/reports

services:
  shard-0:
    <<: *step
    command: ["shard"]
    environment:
      <<: *montecarlo
      SHARD_INDEX: "0"
  shard-1:
    <<: *step
    command: ["shard"]
    environment:
      <<: *montecarlo
      SHARD_INDEX: "1"
  shard-2:
    <<: *step
    command: ["shard"]
    environment:
      <<: *montecarlo
      SHARD_INDEX: "2"
  merge:
    <<: *step
    command: ["merge"]
    environment: *montecarlo
    depends_on:
      shard-0:
        condition: service_completed_successfully
      shard-1:
        condition: service_completed_successfully
      shard-2:
        condition: service_completed_successfully

#!/usr/bin/env bash
# The Docker test of a Monte Carlo spread over containers: builds the image from the source tree,
# runs deploy/compose/montecarlo-shards.yaml (three shard containers at once, then the merge,
# the steps the Kubernetes Indexed Job runs), flies the same Monte Carlo whole in one container,
# and checks that the merged report is the whole run's (every figure and sample; wall_time_s
# and runs_per_second aside). Tears the project down whatever happens.
#
#   tests/docker/montecarlo_shards_test.sh [--source DIR] [--work DIR]
#
# Exit 0 passed, 1 failed, 77 skipped: no Docker engine answers (DRM1_DOCKER_REQUIRED=1 turns
# that into a failure). Settings: DRM1_IMAGE (drm1:latest), DRM1_MC_RUNS (the Monte Carlo's runs,
# 5: uneven shards of 1, 2 and 2), DRM1_DOCKER_TIMEOUT (wall seconds the runs may take, 300);
# DRM1_SKIP_DOCKER=1 skips the test even where an engine answers.
set -uo pipefail

test_name=docker_montecarlo_shards
# shellcheck source=tests/docker/lib.sh
. "$(dirname "$0")/lib.sh"
parse_args docker-montecarlo "$@"

image=${DRM1_IMAGE:-drm1:latest}
runs=${DRM1_MC_RUNS:-5}
runs_timeout=${DRM1_DOCKER_TIMEOUT:-300}
seed=11

trap 'phase ""' EXIT

require_engine
build_image

# ---- the shards and the merge in compose ----
phase "shards and merge"
reports=$work/reports
rm -rf "$reports" && mkdir -p "$reports" || fail "cannot make $reports"
project=drm1mc$$${RANDOM}
export DRM1_IMAGE=$image DRM1_REPORTS=$reports DRM1_MC_RUNS=$runs DRM1_MC_SEED=$seed \
  DRM1_UID=$(id -u) DRM1_GID=$(id -g)
use_compose "$src/deploy/compose/montecarlo-shards.yaml" "$project"
say "compose project $project, $runs runs of seed $seed, reports to $reports"

tcompose 60 up -d --no-build || fail "compose up failed"
merge=$(tcompose 30 ps -a -q merge)
[ -n "$merge" ] || fail "compose did not make the merge container"
merge_rc=$(timeout "$runs_timeout" docker wait "$merge") || fail "the merge did not finish within $runs_timeout s"
for service in shard-0 shard-1 shard-2; do
  id=$(tcompose 30 ps -a -q $service)
  say "$service: exit $(docker inspect -f '{{.State.ExitCode}}' "$id") $(docker logs "$id" 2>&1 | grep -m1 'shard .* of ')"
done
docker logs "$merge" 2>&1 | tail -3 | sed "s/^/$test_name: merge: /"
[ "$merge_rc" = 0 ] || fail "the merge exited with $merge_rc"

# ---- the same Monte Carlo on one machine ----
phase "whole run"
if ! timeout "$runs_timeout" docker run --rm --network none --user "$(id -u):$(id -g)" -v "$reports:/reports" \
       "$image" montecarlo --scenario scenarios/deorbit-autopilot.scn --vessel cargo_lander1 \
       --seed $seed --runs "$runs" --threads 2 --report /reports/whole.json; then
  fail "the one-container Monte Carlo failed"
fi

phase "checks"
python3 "$src/tests/docker/same_montecarlo_report.py" "$reports/whole.json" "$reports/merged.json" \
    --shards "$reports"/shard-[0-2].json ||
  fail "the merged report is not the whole run's"
[ "$(head -c 8 "$reports/merged.png" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] ||
  fail "the merge wrote no PNG plot"
echo "PASSED: $runs runs in 3 shard containers merged into the one-container report"

#!/bin/sh
# One shard of a Monte Carlo spread over several workers, or the merge of the shards' reports.
# The image carries it as drm1-montecarlo-shards, and both the Kubernetes Indexed Job
# (deploy/kubernetes) and the compose file (deploy/compose) run it, so that the compose test
# here checks the very split and merge a cluster runs.
#
#   drm1-montecarlo-shards shard   fly shard SHARD_INDEX of SHARDS: runs from
#                                  SHARD_INDEX*RUNS/SHARDS to (SHARD_INDEX+1)*RUNS/SHARDS - 1,
#                                  report $REPORTS/shard-SHARD_INDEX.json
#   drm1-montecarlo-shards wait    wait until every shard's report is there
#   drm1-montecarlo-shards merge   join them into $REPORTS/merged.json and merged.png
#
# Settings (environment): SHARDS, RUNS (the whole Monte Carlo's), SHARD_INDEX (default
# JOB_COMPLETION_INDEX, which a Kubernetes Indexed Job sets), SEED (1), SCENARIO
# (scenarios/deorbit-autopilot.scn), VESSEL (cargo_lander1), THREADS (0: every core it sees),
# DISPERSE (all), REPORTS (/reports: the folder every worker shares), WAIT_TIMEOUT_S (86400),
# DRM1_SERVER (drm1-server).
set -eu

die() { echo "drm1-montecarlo-shards: $*" >&2; exit 2; }
whole() {  # whole NAME VALUE: VALUE must be a whole number
  case $2 in '' | *[!0-9]*) die "$1 must be a whole number, got '$2'" ;; esac
}

mode=${1:-}
: "${SHARDS:?SHARDS (how many shards the Monte Carlo is split into) is not set}"
: "${RUNS:?RUNS (the whole Monte Carlo's runs) is not set}"
whole SHARDS "$SHARDS"
whole RUNS "$RUNS"
[ "$SHARDS" -ge 1 ] && [ "$RUNS" -ge "$SHARDS" ] || die "need 1 <= SHARDS <= RUNS (SHARDS=$SHARDS, RUNS=$RUNS)"
reports=${REPORTS:-/reports}
server=${DRM1_SERVER:-drm1-server}

case $mode in
  shard)
    index=${SHARD_INDEX:-${JOB_COMPLETION_INDEX:-}}
    whole "SHARD_INDEX (or JOB_COMPLETION_INDEX)" "$index"
    [ "$index" -lt "$SHARDS" ] || die "shard index $index is not below SHARDS=$SHARDS"
    # Integer division spreads the remainder: no shard is more than one run longer than another.
    first=$((index * RUNS / SHARDS))
    next=$(((index + 1) * RUNS / SHARDS))
    mkdir -p "$reports"
    echo "drm1-montecarlo-shards: shard $index of $SHARDS: runs $first..$((next - 1)) of $RUNS"
    set -- --scenario "${SCENARIO:-scenarios/deorbit-autopilot.scn}" --vessel "${VESSEL:-cargo_lander1}" \
      --seed "${SEED:-1}" --threads "${THREADS:-0}" --first-run "$first" --runs "$((next - first))" \
      --report "$reports/shard-$index.json"
    [ -z "${DISPERSE:-}" ] || set -- "$@" --disperse "$DISPERSE"
    exec "$server" montecarlo "$@"
    ;;
  wait)
    # Reports are written whole (a temporary file, then a rename): one that exists is complete.
    deadline=$(($(date +%s) + ${WAIT_TIMEOUT_S:-86400}))
    while :; do
      missing=0 i=0
      while [ "$i" -lt "$SHARDS" ]; do
        [ -f "$reports/shard-$i.json" ] || missing=$((missing + 1))
        i=$((i + 1))
      done
      [ "$missing" -gt 0 ] || exit 0
      [ "$(date +%s)" -lt "$deadline" ] || { echo "drm1-montecarlo-shards: $missing shard reports still missing" >&2; exit 1; }
      sleep 5
    done
    ;;
  merge)
    # Every shard named, not a glob: a stale report of another split in the folder stays out,
    # and a missing one is an error rather than a smaller Monte Carlo.
    set --
    i=0
    while [ "$i" -lt "$SHARDS" ]; do
      set -- "$@" "$reports/shard-$i.json"
      i=$((i + 1))
    done
    exec "$server" montecarlo-merge --runs "$RUNS" --report "$reports/merged.json" --plot "$reports/merged.png" "$@"
    ;;
  *) die "usage: drm1-montecarlo-shards shard|wait|merge (settings in the environment: see the script)" ;;
esac

#!/usr/bin/env bash
# deploy/montecarlo-shards.sh on the host, under /bin/sh as the image runs it: two shards at once
# (one by SHARD_INDEX, one by JOB_COMPLETION_INDEX as a Kubernetes Indexed Job sets it), the
# wait and the merge, checked against the same Monte Carlo flown whole; then what it refuses.
# The Docker test runs the same script in containers; this one needs no engine.
#
#   shard_script_test.sh --source DIR --server PATH/drm1-server --work DIR
set -uo pipefail

while [ $# -gt 0 ]; do
  case $1 in
    --source) src=$2; shift 2 ;;
    --server) server=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    *) echo "usage: $0 --source DIR --server PATH --work DIR" >&2; exit 2 ;;
  esac
done
fail() { echo "FAILED: $*"; exit 1; }
script=$src/deploy/montecarlo-shards.sh
rm -rf "$work" && mkdir -p "$work" || fail "cannot make $work"

# Three runs in two shards: the integer split gives run 0, then runs 1..2.
export SHARDS=2 RUNS=3 SEED=5 THREADS=1 REPORTS=$work/reports DRM1_SERVER=$server \
  SCENARIO=$src/scenarios/deorbit-autopilot.scn VESSEL=cargo_lander1
SHARD_INDEX=0 sh "$script" shard >"$work/shard-0.log" 2>&1 &
s0=$!
JOB_COMPLETION_INDEX=1 sh "$script" shard >"$work/shard-1.log" 2>&1 &
s1=$!
wait $s0 || { cat "$work/shard-0.log"; fail "shard 0 failed"; }
wait $s1 || { cat "$work/shard-1.log"; fail "shard 1 failed"; }
grep -q "shard 1 of 2: runs 1..2 of 3" "$work/shard-1.log" || { cat "$work/shard-1.log"; fail "shard 1 did not fly runs 1..2"; }
WAIT_TIMEOUT_S=0 sh "$script" wait || fail "wait did not see both shards' reports"
sh "$script" merge || fail "the merge failed"
"$server" montecarlo --scenario "$SCENARIO" --vessel $VESSEL --seed $SEED --runs $RUNS --threads 2 \
  --report "$work/whole.json" >/dev/null || fail "the whole Monte Carlo failed"
python3 "$src/tests/docker/same_montecarlo_report.py" "$work/whole.json" "$REPORTS/merged.json" \
  --shards "$REPORTS/shard-0.json" "$REPORTS/shard-1.json" || fail "the merged report is not the whole run's"
[ -s "$REPORTS/merged.png" ] || fail "the merge wrote no plot"

refused() {  # refused RC WHAT COMMAND...: the script must exit RC saying WHAT
  local want=$1 what=$2 rc=0 out; shift 2
  out=$("$@" 2>&1) || rc=$?
  [ "$rc" = "$want" ] || fail "'$*' exited $rc, not $want: $out"
  case $out in *"$what"*) ;; *) fail "'$*' did not say '$what': $out" ;; esac
}
refused 2 "shard index 2 is not below SHARDS=2" env SHARD_INDEX=2 sh "$script" shard
refused 2 "need 1 <= SHARDS <= RUNS" env SHARDS=4 SHARD_INDEX=0 sh "$script" shard
refused 2 "SHARD_INDEX (or JOB_COMPLETION_INDEX) must be a whole number" env -u SHARD_INDEX sh "$script" shard
refused 2 "usage" sh "$script" fly
rm "$REPORTS/shard-1.json"
refused 1 "1 shard reports still missing" env WAIT_TIMEOUT_S=0 sh "$script" wait
refused 1 "cannot read '$REPORTS/shard-1.json'" sh "$script" merge
echo "PASSED: 3 runs in 2 shards through deploy/montecarlo-shards.sh merged into the whole run's report"

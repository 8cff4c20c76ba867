#!/bin/bash
# Times two drm1-server builds against each other on a shared machine: the same commands run
# alternately (before, after, before, ...), and the medians of the CPU time each took.
#
#   bench/time_two_builds.sh BEFORE_BINARY AFTER_BINARY [REPEATS] [RUNS]
#
# Per repeat: the tutorial landing (`run`, whole process) and a Monte Carlo of RUNS dispersed
# landings on one thread (`montecarlo --runs RUNS --threads 1`). CPU time (user + system, from
# /usr/bin/time) is what a busy machine leaves steady; wall time is printed too.
set -euo pipefail
before=$1
after=$2
repeats=${3:-5}
runs=${4:-20}
root=$(cd "$(dirname "$0")/.." && pwd)
scenario=$root/scenarios/deorbit-autopilot.scn
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

measure() {  # label binary command...
  local label=$1 bin=$2
  shift 2
  /usr/bin/time -f "%U %S %e" -o "$out/t" "$bin" "$@" >/dev/null 2>&1
  read -r user sys wall <"$out/t"
  echo "$label $(echo "$user + $sys" | bc) $wall" >>"$out/times"
}

for ((i = 0; i < repeats; ++i)); do
  for which in before after; do
    bin=$before
    [ "$which" = after ] && bin=$after
    measure "$which-tutorial" "$bin" run --scenario "$scenario" --key cargo_lander1:q \
      --key cargo_lander1:u --until landed --report "$out/r.json"
    measure "$which-montecarlo" "$bin" montecarlo --scenario "$scenario" --vessel cargo_lander1 \
      --runs "$runs" --threads 1 --report "$out/mc.json"
  done
done

median() { sort -n | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
for what in tutorial montecarlo; do
  b=$(awk -v k="before-$what" '$1 == k {print $2}' "$out/times" | median)
  a=$(awk -v k="after-$what" '$1 == k {print $2}' "$out/times" | median)
  bw=$(awk -v k="before-$what" '$1 == k {print $3}' "$out/times" | median)
  aw=$(awk -v k="after-$what" '$1 == k {print $3}' "$out/times" | median)
  per=1
  [ "$what" = montecarlo ] && per=$runs
  echo "$what: CPU median before $b s, after $a s (x$(echo "scale=2; $b / $a" | bc));" \
    "per landing $(echo "scale=4; $b / $per" | bc) -> $(echo "scale=4; $a / $per" | bc) s;" \
    "wall medians $bw -> $aw s ($repeats each, alternating)"
done

#!/usr/bin/env bash
# Builds the libFuzzer targets (the `fuzz` preset, clang) and runs each for SECONDS (default 20)
# from its seed corpus: tests/fuzz/corpus/protocol_line, scenarios/ and bots/. New inputs go to
# a scratch folder, so the tree's corpus changes only by hand. Exit 1 on the first finding: the
# crashing input is left in build/fuzz/findings/ and named in the output.
#   tests/fuzz/run.sh [SECONDS] [-- extra libFuzzer flags, e.g. -runs=10000000]
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-20}
shift || true
[ "${1:-}" = "--" ] && shift
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz
bin=build/fuzz/tests/fuzz
findings=build/fuzz/findings
mkdir -p "$findings"
declare -A seeds=([fuzz_protocol_line]=tests/fuzz/corpus/protocol_line
                  [fuzz_scenario_text]=scenarios [fuzz_bot_script]=bots)
for target in fuzz_protocol_line fuzz_scenario_text fuzz_bot_script; do
  scratch=$(mktemp -d)
  echo "== $target: ${seconds} s from ${seeds[$target]}"
  if ! "$bin/$target" -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$findings/$target-" "$@" \
      "$scratch" "${seeds[$target]}" 2> >(grep -E "^(Done|stat::|==|SUMMARY|artifact_prefix|Test unit)|ERROR|finding|refused|changed" >&2); then
    rm -rf "$scratch"
    echo "$target: a finding (input in $findings/)" >&2
    exit 1
  fi
  rm -rf "$scratch"
done
echo "fuzzing: nothing found"

#!/usr/bin/env bash
# The Docker integration test: builds the image from the source tree, brings compose.yaml's
# mission up (server, capture client, autoland bot, in the order the server's health check
# allows), waits for the bots, asserts that the lander landed on target (the bot's exit code, then
# the server's state through drm1-cli) and that PNG frames were written, and tears the project
# down whatever happens.
#
#   tests/docker/mission_test.sh [--source DIR] [--work DIR]
#
# Exit 0 passed, 1 failed, 77 skipped: no Docker engine answers (DRM1_DOCKER_REQUIRED=1 turns
# that into a failure, as CI wants). Settings: DRM1_IMAGE (drm1:latest), DRM1_DOCKER_TIMEOUT
# (wall seconds the mission may take, 480), DRM1_CAPTURE_EVERY (mission seconds between
# frames, 60); DRM1_SKIP_DOCKER=1 skips the test even where an engine answers.
set -uo pipefail

test_name=docker_mission
# shellcheck source=tests/docker/lib.sh
. "$(dirname "$0")/lib.sh"
parse_args docker-mission "$@"

image=${DRM1_IMAGE:-drm1:latest}
mission_timeout=${DRM1_DOCKER_TIMEOUT:-480}
vessel=cargo_lander1

trap 'phase ""' EXIT

# ---- an engine, a client and compose, then the image ----
require_engine
build_image

phase "smoke run"
# The runtime image on its own: the headless runner flies the tutorial.
if ! timeout 120 docker run --rm --network host "$image" run --scenario scenarios/deorbit-autopilot.scn \
       --key $vessel:q --key $vessel:u --until landed >"$work/smoke.json" 2>"$work/smoke.err"; then
  cat "$work/smoke.err"
  fail "drm1-server run in the image did not land the tutorial"
fi
grep -q '"status": "landed"' "$work/smoke.json" || fail "drm1-server run's report has no landed vessel ($work/smoke.json)"

# ---- the mission in compose ----
phase "compose up"
port=""
for _ in $(seq 1 50); do
  p=$((20000 + RANDOM % 40000))
  # Nothing answers on it (bash's /dev/tcp connect fails): free, as far as loopback tells.
  if ! (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null; then port=$p; break; fi
done
[ -n "$port" ] || fail "no free port found on 127.0.0.1"
project=drm1test$$${RANDOM}
frames=$work/frames
rm -rf "$frames" && mkdir -p "$frames" || fail "cannot make $frames"
export DRM1_IMAGE=$image DRM1_PORT=$port DRM1_FRAMES=$frames DRM1_VESSEL=$vessel \
  DRM1_CAPTURE_EVERY=${DRM1_CAPTURE_EVERY:-60} DRM1_UID=$(id -u) DRM1_GID=$(id -g)
use_compose "$src/compose.yaml" "$project"
say "compose project $project on 127.0.0.1:$port, frames to $frames"

tcompose 120 up -d --no-build || fail "compose up failed"

phase "mission"
autoland=$(compose ps -a -q autoland)
capture=$(compose ps -a -q capture)
[ -n "$autoland" ] && [ -n "$capture" ] || fail "compose did not start the bots"
bot_rc=$(timeout "$mission_timeout" docker wait "$autoland") || fail "the autoland bot did not finish within $mission_timeout s"
docker logs "$autoland" 2>&1 | tail -5 | sed 's/^/docker_mission: autoland: /'
[ "$bot_rc" = 0 ] || fail "the autoland bot exited with $bot_rc (1: an assertion failed, 4: a timeout)"
capture_rc=$(timeout 60 docker wait "$capture") || fail "the capture client did not stop within 60 s of the landing"
[ "$capture_rc" = 0 ] || fail "the capture client exited with $capture_rc"

phase "checks"
# The server's own state, read after the bot has gone, by an observer.
docker run --rm --network host -v "$src/tests/docker:/checks:ro" --entrypoint drm1-cli "$image" \
  --host 127.0.0.1 --port "$port" --observer run /checks/check-landed.bot --var lander=$vessel ||
  fail "the server's state does not show $vessel landed on target"
pngs=$(find "$frames" -maxdepth 1 -name '*.png' -size +0 | sort)
count=$(printf '%s' "$pngs" | grep -c . || true)
[ "$count" -ge 2 ] || fail "the capture client wrote $count PNG frames to $frames"
for f in $(printf '%s\n' "$pngs" | sed -n '1p;$p'); do
  [ "$(head -c 8 "$f" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] || fail "$f is not a PNG file"
done
say "$count frames in $frames"
echo "PASSED: $vessel landed on target in compose; $count frames captured"

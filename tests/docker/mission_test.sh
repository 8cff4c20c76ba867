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

src=$(cd "$(dirname "$0")/../.." && pwd)
work=""
while [ $# -gt 0 ]; do
  case $1 in
    --source) src=$(cd "$2" && pwd); shift 2 ;;
    --work) work=$2; shift 2 ;;
    *) echo "usage: $0 [--source DIR] [--work DIR]" >&2; exit 2 ;;
  esac
done
work=${work:-$src/build/docker-mission}
mkdir -p "$work"
work=$(cd "$work" && pwd)

image=${DRM1_IMAGE:-drm1:latest}
mission_timeout=${DRM1_DOCKER_TIMEOUT:-480}
vessel=cargo_lander1

say() { echo "docker_mission: $*"; }
fail() { echo "FAILED: $*"; exit 1; }
skip() {
  if [ "${DRM1_DOCKER_REQUIRED:-0}" = 1 ]; then fail "$* (DRM1_DOCKER_REQUIRED=1: CI must run this test)"; fi
  echo "SKIPPED: $*"
  exit 77
}
t0=$(date +%s)
phase_start=$t0
phase() {  # phase NAME: report how long the previous phase took
  local now; now=$(date +%s)
  [ -z "${phase_name:-}" ] || say "phase '$phase_name' took $((now - phase_start)) s"
  phase_name=$1
  phase_start=$now
  [ -z "$1" ] || say "phase '$1'"
}

trap 'phase ""' EXIT

# ---- an engine, a client and compose ----
[ "${DRM1_SKIP_DOCKER:-0}" != 1 ] || skip "DRM1_SKIP_DOCKER=1 is set"
command -v docker >/dev/null || skip "no Docker engine answers (no docker command on PATH)"
if ! why=$(timeout 20 docker info 2>&1 >/dev/null); then
  skip "no Docker engine answers ($(printf '%s\n' "$why" | grep -v '^[[:space:]]*$' | tail -1 | sed 's/^[[:space:]]*//'))"
fi
if docker compose version >/dev/null 2>&1; then
  compose_cmd=(docker compose)
elif command -v docker-compose >/dev/null; then
  compose_cmd=(docker-compose)
else
  fail "a Docker engine answers but there is no Compose (apt-get install docker-compose)"
fi
say "engine $(docker version -f '{{.Server.Version}}' 2>/dev/null), compose: ${compose_cmd[*]}, image $image"

# ---- the image ----
phase "base image"
timeout 300 "$src/docker/bootstrap-base-image.sh" || fail "no debian:bookworm-slim base image"

phase "image build"
old_image=$(docker image inspect -f '{{.Id}}' "$image" 2>/dev/null || true)
# The packages stage is tagged so that its cache survives the prune below; the compile and the
# unit tests inside (a failing test fails this step) are one build of one snapshot of the tree.
build_log=$work/build.log
build() {  # build LIMIT ARGS...: one docker build, its output appended to the log
  local limit=$1 rc=0; shift
  timeout "$limit" docker build --network host "$@" "$src" >>"$build_log" 2>&1 || rc=$?
  [ "$rc" = 0 ] && return 0
  tail -60 "$build_log"
  if [ "$rc" = 124 ]; then fail "docker build $* ran out of its $limit s (whole log: $build_log)"; fi
  fail "docker build $* failed (whole log: $build_log)"
}
: >"$build_log"
build 600 --target deps -t "${image%:*}:deps"
build 1500 -t "$image"
grep -E '^[0-9]+% tests passed' "$build_log" | tail -1 | sed 's/^/docker_mission: unit tests in the build stage: /'
# Stale images of this project only: earlier build stages and runtime images no tag names.
docker image prune -f --filter label=org.drm1.stage >/dev/null 2>&1 || true
new_image=$(docker image inspect -f '{{.Id}}' "$image")
if [ -n "$old_image" ] && [ "$old_image" != "$new_image" ]; then docker rmi "$old_image" >/dev/null 2>&1 || true; fi
say "image $image: $(docker image inspect -f '{{.Size}}' "$image" | awk '{ printf "%.0f MB", $1 / 1e6 }')"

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
compose() { "${compose_cmd[@]}" -f "$src/compose.yaml" -p "$project" "$@"; }
tcompose() { local limit=$1; shift; timeout "$limit" "${compose_cmd[@]}" -f "$src/compose.yaml" -p "$project" "$@"; }
say "compose project $project on 127.0.0.1:$port, frames to $frames"

cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  tcompose 60 logs --no-color >"$work/compose.log" 2>&1 || true
  if [ "$rc" != 0 ]; then
    say "the end of the compose logs ($work/compose.log):"
    tail -40 "$work/compose.log"
  fi
  tcompose 120 down --volumes --remove-orphans --timeout 10 >/dev/null 2>&1 ||
    say "compose down failed: project $project may be left behind"
  phase ""
  say "total $(($(date +%s) - t0)) s"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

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

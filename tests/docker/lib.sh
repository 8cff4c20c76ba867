# What the Docker tests share, sourced by each (bash): reporting (say, fail, skip, phase), the
# engine and Compose checks, and the image build from the source tree. Set `test_name` first;
# skip exits 77 (CTest's SKIP_RETURN_CODE) unless DRM1_DOCKER_REQUIRED=1 makes it a failure.

# parse_args DEFAULT_WORK ARGS...: sets src (--source DIR, default the tree the test is in) and
# work (--work DIR, default build/DEFAULT_WORK in it: the test's logs and outputs).
parse_args() {
  local default=$1
  shift
  src=$(cd "$(dirname "$0")/../.." && pwd)
  work=""
  while [ $# -gt 0 ]; do
    case $1 in
      --source) src=$(cd "$2" && pwd); shift 2 ;;
      --work) work=$2; shift 2 ;;
      *) echo "usage: $0 [--source DIR] [--work DIR]" >&2; exit 2 ;;
    esac
  done
  work=${work:-$src/build/$default}
  mkdir -p "$work"
  work=$(cd "$work" && pwd)
}

say() { echo "$test_name: $*"; }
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

# Skips unless an engine answers; sets compose_cmd to Compose v2 or v1, whichever is here.
require_engine() {
  [ "${DRM1_SKIP_DOCKER:-0}" != 1 ] || skip "DRM1_SKIP_DOCKER=1 is set"
  command -v docker >/dev/null || skip "no Docker engine answers (no docker command on PATH)"
  local why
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
}

# Builds $image from $src (the base image first, bootstrapped where no registry answers); the
# build log goes to $work/build.log. A second test on the same tree finds every layer cached.
build_image() {
  phase "base image"
  timeout 300 "$src/docker/bootstrap-base-image.sh" || fail "no debian:bookworm-slim base image"

  phase "image build"
  local old_image new_image
  old_image=$(docker image inspect -f '{{.Id}}' "$image" 2>/dev/null || true)
  # The packages and compile stages are tagged so that their cache survives the prune below: a
  # second test on the same tree (or a rerun) reuses the compile instead of repeating it. The
  # compile and the unit tests inside (a failing test fails this step) are one build of one
  # snapshot of the tree.
  build_log=$work/build.log
  : >"$build_log"
  build_stage 600 --target deps -t "${image%:*}:deps"
  build_stage 1500 --target build -t "${image%:*}:build"
  build_stage 600 -t "$image"
  grep -E '^[0-9]+% tests passed' "$build_log" | tail -1 | sed "s/^/$test_name: unit tests in the build stage: /"
  # Stale images of this project only: earlier build stages and runtime images no tag names.
  docker image prune -f --filter label=org.drm1.stage >/dev/null 2>&1 || true
  new_image=$(docker image inspect -f '{{.Id}}' "$image")
  if [ -n "$old_image" ] && [ "$old_image" != "$new_image" ]; then docker rmi "$old_image" >/dev/null 2>&1 || true; fi
  say "image $image: $(docker image inspect -f '{{.Size}}' "$image" | awk '{ printf "%.0f MB", $1 / 1e6 }')"
}

build_stage() {  # build_stage LIMIT ARGS...: one docker build, its output appended to the log
  local limit=$1 rc=0; shift
  timeout "$limit" docker build --network host "$@" "$src" >>"$build_log" 2>&1 || rc=$?
  [ "$rc" = 0 ] && return 0
  tail -60 "$build_log"
  if [ "$rc" = 124 ]; then fail "docker build $* ran out of its $limit s (whole log: $build_log)"; fi
  fail "docker build $* failed (whole log: $build_log)"
}

# use_compose FILE PROJECT: from here on `compose ARGS` and `tcompose LIMIT ARGS` run Compose on
# that project, and whenever the test exits the project is torn down, its logs kept in
# $work/compose.log (the end of them shown when the test failed).
use_compose() {
  compose_file=$1
  project=$2
  trap compose_cleanup EXIT
  trap 'exit 130' INT TERM
}
compose() { "${compose_cmd[@]}" -f "$compose_file" -p "$project" "$@"; }
tcompose() { local limit=$1; shift; timeout "$limit" "${compose_cmd[@]}" -f "$compose_file" -p "$project" "$@"; }
compose_cleanup() {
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

#!/usr/bin/env bash
# Makes a Docker engine answer: installs Debian's docker.io and docker-compose when missing and
# starts dockerd (host networking only: no bridge, no iptables rules) when no engine answers.
# Records what it started in a state file so that `ensure-engine.sh --stop` stops only that.
#
#   docker/ensure-engine.sh          ensure an engine answers (exit 0) or say why not (exit 1)
#   docker/ensure-engine.sh --stop   stop the dockerd this script started, if it started one
#
# DRM1_DOCKER_STATE (default /run/drm1-dockerd.pid) names the state file; the daemon's log goes
# to DRM1_DOCKER_LOG (default /var/log/drm1-dockerd.log).
set -euo pipefail

state=${DRM1_DOCKER_STATE:-/run/drm1-dockerd.pid}
log=${DRM1_DOCKER_LOG:-/var/log/drm1-dockerd.log}
sudo=""
[ "$(id -u)" = 0 ] || sudo=sudo

answers() { timeout 20 docker info >/dev/null 2>&1; }

if [ "${1:-}" = --stop ]; then
  if [ ! -f "$state" ]; then
    echo "ensure-engine: no dockerd started by us; leaving the engine as it is"
    exit 0
  fi
  pid=$(cat "$state")
  if kill -0 "$pid" 2>/dev/null; then
    echo "ensure-engine: stopping the dockerd we started (pid $pid)"
    $sudo kill -TERM "$pid"
    for _ in $(seq 1 60); do kill -0 "$pid" 2>/dev/null || break; sleep 0.5; done
    if kill -0 "$pid" 2>/dev/null; then
      echo "ensure-engine: dockerd $pid did not stop in 30 s; killing it"
      $sudo kill -KILL "$pid" || true
    fi
  fi
  $sudo rm -f "$state"
  exit 0
fi

missing=""
for p in docker.io docker-compose; do
  dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null | grep -q 'install ok installed' || missing="$missing $p"
done
# A working engine and client from elsewhere (Docker's own packages) will do as they are.
if [ -n "$missing" ] && ! { answers && command -v docker-compose >/dev/null; }; then
  echo "ensure-engine: installing Debian packages:$missing"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq $missing >/dev/null
fi

if answers; then
  echo "ensure-engine: a Docker engine answers"
  exit 0
fi

command -v dockerd >/dev/null || { echo "ensure-engine: no dockerd to start" >&2; exit 1; }
echo "ensure-engine: no engine answers; starting dockerd --bridge=none --iptables=false (log: $log)"
# setsid: the daemon must outlive this script and the CTest or make job that ran it.
$sudo setsid dockerd --bridge=none --iptables=false --ip6tables=false </dev/null >>"$log" 2>&1 &
pid=$!
echo "$pid" | $sudo tee "$state" >/dev/null
for _ in $(seq 1 120); do
  if answers; then
    echo "ensure-engine: dockerd (pid $pid) answers"
    exit 0
  fi
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.5
done
echo "ensure-engine: dockerd did not come up; the end of $log:" >&2
tail -20 "$log" >&2 || true
$sudo rm -f "$state"
kill "$pid" 2>/dev/null || true
exit 1

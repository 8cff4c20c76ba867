# A whole mission in containers: the server, then (once its health check answers) a capture
# client that records frames of the landing to a mounted folder, and the autoland bot that flies
# the tutorial's cargo lander down. Host networking: every connection stays on loopback.
#
#   docker build --network host -t drm1 .      (or let `up` build it)
#   mkdir -p out/frames && DRM1_UID=$(id -u) DRM1_GID=$(id -g) docker-compose up
#                                              (`docker compose up` with Compose v2)
# The bots exit when the lander is down (the autoland bot's exit code says whether it landed on
# target); the server keeps the mission running until `docker-compose down`.
#
# Settings (environment or an .env file): DRM1_IMAGE (drm1:latest), DRM1_PORT (7777),
# DRM1_SCENARIO (scenarios/deorbit-autopilot.scn), DRM1_VESSEL (cargo_lander1), DRM1_BOT
# (bots/autoland.bot), DRM1_FRAMES (./out/frames),
# DRM1_CAPTURE_EVERY (mission seconds between frames, 60), DRM1_UID and DRM1_GID (who owns the
# frames, 10001: the image's user; the folder must be writable by them).

x-drm1: &drm1
  image: ${DRM1_IMAGE:-drm1:latest}
  network_mode: host
  init: true

services:
  server:
    <<: *drm1
    build:
      context: .
      network: host
    command:
      - serve
      - --scenario
      - ${DRM1_SCENARIO:-scenarios/deorbit-autopilot.scn}
      - --host
      - 127.0.0.1
      - --port
      - "${DRM1_PORT:-7777}"
      - --state-dir
      - /var/lib/drm1
      # The bot asks for time warp as a pilot: it applies once every connected pilot voted.
      - --warp-vote
    environment:
      DRM1_PORT: "${DRM1_PORT:-7777}"
    healthcheck:
      test: ["CMD", "drm1-cli", "--host", "127.0.0.1", "--port", "${DRM1_PORT:-7777}", "ping"]
      interval: 1s
      timeout: 3s
      retries: 30
      start_period: 1s

  capture:
    <<: *drm1
    depends_on:
      server:
        condition: service_healthy
    # The frames belong to whoever runs the mission (DRM1_UID, DRM1_GID; the image's user by default).
    user: "${DRM1_UID:-10001}:${DRM1_GID:-10001}"
    entrypoint: ["drm1-cli"]
    command:
      - --host
      - 127.0.0.1
      - --port
      - "${DRM1_PORT:-7777}"
      # An observer: it reads and renders, and takes no part in the pilots' warp vote.
      - --observer
      - capture
      - ${DRM1_VESSEL:-cargo_lander1}
      - --every
      - "${DRM1_CAPTURE_EVERY:-60}"
      - --out
      - /frames
    volumes:
      - ${DRM1_FRAMES:-./out/frames}:/frames

  autoland:
    <<: *drm1
    depends_on:
      server:
        condition: service_healthy
      capture:
        condition: service_started
    entrypoint: ["drm1-cli"]
    command:
      - --host
      - 127.0.0.1
      - --port
      - "${DRM1_PORT:-7777}"
      - run
      - ${DRM1_BOT:-bots/autoland.bot}

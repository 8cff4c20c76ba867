# The DRM1 mission server as a container: a build stage that compiles Release and runs the unit
# tests (a failing test fails the build), and a small runtime stage with only the two programs,
# the shipped scenarios and bots, and the libraries they load.
#
#   docker build --network host -t drm1 .
#   docker run --rm drm1 run --scenario scenarios/deorbit-autopilot.scn \
#       --key cargo_lander1:q --key cargo_lander1:u --until landed
#   docker compose up            (or docker-compose up: compose.yaml flies a whole mission)
#
# Without a registry, docker/bootstrap-base-image.sh builds debian:bookworm-slim locally first.

ARG BASE_IMAGE=debian:bookworm-slim

FROM ${BASE_IMAGE} AS deps
# The label lets tests/docker prune stale images of this project and nothing else.
LABEL org.drm1.stage=build
# The -dev packages are the Makefile's DEBIAN_PACKAGES (one list for both), less the benchmark
# library: the image builds no benchmarks.
COPY Makefile /tmp/Makefile
RUN set -eu; \
    pkgs=$(sed -n '/^DEBIAN_PACKAGES *:=/,/[^\\]$/p' /tmp/Makefile | \
           sed 's/^DEBIAN_PACKAGES *:=//; s/\\$//' | tr -s ' \n' '\n' | grep -v '^libbenchmark-dev$'); \
    echo "$pkgs" | grep -qx cmake || { echo "no DEBIAN_PACKAGES list in the Makefile" >&2; exit 1; }; \
    apt-get update -qq; \
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $pkgs >/dev/null; \
    rm -rf /var/lib/apt/lists/*

FROM deps AS build
# The tests run as an ordinary user, as they do on a developer's machine (a test of a file it
# may not write means nothing as root).
RUN useradd --uid 10001 --user-group --create-home builder && install -d -o builder -g builder /src
WORKDIR /src
USER builder
COPY --chown=builder:builder . .
# What the runtime needs and the unit suites; TEST_SUITES=all builds and runs everything
# (server_tests, the slowest to compile, is the socket and whole-flight suite `make test` runs).
# -j2: the project's reference machine has two cores. The Docker test itself is not in the
# context (.dockerignore), and -LE docker would leave it out anyway; the deploy tests check the
# repository's deploy/ files and Dockerfile, which the context leaves out too (label deploy).
ARG TEST_SUITES="world_tests client_tests render_tests"
RUN cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DDRM1_BUILD_BENCH=OFF >/dev/null && \
    cmake --build build -j2 --target drm1-server drm1-cli ${TEST_SUITES} && \
    ctest --test-dir build -LE 'docker|deploy' -E '_NOT_BUILT$' -j2 --timeout 600 --output-on-failure && \
    mkdir -p build/out && \
    install -s build/server/drm1-server build/client_cli/drm1-cli build/out/

FROM ${BASE_IMAGE} AS runtime
LABEL org.drm1.stage=runtime
# What the programs load (ldd): Boost.Program_options, Bullet's float64 libraries, OSMesa (and
# its LLVM, the bulk of the image), libpng, SQLite (the missions' telemetry history); libstdc++
# and zlib are in the base already.
RUN apt-get update -qq && \
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      libboost-program-options1.74.0 libbullet3.24 libosmesa6 libpng16-16 libsqlite3-0 libssl3 >/dev/null && \
    rm -rf /var/lib/apt/lists/* && \
    useradd --uid 10001 --user-group --home-dir /var/lib/drm1 --create-home \
      --shell /usr/sbin/nologin drm1

COPY --from=build /src/build/out/ /usr/local/bin/
COPY --from=build /src/scenarios/ /opt/drm1/scenarios/
COPY --from=build /src/bots/ /opt/drm1/bots/
# The shard and merge steps that deploy/kubernetes and deploy/compose run.
COPY deploy/montecarlo-shards.sh /usr/local/bin/drm1-montecarlo-shards
# A library missing from the list above fails the build here, not the first run.
RUN ! ldd /usr/local/bin/drm1-server /usr/local/bin/drm1-cli | grep 'not found'

# Relative paths (scenarios/..., bots/...) work as in the source tree; state goes to the volume.
WORKDIR /opt/drm1
USER drm1
VOLUME /var/lib/drm1
ENV DRM1_PORT=7777
EXPOSE 7777
HEALTHCHECK --interval=5s --timeout=3s --start-period=5s --retries=3 \
  CMD drm1-cli --host 127.0.0.1 --port "$DRM1_PORT" ping || exit 1
ENTRYPOINT ["drm1-server"]
# 0.0.0.0 so that `docker run -p 7777:7777` reaches it; compose.yaml, on the host's network,
# listens on loopback only.
CMD ["serve", "--scenario", "scenarios/deorbit-autopilot.scn", "--host", "0.0.0.0", "--port", "7777", \
     "--state-dir", "/var/lib/drm1"]

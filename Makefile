# The two commands a newcomer needs: `make run` and `make test`. Both install the Debian packages
# the project needs (when missing), build Release, and then run the main job or the whole suite.

DEBIAN_PACKAGES := cmake ninja-build g++ pkg-config libboost-dev libboost-program-options-dev \
  libeigen3-dev nlohmann-json3-dev libbullet-dev libosmesa6-dev libpng-dev libgtest-dev \
  libgmock-dev libbenchmark-dev libsqlite3-dev python3 python3-yaml libssl-dev openssl
# The browser application's (web/, README "Mission control in the browser"): Chromium for its
# tests, and Debian's node and npm unless an npm is there already (a node that brings its own npm
# conflicts with Debian's). Not in DEBIAN_PACKAGES: the Docker image, which installs that list,
# serves no web application.
WEB_PACKAGES := chromium $(if $(shell command -v npm),,nodejs npm)
# Only for `make test-fuzz` (clang's libFuzzer); the Docker image leaves them out.
FUZZ_PACKAGES := clang libclang-rt-14-dev
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
SCENARIO ?= scenarios/deorbit-autopilot.scn
SERVE_ARGS ?= --state-dir build/state --warp-vote --http-port 8080
RUN_ARGS ?= --key cargo_lander1:q --key cargo_lander1:u --until landed

.PHONY: deps build web run land test test-sanitize test-fuzz test-docker bench format clean

deps:
	@missing=$$(for p in $(DEBIAN_PACKAGES) $(WEB_PACKAGES) $(EXTRA_PACKAGES); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | \
	  grep -q 'install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing Debian packages:" $$missing; \
	  $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq $$missing; \
	fi

build: deps
	cmake --preset release >/dev/null
	cmake --build --preset release

# The mission-control web application into web/build (what `serve` serves at / on --http-port):
# npm ci from web/package-lock.json when node_modules is older than the lock file, then its build.
web: deps
	@cd web && { [ node_modules/.package-lock.json -nt package-lock.json ] || npm ci --no-audit --no-fund; } && \
	  npm run --silent build

# The mission server on the default scenario, on 127.0.0.1:7777, and mission control in the
# browser at http://127.0.0.1:8080/; it prints how to connect.
run: build web
	./build/release/server/drm1-server serve --scenario $(SCENARIO) $(SERVE_ARGS)

# The tutorial landing headless, as fast as the machine allows, with its JSON report.
land: build
	./build/release/server/drm1-server run --scenario $(SCENARIO) $(RUN_ARGS)

test: build web
	ctest --preset release

# The Docker integration test alone (tests/docker): starts an engine first if none answers
# (docker/ensure-engine.sh installs docker.io and docker-compose when missing) and leaves it running.
test-docker: build
	docker/ensure-engine.sh
	DRM1_DOCKER_REQUIRED=1 ctest --preset release -L docker

# The suite under ASan + UBSan, then the server's tests (sessions, tick loops, saver, journal,
# history, gateway) under ThreadSanitizer.
test-sanitize: deps
	cmake --preset asan >/dev/null
	cmake --build --preset asan
	ctest --preset asan -LE browser
	cmake --preset tsan >/dev/null
	cmake --build --preset tsan
	ctest --preset tsan

# The libFuzzer targets (tests/fuzz: the protocol's line decoder and world-command validation,
# the scenario parser, the bot parser), clang-built, FUZZ_SECONDS each from their seed corpora.
FUZZ_SECONDS ?= 20
test-fuzz:
	$(MAKE) deps EXTRA_PACKAGES="$(FUZZ_PACKAGES)"
	tests/fuzz/run.sh $(FUZZ_SECONDS)

bench: build
	./build/release/bench/world_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

format:
	find protocol world server client_cli render tests bench -name '*.[ch]pp' | xargs clang-format -i

clean:
	rm -rf build

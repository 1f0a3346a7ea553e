# The two commands of the README, plus a few conveniences. Everything goes through CMake.
#   make run   install what is missing, build Release, start the workstation (synthetic performer)
#   make test  install what is missing, build, run every test through ctest
BUILD_DIR ?= build/release
JOBS ?= $(shell nproc)
CMAKE_ARGS ?=

# Without a display, GUI programs and tests run inside a virtual X server.
XVFB := $(if $(DISPLAY),,xvfb-run -a -s "-screen 0 1600x1000x24")

.PHONY: setup configure build run test bench format clean

setup:
	@bash scripts/setup.sh

configure: setup
	@cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_ARGS) >/dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

run: build
	$(XVFB) $(BUILD_DIR)/app/reachlab $(RUN_ARGS)

test: build
	cd $(BUILD_DIR) && $(XVFB) ctest --output-on-failure -j $(JOBS) $(CTEST_ARGS)

bench: build
	$(BUILD_DIR)/app/reachlab-cli bench

format:
	@git ls-files '*.h' '*.cpp' | xargs clang-format -i

clean:
	rm -rf build

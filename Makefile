# The user's entry points. `make atlas` and `make test` each install what is
# missing, configure a Release build in build/, build, and run.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps configure atlas test bench clean

all: configure
	cmake --build $(BUILD) -j $(JOBS)

deps:
	@tools/install-deps

configure: deps
	@test -f $(BUILD)/CMakeCache.txt || cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) >/dev/null

atlas: all
	$(BUILD)/bin/atlas run --out out/atlas

test: all
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

bench: all
	$(BUILD)/bin/atlas_bench

clean:
	rm -rf $(BUILD)

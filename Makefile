# The user's entry points. Each installs what it is missing (tools/install-deps,
# silent when everything is there), configures a Release build in build/ if
# there is none, builds what it needs, and runs.
#
#   make atlas           the program only (no test or benchmark package needed),
#                        then the default atlas into out/atlas/
#   make test            the program and the test suites, then every test
#   make bench           the benchmarks, then runs them
#   make section-figures the README's Poincaré sections into data/figures/
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps configure atlas test bench section-figures clean

all: configure
	cmake --build $(BUILD) -j $(JOBS)

deps:
	@tools/install-deps

configure: deps
	@test -f $(BUILD)/CMakeCache.txt || cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) >/dev/null

# `ATLAS_<X>_ENABLED` in the cache says whether the last configure found the
# package; reconfigure (with the switch ON, so a missing package is an error)
# only when it did not.
define enable
	@grep -q '^$(1)_ENABLED:INTERNAL=ON' $(BUILD)/CMakeCache.txt || \
	  cmake -S . -B $(BUILD) -D$(1)=ON $(CMAKE_FLAGS) >/dev/null
endef

atlas: configure
	cmake --build $(BUILD) -j $(JOBS) --target atlas
	$(BUILD)/bin/atlas run --out out/atlas --force

test: configure
	@tools/install-deps test
	$(call enable,ATLAS_TESTS)
	cmake --build $(BUILD) -j $(JOBS)
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# The integrator, indicator, RQA and cell benchmarks and the publication
# plan, as one table of medians and ratios from the same run.
bench: configure
	@tools/install-deps bench
	$(call enable,ATLAS_BENCHMARKS)
	cmake --build $(BUILD) -j $(JOBS) --target atlas_bench atlas
	/usr/bin/python3 bench/ratio_table.py --build $(BUILD)

section-figures: configure
	cmake --build $(BUILD) -j $(JOBS) --target atlas
	tools/section-figures $(BUILD)/bin/atlas data/figures

clean:
	rm -rf $(BUILD)

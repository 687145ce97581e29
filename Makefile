# The user's entry points. Each installs what it is missing (tools/install-deps,
# silent when everything is there), configures a Release build in build/ if
# there is none, builds what it needs, and runs.
#
#   make atlas           the program only (no test or benchmark package needed),
#                        then the default atlas into out/atlas/
#   make test            the program and the test suites, then every test
#   make bench           the benchmarks, then runs them
#   make section-figures the README's Poincaré sections into data/figures/
#   make test-sanitize   the library suites (SANITIZE_SUITES) under AddressSanitizer
#                        and UBSan, built by clang in build-sanitize/ (Debug)
#   make fuzz            the libFuzzer harnesses of the config and tile readers,
#                        FUZZ_SECONDS each (built in build-sanitize/)
#   make format          every C++ file of the repository through clang-format
#   make format-check    the same, changing nothing: fails on the first file off
#                        the project's .clang-format
BUILD ?= build
SANITIZE_BUILD ?= build-sanitize
FUZZ_SECONDS ?= 60
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps configure atlas test bench section-figures sanitize-configure test-sanitize fuzz format format-check clean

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

# The sanitizers' own build: Debug at -O1 by clang (which also builds the
# fuzzers), without rendering (Mesa and its LLVM are not ours to check), no
# benchmarks or Python module. It builds and runs only the library suites
# and the command-line suite; of that, not the fault tests that kill runs
# at random moments and the cluster script (minutes each under ASan; the
# code they drive, atomic commits and resume, is run by AtlasRun.*). A
# sanitizer report anywhere, in a test or in an atlas it runs, fails.
# The suites it runs: by default (and in CI) the library suites and the
# command-line suite; SANITIZE_SUITES="core" runs one.
SANITIZE_SUITES ?= core sweep atlas
empty :=
space := $(empty) $(empty)
SANITIZE_TARGETS = $(addsuffix _tests,$(SANITIZE_SUITES)) keep_modules_shim
SANITIZE_LABELS = ^($(subst $(space),|,$(strip $(SANITIZE_SUITES))))$$
SANITIZE_EXCLUDE := ^Fault\.
SANITIZE_REPORTS = $(CURDIR)/$(SANITIZE_BUILD)/sanitizer-reports
ASAN_BASE := detect_leaks=1:strict_string_checks=1:check_initialization_order=1
UBSAN_BASE := print_stacktrace=1:halt_on_error=1
LSAN_ENV := LSAN_OPTIONS=suppressions=$(CURDIR)/tools/lsan.supp:print_suppressions=0
KEEP_MODULES := LD_PRELOAD=$(CURDIR)/$(SANITIZE_BUILD)/tests/libkeep_modules_shim.so

sanitize-configure:
	@tools/install-deps sanitize
	@test -f $(SANITIZE_BUILD)/CMakeCache.txt || \
	  cmake -S . -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_COMPILER=clang++-14 \
	    -DATLAS_SANITIZE=ON -DATLAS_TESTS=ON -DATLAS_BENCHMARKS=OFF -DATLAS_RENDER=OFF \
	    -DATLAS_PYTHON_MODULE=OFF $(CMAKE_FLAGS) >/dev/null

# Each process writes its report to its own file under SANITIZE_REPORTS
# (a test may expect its atlas to fail, and would not notice a report on
# its stderr); any file there fails the run.
test-sanitize: sanitize-configure
	cmake --build $(SANITIZE_BUILD) -j $(JOBS) --target $(SANITIZE_TARGETS)
	rm -rf $(SANITIZE_REPORTS) && mkdir -p $(SANITIZE_REPORTS)
	ASAN_OPTIONS=$(ASAN_BASE):log_path=$(SANITIZE_REPORTS)/asan \
	  UBSAN_OPTIONS=$(UBSAN_BASE):log_path=$(SANITIZE_REPORTS)/ubsan $(LSAN_ENV) $(KEEP_MODULES) \
	  ctest --test-dir $(SANITIZE_BUILD) --output-on-failure -j $(JOBS) \
	    -L '$(SANITIZE_LABELS)' -E '$(SANITIZE_EXCLUDE)'; status=$$?; \
	if [ -n "$$(ls -A $(SANITIZE_REPORTS))" ]; then head -n 80 $(SANITIZE_REPORTS)/*; \
	  echo "test-sanitize: sanitizer reports in $(SANITIZE_REPORTS)" >&2; exit 1; fi; exit $$status

fuzz: sanitize-configure
	cmake --build $(SANITIZE_BUILD) -j $(JOBS) --target config_fuzzer tile_fuzzer
	ASAN_OPTIONS=$(ASAN_BASE) UBSAN_OPTIONS=$(UBSAN_BASE) $(LSAN_ENV) tools/run-fuzzers $(SANITIZE_BUILD)/bin $(FUZZ_SECONDS)

# The C++ files git tracks (a fresh clone's tree, not build outputs).
FORMAT_FILES = git ls-files -z '*.h' '*.cc' '*.inc'

format:
	@tools/install-deps format
	$(FORMAT_FILES) | xargs -0 clang-format -i

format-check:
	@tools/install-deps format
	$(FORMAT_FILES) | xargs -0 clang-format --dry-run -Werror

clean:
	rm -rf $(BUILD) $(SANITIZE_BUILD)

# User entry points. `make` builds into build/ (Release); `make test` and `make demo` install
# missing Debian packages first (deploy/install-deps.sh), so both work on a fresh Debian 12 host.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
CTEST_ARGS ?=

.PHONY: all build deps configure test demo fuzz asan tsan clean format format-check

all: build

deps:
	./deploy/install-deps.sh

$(BUILD_DIR)/CMakeCache.txt:
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release

configure: $(BUILD_DIR)/CMakeCache.txt

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

test: deps
	$(MAKE) build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) $(CTEST_ARGS)

demo: deps
	$(MAKE) build
	./tools/demo.sh $(BUILD_DIR)

# libFuzzer targets (clang, ASan + UBSan) built in build-fuzz, each run FUZZ_SECONDS on its
# seeds; prints executions, exec/s and crashes per target (docs/reliability.md).
FUZZ_SECONDS ?= 60
fuzz: deps
	FUZZ_SECONDS=$(FUZZ_SECONDS) JOBS=$(JOBS) ./tools/fuzz.sh

# ASan + UBSan build of every project target (SEAL_SANITIZE) in build-asan: builds only what the
# unit and dds tests need, then runs them there. Any sanitizer report, a leak at exit included,
# fails its test; tests/sanitizers/lsan.supp lists the leaks inside uninstrumented libraries.
# The dds tests run with new_delete_type_mismatch=0: Debian's Fast DDS 2.9 (statistics on)
# allocates its StatisticsReaderImpl / StatisticsWriterImpl members and deletes them through a
# smaller base, both inside libfastrtps.so, and ASan has no suppression for that one check
# (docs/reliability.md, "Sanitizers"). Every other check stays on for them.
ASAN_BUILD_DIR ?= build-asan
CCACHE_FLAGS = $(if $(shell command -v ccache),-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
ASAN_OPTS = detect_leaks=1:abort_on_error=1:check_initialization_order=1:detect_stack_use_after_return=1
ASAN_ENV = LSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitizers/lsan.supp:print_suppressions=0 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
asan: deps
	cmake -S . -B $(ASAN_BUILD_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSEAL_SANITIZE=ON $(CCACHE_FLAGS)
	cmake --build $(ASAN_BUILD_DIR) -j $(JOBS) --target unit_dds_tests
	cd $(ASAN_BUILD_DIR) || exit 1; rc=0; \
	  $(ASAN_ENV) ASAN_OPTIONS=$(ASAN_OPTS) \
	    ctest -L unit --output-on-failure -j $(JOBS) $(CTEST_ARGS) || rc=1; \
	  $(ASAN_ENV) ASAN_OPTIONS=$(ASAN_OPTS):new_delete_type_mismatch=0 \
	    ctest -L dds --output-on-failure -j $(JOBS) $(CTEST_ARGS) || rc=1; \
	  exit $$rc

# ThreadSanitizer build (SEAL_TSAN) in build-tsan: the shim, DDS and agents tests whose threads
# meet (Fast DDS listener threads calling into the shim and the agents). A report fails its test
# (TSan exits 66); tests/sanitizers/tsan.supp lists what was found inside uninstrumented
# libraries (docs/reliability.md, "Sanitizers").
TSAN_BUILD_DIR ?= build-tsan
TSAN_TESTS = channel_shim_transport_test dds_loopback_test dds_interop_test agents_scenario_test \
  agents_vehicle_policy_test agents_vehicle_agent_test
tsan: deps
	cmake -S . -B $(TSAN_BUILD_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSEAL_TSAN=ON $(CCACHE_FLAGS)
	cmake --build $(TSAN_BUILD_DIR) -j $(JOBS) $(addprefix --target ,$(TSAN_TESTS))
	cd $(TSAN_BUILD_DIR) && \
	  TSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitizers/tsan.supp:halt_on_error=0:second_deadlock_stack=1 \
	  ctest -R '^($(subst $(eval) ,|,$(TSAN_TESTS)))$$' --output-on-failure -j $(JOBS) $(CTEST_ARGS)

FORMAT_FILES = git ls-files '*.hpp' '*.cpp' '*.h' '*.c'

format:
	$(FORMAT_FILES) | xargs clang-format -i

# Fails, naming each file and line, when a tracked source differs from .clang-format's layout.
format-check:
	$(FORMAT_FILES) | xargs clang-format --dry-run --Werror

clean:
	rm -rf $(BUILD_DIR)

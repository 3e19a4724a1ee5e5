# User entry points. `make` builds into build/ (Release); `make test` and `make demo` install
# missing Debian packages first (deploy/install-deps.sh), so both work on a fresh Debian 12 host.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
CTEST_ARGS ?=

.PHONY: all build deps configure test demo fuzz clean format format-check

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

FORMAT_FILES = git ls-files '*.hpp' '*.cpp' '*.h' '*.c'

format:
	$(FORMAT_FILES) | xargs clang-format -i

# Fails, naming each file and line, when a tracked source differs from .clang-format's layout.
format-check:
	$(FORMAT_FILES) | xargs clang-format --dry-run --Werror

clean:
	rm -rf $(BUILD_DIR)

# The two commands of the README: `make test` and `make replicate PAPER=<id>`.
# Both install missing Debian packages (tools/setup.sh), configure once, and build incrementally.
BUILD   ?= build
JOBS    ?= $(shell nproc)
PAPER   ?=
BUDGET  ?= short
LABEL   ?=
EXECUTOR ?= local
SLURM_ARGS ?=
CMAKE_ARGS ?=
RLREPRO := $(BUILD)/bin/rlrepro

.PHONY: all deps configure build test test-unit replicate bench clean

all: build

deps:
	@tools/setup.sh

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_ARGS)

configure: $(BUILD)/CMakeCache.txt

build: deps configure
	cmake --build $(BUILD) -j $(JOBS)

# LABEL=unit (or learning, integration, ...) runs one group; empty runs the whole suite.
test: build
	cd $(BUILD) && ctest --output-on-failure --timeout 1200 -j $(JOBS) $(if $(LABEL),-L $(LABEL),)

replicate: build
	@if [ -z "$(PAPER)" ]; then echo "usage: make replicate PAPER=<id> [BUDGET=smoke|short|full] [JOBS=n] [EXECUTOR=local|slurm] [SLURM_ARGS=...]"; \
	  $(RLREPRO) replicate --list 2>/dev/null || true; exit 2; fi
	$(RLREPRO) replicate --paper $(PAPER) --budget $(BUDGET) --jobs $(JOBS) --executor $(EXECUTOR) $(SLURM_ARGS)

bench: build
	$(RLREPRO) bench nn

clean:
	rm -rf $(BUILD)

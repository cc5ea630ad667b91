# am_planner: the two commands are `make demo` and `make test` (see README.md).
SHELL := /bin/bash
WS ?= $(CURDIR)/.ws
BUILD_TYPE ?= Release
JOBS ?= 2
export WS BUILD_TYPE JOBS
export PYENV_VERSION := system

.PHONY: all deps build test demo bench sanitize clean

all: build

deps:
	@bash tools/deps.sh

build: deps
	@bash tools/build.sh

test: build
	@bash tools/run_tests.sh

demo: build
	@bash tools/demo.sh

bench: build
	@bash tools/bench.sh

sanitize: deps
	@bash tools/sanitize.sh

clean:
	rm -rf $(WS) $(CURDIR)/.ws_asan $(CURDIR)/.ws_tsan

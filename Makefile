# SPDX-License-Identifier: Apache-2.0
# Convenience front end to CMake. `make demo` and `make test` work on a fresh machine.
JOBS ?= $(shell nproc)
WERROR := $(if $(CI),-DTOMP_WERROR=ON,)

.PHONY: all deps build demo test bench sanitize debug fuzz format clean

all: build

deps:
	@scripts/install-deps.sh

build: deps
	cmake --preset release $(WERROR)
	cmake --build --preset release -j $(JOBS)

demo: build
	@scripts/demo.sh build/release

test: build
	ctest --preset release -j $(JOBS)

bench: build
	@scripts/bench.sh build/release

sanitize: deps
	cmake --preset asan $(WERROR)
	cmake --build --preset asan -j $(JOBS)
	ctest --preset asan -j $(JOBS)

# libFuzzer targets (clang): each runs FUZZ_SECONDS from its corpus in tests/fuzz/data.
FUZZ_SECONDS ?= 60
fuzz: deps
	cmake -S fuzz -B build/fuzz -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo
	cmake --build build/fuzz -j $(JOBS)
	fuzz/run.sh build/fuzz $(FUZZ_SECONDS)

debug: deps
	cmake --preset debug
	cmake --build --preset debug -j $(JOBS)
	ctest --preset debug -j $(JOBS)

format:
	find include src tests bench examples apps -name '*.hpp' -o -name '*.cpp' | xargs clang-format -i

clean:
	rm -rf build

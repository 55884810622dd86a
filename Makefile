# Thin front door. Everything real lives in CMake (CMakePresets.json).
PY := /usr/bin/python3
JOBS ?= 2

.PHONY: all deps build demo docs test test-sanitize fuzz bench format clean firmware firmware-report

all: build

deps:
	./scripts/install-deps.sh

build: deps
	cmake --preset release >/dev/null
	cmake --build --preset release -j $(JOBS)

demo: build
	./scripts/demo.sh

# The docs site (Sphinx + breathe + MyST; docs/conf.py): build/docs/html/index.html. Needs no build:
# the Python API is documented from python/ (its pure-Python parts import without the extension).
docs: deps
	$(PY) scripts/build_docs.py --out build/docs

test: build
	ctest --preset release

test-sanitize: deps
	cmake --preset sanitize >/dev/null
	cmake --build --preset sanitize -j $(JOBS)
	ctest --preset sanitize

# libFuzzer harnesses of the parsers (fuzz/, built in the sanitizer tree), FUZZ_SECONDS per
# harness; `make test-sanitize` runs them 6 s each.
FUZZ_SECONDS ?= 300
fuzz: deps
	cmake --preset sanitize >/dev/null
	cmake --build --preset sanitize -j $(JOBS) --target fuzzers
	./fuzz/run.sh $(FUZZ_SECONDS) build/sanitize/fuzz

bench: build
	./build/release/bench/vtolkit_bench --benchmark_min_time=0.2

format:
	find include src apps tests bench -name '*.hpp' -o -name '*.cpp' | xargs clang-format -i

clean:
	rm -rf build out

# Firmware (docs/firmware.md): the Cortex-M4F build and its QEMU checks; the budget table.
firmware: deps
	$(PY) firmware/fwcheck.py test

firmware-report: deps
	$(PY) firmware/fwcheck.py report

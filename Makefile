# The two commands of the README. Each installs what is missing, configures, builds and runs.
#   make demo   a boost step on the engine model: the cascade against the baseline, a table and a plot
#   make test   the whole test suite (ctest, exits non-zero on any failure)
# Presets live in CMakePresets.json; `make build PRESET=clang` builds any of them.

PRESET ?= release
CMAKE  ?= cmake

.PHONY: demo test deps build bench clean

deps:
	@scripts/install-deps.sh

build: deps
	$(CMAKE) --preset $(PRESET)
	$(CMAKE) --build --preset $(PRESET)

demo: deps
	$(CMAKE) --preset release >/dev/null
	$(CMAKE) --build --preset release --target boost_step
	mkdir -p build/demo
	./build/release/examples/boost_step --out build/demo
	@echo "the plot: build/demo/boost_step.png (the traces beside it as CSV)"

test: build
	ctest --preset $(PRESET)

bench: deps
	$(CMAKE) --preset bench
	$(CMAKE) --build --preset bench
	./build/bench/benchmarks/spool_benchmarks --benchmark_repetitions=5 --benchmark_out=build/bench/benchmarks.json --benchmark_out_format=json

clean:
	rm -rf build

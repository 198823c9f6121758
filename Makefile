# The two commands of the README. Each installs what is missing, configures, builds and runs.
#   make demo   a boost step on the engine model: the cascade against the baseline, a table and a plot
#   make test   the whole test suite (ctest, exits non-zero on any failure)
# and for performance work: `make bench` (Google Benchmark), `make cortex-m4` (the ECU-core build);
# `make fuzz` runs the libFuzzer targets for FUZZ_SECONDS each
# Presets live in CMakePresets.json; `make build PRESET=clang` builds any of them.

PRESET ?= release
CMAKE  ?= cmake

.PHONY: demo test deps build bench cortex-m4 fuzz clean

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

# the composed controller for an ARM Cortex-M4F: sizes, stack and, under qemu, instructions per
# step, against benchmarks/cortex_m4/budget.tsv (needs scripts/install-deps.sh --cortex-m4)
cortex-m4:
	@scripts/install-deps.sh --cortex-m4
	$(CMAKE) -S benchmarks/cortex_m4 -B build/cortex-m4 >/dev/null
	$(CMAKE) --build build/cortex-m4 --target cortex_m4_report

# the libFuzzer targets of tests/fuzz (clang 14, ASan + UBSan), FUZZ_SECONDS each from their seed corpus
FUZZ_SECONDS ?= 60
fuzz:
	scripts/fuzz.sh $(FUZZ_SECONDS)

clean:
	rm -rf build

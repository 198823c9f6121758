// Shared by the Google Benchmark targets: every benchmark reports min and max over its
// repetitions beside mean, median and stddev (run with --benchmark_repetitions=N).
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <vector>

namespace spool::bench {
inline double min_of(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end()); }
inline double max_of(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

/// 1024 reproducible uniform values in [lo, hi]: the benchmarks cycle through them.
template <class T>
std::vector<T> values(double lo, double hi, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> d(lo, hi);
  std::vector<T> v(1024);
  for (auto& x : v) x = static_cast<T>(d(gen));
  return v;
}

/// Steps a copy of `start` through `inputs` with `step(block, input)`, and restarts it from
/// `start` at their end (outside the timing), so that every pass sees the sequence from the
/// state it was made for.
template <class Block, class Input, class Step>
void step_through(benchmark::State& state, const Block& start, const std::vector<Input>& inputs, Step step) {
  Block block = start;
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(step(block, inputs[k]));
    benchmark::ClobberMemory();
    if (++k == inputs.size()) {
      state.PauseTiming();
      block = start;
      k = 0;
      state.ResumeTiming();
    }
  }
}
}  // namespace spool::bench

#define SPOOL_BENCHMARK(...)          \
  BENCHMARK(__VA_ARGS__)              \
      ->ComputeStatistics("min", ::spool::bench::min_of) \
      ->ComputeStatistics("max", ::spool::bench::max_of)

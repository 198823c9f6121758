// Instruction counts of a block's step() under valgrind's callgrind.
//
// The harness program runs with `valgrind --tool=callgrind --collect-atstart=no`;
// collection is switched on around the step loop only, then the counts are dumped
// under the case's name and the number of steps, which benchmarks/icount/icount.py
// divides by. The counts include the loop that feeds the steps (load the next input,
// keep the output, branch back: a handful of instructions per step), the same for
// every case, so figures compare directly. Outside valgrind the client requests do
// nothing and the program just runs the steps.
//
// Built with SPOOL_STEP_TIMING (the spool_step_timing program), the same cases are timed
// step by step instead (step_timing.hpp). It is a program of its own so that the counted
// loops here are compiled exactly as they are without it.
#pragma once

#include <benchmark/benchmark.h>
#include <valgrind/callgrind.h>

#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#if defined(SPOOL_STEP_TIMING)
#include "step_timing.hpp"
#endif

namespace spool::icount {

/// Keeps an output as a real program would: stored where others can read it. Every case
/// pays the same store, whether its output is a struct of quantities or of raw scalars.
template <class Output>
inline void keep(const Output& out) {
  benchmark::DoNotOptimize(&out);
  benchmark::ClobberMemory();
}

/// Runs `block.step(in)` over `inputs` once to warm up, then once counted. Never inlined,
/// so that every case, library block or hand-written reference, sees its block through a
/// reference with its state in memory, as an ECU task sees a block in a static object.
template <class B>
[[gnu::noinline]] void count_steps(const std::string& case_name, B& block, const std::vector<typename B::input>& inputs) {
#if defined(SPOOL_STEP_TIMING)
  timing::time_steps(case_name, block, inputs, nullptr, [](const auto& out) { keep(out); });
  return;
#endif
  for (const auto& in : inputs) keep(block.step(in));
  block.reset();
  const std::string label = case_name + " steps=" + std::to_string(inputs.size());
  CALLGRIND_ZERO_STATS;
  CALLGRIND_TOGGLE_COLLECT;
  for (const auto& in : inputs) keep(block.step(in));
  CALLGRIND_TOGGLE_COLLECT;
  CALLGRIND_DUMP_STATS_AT(label.c_str());
  std::printf("%s\n", label.c_str());
}

/// As count_steps, but counts only the steps k with `selected[k]` (e.g. the steps of a
/// multi-rate block that run its slow loops), so that the costliest step of a cycle is
/// seen apart from the mean. Collection is switched on and off around each selected step,
/// so each count includes part of two client requests as well (9 instructions more per step
/// than count_steps' loop; the same for every case counted this way).
template <class B>
[[gnu::noinline]] void count_selected_steps(const std::string& case_name, B& block, const std::vector<typename B::input>& inputs,
                                            const std::vector<bool>& selected) {
  if (selected.size() != inputs.size()) {
    std::fprintf(stderr, "icount: %s: %zu selections for %zu inputs\n", case_name.c_str(), selected.size(), inputs.size());
    std::exit(1);
  }
#if defined(SPOOL_STEP_TIMING)
  timing::time_steps(case_name, block, inputs, &selected, [](const auto& out) { keep(out); });
  return;
#endif
  for (const auto& in : inputs) keep(block.step(in));
  block.reset();
  std::size_t n = 0;
  for (std::size_t k = 0; k < inputs.size(); ++k) n += selected[k] ? 1 : 0;
  const std::string label = case_name + " steps=" + std::to_string(n);
  CALLGRIND_ZERO_STATS;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    if (selected[k]) {
      CALLGRIND_TOGGLE_COLLECT;
      keep(block.step(inputs[k]));
      CALLGRIND_TOGGLE_COLLECT;
    } else {
      keep(block.step(inputs[k]));
    }
  }
  CALLGRIND_DUMP_STATS_AT(label.c_str());
  std::printf("%s\n", label.c_str());
}

}  // namespace spool::icount

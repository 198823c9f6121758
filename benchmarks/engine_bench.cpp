// Google Benchmark of the mean value engine model in time: one 1 ms ROS2 step per iteration
// over a drive at 3000 rpm (throttle between 20 % and wide open, the wastegate moving).
// "sim_s_per_s" is simulated seconds per wall second, for information (this machine is
// shared); the gated figure is the instruction count (benchmarks/icount).
#include "bench_common.hpp"

#include <cmath>
#include <cstdint>

#include "spool/plant/engine/engine_simulator.hpp"

namespace {

void BM_EngineSimulator(benchmark::State& state) {
  const spool::plant::MeanValueEngine engine;
  spool::plant::EngineSimulator sim(engine, 1e-3, 10);
  spool::plant::EngineInput u;
  u.engine_speed = 3000.0 * 3.14159265358979 / 30.0;
  std::int64_t k = 0;
  for (auto _ : state) {
    u.throttle = (k / 500) % 2 ? 100.0 : 20.0;
    u.wastegate = 0.3 + 0.2 * std::sin(static_cast<double>(k) * 6e-3);
    sim.advance(u, 1e-3);
    benchmark::DoNotOptimize(sim.state());
    ++k;
  }
  state.counters["sim_s_per_s"] = benchmark::Counter(1e-3 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

SPOOL_BENCHMARK(BM_EngineSimulator)->Name("engine_simulator/double/1ms_step");

// Google Benchmark of the mean value engine model in time: one 1 ms ROS2 step per iteration
// over a drive at 3000 rpm (throttle between 20 % and wide open, the wastegate moving).
// "sim_s_per_s" is simulated seconds per wall second, for information (this machine is
// shared); the gated figure is the instruction count (benchmarks/icount).
#include "bench_common.hpp"

#include <cmath>
#include <cstdint>

#include "spool/plant/engine/engine_simulator.hpp"
#include "spool/plant/engine/steady_state.hpp"
#include "spool/plant/engine/turbocharged_engine.hpp"
#include "spool/sim/turbo_speed_loop.hpp"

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

namespace {

// The closed-loop engine experiment over the 25 s drive cycle with wide-open throttle: the
// turbo-speed PI and the wastegate servo at 1 kHz, the electric actuator, the engine model and
// the sensors. One iteration is the whole cycle; "sim_s_per_s" is simulated seconds per wall
// second (docs/plant/engine.md quotes it against the 1500 times real time asked for).
void BM_ClosedLoopCycle(benchmark::State& state) {
  const spool::plant::MeanValueEngine engine;
  const auto cycle = spool::plant::wot_drive_cycle();
  spool::plant::EngineInput u;
  u.engine_speed = 1500.0 * 3.14159265358979 / 30.0;
  u.throttle = 20.0;
  const auto start = spool::plant::steady_state(engine, u).value().state;
  spool::plant::TurbochargedEngine plant(engine);
  const auto design = spool::sim::TurboSpeedLoop::design(plant.options().actuator, cycle).value();
  const long samples = std::lround(cycle.duration() * 1e3);
  for (auto _ : state) {
    state.PauseTiming();
    plant.set_state(start, 1.0, {});
    auto loop = design;
    state.ResumeTiming();
    for (long k = 0; k < samples; ++k) plant.advance(loop(plant.measurements(), static_cast<double>(k) * 1e-3), 1e-3);
    benchmark::DoNotOptimize(plant.engine_state());
  }
  state.counters["sim_s_per_s"] =
      benchmark::Counter(cycle.duration() * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

SPOOL_BENCHMARK(BM_ClosedLoopCycle)->Name("closed_loop/double/wot_cycle")->Unit(benchmark::kMillisecond);

// Google Benchmark of the supervisor's monitors and protections alone (spool/safety/), float and
// double: each as the supervised controller of supervised_setup.hpp designed it, stepped through
// the signals of the instruction counts' closed-loop inputs as the supervisor passes them on,
// and restarted from its designed state at their end.
// Wall time, for information; the supervised step with all of them is in cascade_bench.cpp.
#include "bench_common.hpp"

#include "supervised_setup.hpp"

#include <vector>

namespace {

using namespace spool;

template <class T>
struct Monitors {
  typename bench::BenchSupervised<T>::Coefficients designed;
  std::vector<EcuSignals<T>> inputs;
};

template <class T>
const Monitors<T>& monitors() {
  static const Monitors<T> m = [] {
    const auto s = bench::make_supervised<T>();
    return Monitors<T>{s.controller.coefficients(), bench::closed_loop_inputs<T>(s.controller, s.plant)};
  }();
  return m;
}

// one part stepped through the inputs' signals, from its designed state
template <class T, class Part, class Step>
void step_part(benchmark::State& state, const Part& designed, Step step) {
  bench::step_through(state, designed, monitors<T>().inputs, step);
}

template <class T>
void BM_TurboSpeedMonitor(benchmark::State& state) {
  step_part<T>(state, monitors<T>().designed.turbo_speed,
               [](auto& m, const EcuSignals<T>& s) { return m.step({s.turbo_speed, s.boost_pressure}); });
}
template <class T>
void BM_BoostPressureMonitor(benchmark::State& state) {
  step_part<T>(state, monitors<T>().designed.boost_pressure,
               [](auto& m, const EcuSignals<T>& s) { return m.step({s.boost_pressure}); });
}
template <class T>
void BM_PlausibilityMonitor(benchmark::State& state) {
  step_part<T>(state, monitors<T>().designed.plausibility, [](auto& m, const EcuSignals<T>& s) {
    return m.step({s.turbo_speed, s.boost_pressure, s.air_flow, s.ambient_pressure, s.ambient_temperature});
  });
}
template <class T>
void BM_ActuatorMonitor(benchmark::State& state) {
  step_part<T>(state, monitors<T>().designed.actuator, [](auto& m, const EcuSignals<T>& s) {
    return m.step({s.wastegate_raw_position, T(bench::raw_closed), T(bench::raw_open), units::Ratio<T>::from_value(T(0.5)), T(0.5)});
  });
}
template <class T>
void BM_OverspeedProtection(benchmark::State& state) {
  step_part<T>(state, monitors<T>().designed.overspeed, [](auto& m, const EcuSignals<T>& s) { return m.step({s.turbo_speed}); });
}
template <class T>
void BM_OverboostProtection(benchmark::State& state) {
  step_part<T>(state, monitors<T>().designed.overboost,
               [](auto& m, const EcuSignals<T>& s) { return m.step({s.boost_pressure, s.boost_pressure_request}); });
}
template <class T>
void BM_SurgeLimiter(benchmark::State& state) {
  step_part<T>(state, monitors<T>().designed.surge, [](auto& m, const EcuSignals<T>& s) {
    return m.step({s.boost_pressure_request, s.air_flow, s.ambient_pressure, s.ambient_temperature});
  });
}

}  // namespace

SPOOL_BENCHMARK(BM_TurboSpeedMonitor<float>)->Name("turbo_speed_monitor/float");
SPOOL_BENCHMARK(BM_TurboSpeedMonitor<double>)->Name("turbo_speed_monitor/double");
SPOOL_BENCHMARK(BM_BoostPressureMonitor<float>)->Name("boost_pressure_monitor/float");
SPOOL_BENCHMARK(BM_BoostPressureMonitor<double>)->Name("boost_pressure_monitor/double");
SPOOL_BENCHMARK(BM_PlausibilityMonitor<float>)->Name("plausibility_monitor/float");
SPOOL_BENCHMARK(BM_PlausibilityMonitor<double>)->Name("plausibility_monitor/double");
SPOOL_BENCHMARK(BM_ActuatorMonitor<float>)->Name("actuator_monitor/float");
SPOOL_BENCHMARK(BM_ActuatorMonitor<double>)->Name("actuator_monitor/double");
SPOOL_BENCHMARK(BM_OverspeedProtection<float>)->Name("overspeed_protection/float");
SPOOL_BENCHMARK(BM_OverspeedProtection<double>)->Name("overspeed_protection/double");
SPOOL_BENCHMARK(BM_OverboostProtection<float>)->Name("overboost_protection/float");
SPOOL_BENCHMARK(BM_OverboostProtection<double>)->Name("overboost_protection/double");
SPOOL_BENCHMARK(BM_SurgeLimiter<float>)->Name("surge_limiter/float");
SPOOL_BENCHMARK(BM_SurgeLimiter<double>)->Name("surge_limiter/double");

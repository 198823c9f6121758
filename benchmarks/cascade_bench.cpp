// Google Benchmark of the composed boost controller's 1 ms step (boost loop, speed loop and
// compensator every tenth step, the servo every step), float and double, with the servo's end
// stops known. Wall time, for information.
#include "bench_common.hpp"

#include "boost_controller_setup.hpp"

namespace {

using namespace spool;
using namespace spool::units;
using spool::bench::values;

template <class T>
void BM_BoostController(benchmark::State& state) {
  auto c = spool::bench::make_boost_controller<T>();
  const auto p = values<T>(150e3, 210e3, 1), w = values<T>(9000, 16000, 2), x = values<T>(0.14, 0.8, 3);
  EcuSignals<T> s{};
  s.boost_pressure_request = Pressure<T>::from_value(T(200e3));
  s.air_flow_request = MassFlow<T>::from_value(T(0.08));
  s.air_flow = MassFlow<T>::from_value(T(0.08));
  s.fuel_flow = MassFlow<T>::from_value(T(0.0054));
  s.ambient_pressure = Pressure<T>::from_value(T(101.3e3));
  s.ambient_temperature = Temperature<T>::from_value(T(293));
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 1023;
    s.boost_pressure = Pressure<T>::from_value(p[k]);
    s.turbo_speed = AngularVelocity<T>::from_value(w[k]);
    s.wastegate_raw_position = x[k];
    benchmark::DoNotOptimize(c.step(s));
    benchmark::ClobberMemory();
  }
}

}  // namespace

SPOOL_BENCHMARK(BM_BoostController<float>)->Name("boost_controller/float/1ms_step");
SPOOL_BENCHMARK(BM_BoostController<double>)->Name("boost_controller/double/1ms_step");

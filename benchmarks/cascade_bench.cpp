// Google Benchmark of the composed boost controller's 1 ms step (boost loop, speed loop and
// compensator every tenth step, the servo every step), float and double, with the servo's end
// stops known. Wall time, for information.
#include "bench_common.hpp"

#include "spool/cascade/design_boost_controller.hpp"
#include "spool/compensator/empirical_compensator.hpp"
#include "spool/setpoint/zero_slope_setpoint.hpp"

namespace {

using namespace spool;
using namespace spool::units;
using spool::bench::values;

template <class T>
using Controller = BoostController<ZeroSlopeSetpoint<T>, ConditionalIntegrator<T>, EmpiricalCompensator<T>>;

template <class T>
Controller<T> make() {
  const auto f1 = design_zero_slope_setpoint<T>({rad_per_s(22896.0), 5.19, kelvin(298.0), 2.35}, rad_per_s(21750.0)).value();
  const auto comp = design_empirical_compensator<T>({54364.7, 5167.41, 2.8396, 109543.0, -2022.37, kg_per_s(0.03), kg_per_s(0.113)}).value();
  BoostTuning t;
  t.speed_ceiling = rad_per_s(21750.0);
  const auto d = design_boost_controller<Controller<T>>(f1, comp, {{-5e4, 0.5, 0.0}, {15.0, 0.1, 0.0}, {16.0, ms(20.0), ms(2.0)}}, t).value();
  auto servo = d.controller.servo();
  servo.reset(T(0.12), T(0.84));
  return Controller<T>(d.controller.boost_loop(), d.controller.speed_loop(), servo);
}

template <class T>
void BM_BoostController(benchmark::State& state) {
  auto c = make<T>();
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

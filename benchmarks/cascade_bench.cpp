// Google Benchmark of the composed boost controller's 1 ms step (boost loop, speed loop and
// compensator every tenth step, the servo every step), float and double, with the servo's end
// stops known; of the same inside the supervisor (every monitor and protection at 1 ms), and of
// the baseline (a wastegate table and a PID on boost pressure) with the same servo, both driven
// by the instruction counts' closed-loop inputs, as is boost_step's default cascade (the physical
// set point and the IMC F_boost with the rise phase). Wall time, for information.
#include "bench_common.hpp"

#include "boost_controller_setup.hpp"
#include "spool/cascade/baseline_controller.hpp"
#include "supervised_setup.hpp"

#include <vector>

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
  s.air_flow_achievable = MassFlow<T>::from_value(T(0.08));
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

// a controller's own step, for spool::bench::step_through
constexpr auto controller_step = [](auto& c, const auto& in) { return c.step(in); };

template <class T>
void BM_SupervisedController(benchmark::State& state) {
  const auto s = spool::bench::make_supervised<T>();
  spool::bench::step_through(state, s.controller, spool::bench::closed_loop_inputs<T>(s.controller, s.plant), controller_step);
}

template <class T>
void BM_RisePhaseController(benchmark::State& state) {
  const auto c = spool::bench::make_rise_phase_controller<T>();
  spool::bench::step_through(state, c, spool::bench::closed_loop_inputs<T>(c), controller_step);
}

template <class T>
void BM_BaselineController(benchmark::State& state) {
  using B = BaselineController<T, 2, 2>;
  // the small plant's steady wastegate positions for 150 and 200 kPa at every engine speed, and
  // its path from wastegate position to boost pressure near 150 kPa (opening lowers it)
  const auto table = make_table2d<T, 2, 2>({100.0, 600.0}, {150e3, 200e3}, {{{0.48, 0.02}, {0.48, 0.02}}}).value();
  const auto d = design_baseline_controller<B>(table, {-8.8e4, 0.35, 0.05}, {16.0, ms(20.0), ms(2.0)}, BaselineTuning{}).value();
  auto servo = d.controller.servo();
  servo.reset(T(spool::bench::raw_closed), T(spool::bench::raw_open));
  const B start(d.controller.loop(), servo);
  spool::bench::step_through(state, start, spool::bench::closed_loop_inputs<T>(start), controller_step);
}

}  // namespace

SPOOL_BENCHMARK(BM_BoostController<float>)->Name("boost_controller/float/1ms_step");
SPOOL_BENCHMARK(BM_BoostController<double>)->Name("boost_controller/double/1ms_step");
SPOOL_BENCHMARK(BM_RisePhaseController<float>)->Name("boost_controller_rise_phase/float/1ms_step");
SPOOL_BENCHMARK(BM_RisePhaseController<double>)->Name("boost_controller_rise_phase/double/1ms_step");
SPOOL_BENCHMARK(BM_SupervisedController<float>)->Name("supervised/float/1ms_step");
SPOOL_BENCHMARK(BM_SupervisedController<double>)->Name("supervised/double/1ms_step");
SPOOL_BENCHMARK(BM_BaselineController<float>)->Name("baseline/float/1ms_step");
SPOOL_BENCHMARK(BM_BaselineController<double>)->Name("baseline/double/1ms_step");

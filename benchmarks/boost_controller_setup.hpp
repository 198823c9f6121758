// The composed boost controller the benchmarks measure: the zero-slope set point (4.14), the
// conditional integrator (4.26), the empirical compensator (4.36) and the speed loop with its
// reference fed forward, the electric wastegate servo at 1 ms and the loops at 10 ms, with
// the servo's end stops already known (an ECU learns them at key-on). Parameters of the VEP4
// engine's fit, as in examples/boost_step.
#pragma once

#include "spool/cascade/design_boost_controller.hpp"
#include "spool/compensator/empirical_compensator.hpp"
#include "spool/setpoint/zero_slope_setpoint.hpp"

namespace spool::bench {

template <class T>
using BenchBoostController = BoostController<ZeroSlopeSetpoint<T>, ConditionalIntegrator<T>, EmpiricalCompensator<T>>;

/// The servo's end stops in sensor units: closed, open.
inline constexpr double raw_closed = 0.12, raw_open = 0.84;

template <class T>
BenchBoostController<T> make_boost_controller() {
  using namespace spool::units;
  const auto f1 = design_zero_slope_setpoint<T>({rad_per_s(22896.0), 5.19, kelvin(298.0), 2.35}, rad_per_s(21750.0)).value();
  const auto comp =
      design_empirical_compensator<T>({54364.7, 5167.41, 2.8396, 109543.0, -2022.37, kg_per_s(0.03), kg_per_s(0.113)}).value();
  BoostTuning t;
  t.speed_ceiling = rad_per_s(21750.0);
  const auto d = design_boost_controller<BenchBoostController<T>>(
                     f1, comp, {{-5e4, 0.5, 0.0}, {15.0, 0.1, 0.0}, {16.0, ms(20.0), ms(2.0)}}, t)
                     .value();
  auto servo = d.controller.servo();
  servo.reset(T(raw_closed), T(raw_open));
  return BenchBoostController<T>(d.controller.boost_loop(), d.controller.speed_loop(), servo);
}

}  // namespace spool::bench

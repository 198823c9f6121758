// The composed boost controller the benchmarks measure: the zero-slope set point (4.14), the
// conditional integrator (4.26), the empirical compensator (4.36) and the speed loop with its
// reference fed forward, the electric wastegate servo at 1 ms and the loops at 10 ms, with
// the servo's end stops already known (an ECU learns them at key-on). Parameters of the VEP4
// engine's fit, as in examples/boost_step. Beside it, boost_step's default structure: the physical
// set point (4.13) fitted to the engine, the IMC F_boost (4.24) with the rise phase, with this
// file's compensator coefficients and servo.
#pragma once

#include "spool/cascade/design_boost_controller.hpp"
#include "spool/cascade/rise_phase.hpp"
#include "spool/compensator/empirical_compensator.hpp"
#include "spool/setpoint/physical_setpoint.hpp"
#include "spool/setpoint/zero_slope_setpoint.hpp"

namespace spool::bench {

template <class T>
using BenchBoostController = BoostController<ZeroSlopeSetpoint<T>, ConditionalIntegrator<T>, EmpiricalCompensator<T>>;

/// The servo's end stops in sensor units: closed, open.
inline constexpr double raw_closed = 0.12, raw_open = 0.84;

template <class T>
using RisePhaseBoostController =
    BoostController<PhysicalSetpoint<T>, WithRisePhase<Pid<T, units::si::pressure, units::si::angular_velocity>>,
                    EmpiricalCompensator<T>>;

/// `Controller` designed with `f1` and `tuning`, the servo's end stops known.
template <class Controller, class F1>
Controller designed_with_stops(const F1& f1, BoostTuning tuning) {
  using namespace spool::units;
  using T = typename Controller::scalar;
  const auto comp =
      design_empirical_compensator<T>({54364.7, 5167.41, 2.8396, 109543.0, -2022.37, kg_per_s(0.03), kg_per_s(0.113)}).value();
  tuning.speed_ceiling = rad_per_s(21750.0);
  const auto d = design_boost_controller<Controller>(
                     f1, comp, {{-5e4, 0.5, 0.0}, {15.0, 0.1, 0.0}, {16.0, ms(20.0), ms(2.0)}}, tuning)
                     .value();
  auto servo = d.controller.servo();
  servo.reset(T(raw_closed), T(raw_open));
  return Controller(d.controller.boost_loop(), d.controller.speed_loop(), servo);
}

template <class T>
BenchBoostController<T> make_boost_controller() {
  using namespace spool::units;
  const auto f1 = design_zero_slope_setpoint<T>({rad_per_s(22896.0), 5.19, kelvin(298.0), 2.35}, rad_per_s(21750.0)).value();
  return designed_with_stops<BenchBoostController<T>>(f1, BoostTuning{});
}

/// boost_step's default structure; c1, c2, c3 of (4.13) as boost_step fits them to the engine's
/// steady states (every engine speed and load of its calibration; it prints them)
template <class T>
RisePhaseBoostController<T> make_rise_phase_controller() {
  const auto f1 = design_physical_setpoint<T>({3.422e-4, 25.11, -4.639e6}, units::rad_per_s(21750.0)).value();
  return designed_with_stops<RisePhaseBoostController<T>>(f1, rise_phase_tuning());
}

}  // namespace spool::bench

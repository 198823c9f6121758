// The composed controllers the cascade and safety tests share: the thesis' cascade (zero-slope
// set point, conditional integrator, empirical compensator) designed from round-number models,
// the same cascade with the physical set point (4.13) and its speed written out, the ECU signals
// of one operating point, and the servo's start-up search run on the actuator model.
#pragma once

#include "spool/cascade/boost_controller.hpp"
#include "spool/cascade/design_boost_controller.hpp"
#include "spool/compensator/empirical_compensator.hpp"
#include "spool/plant/electric_actuator.hpp"
#include "spool/setpoint/physical_setpoint.hpp"
#include "spool/setpoint/zero_slope_setpoint.hpp"
#include "spool/turbo/gas.hpp"

#include "compensator/test_compensators.hpp"

#include <cmath>

namespace spool::test {

template <class T> using ThesisController = BoostController<ZeroSlopeSetpoint<T>, ConditionalIntegrator<T>, EmpiricalCompensator<T>>;

constexpr double w_max = 20000.0, pi_max = 3.0, exponent = 2.0, t_ref = 298.0, ceiling = 18000.0;

template <class T>
ZeroSlopeSetpoint<T> zero_slope() {
  return design_zero_slope_setpoint<T>({units::rad_per_s(w_max), pi_max, units::kelvin(t_ref), exponent}, units::rad_per_s(ceiling)).value();
}
// (4.16), written out: N = N_max ((Pi - 1) / (Pi_max - 1))^(1/e) sqrt(T_01 / T_ref)
inline double zero_slope_speed(double p_ref, double p01, double t01) {
  return w_max * std::pow((p_ref / p01 - 1) / (pi_max - 1), 1 / exponent) * std::sqrt(t01 / t_ref);
}

/// (4.13) with c1, c2, c3 of a compressor of this size; its speeds are below the ceiling
inline const PhysicalSetpointParameters physical_law{8.5e-4, 2.6e1, -1.3e6};
/// (4.13) written out: rho cp T01 (Pi^k - 1) = c1 w^2 + c2 m w + c3 m^2, solved for w
inline double physical_speed(double p_ref, double m, double p01 = 100e3, double t01 = 298.0) {
  const auto gas = air<double>();
  const double rho = p01 / (gas.R.value() * t01);
  const double energy = rho * gas.cp().value() * t01 * (std::pow(p_ref / p01, gas.isentropic_exponent()) - 1.0);
  const auto& c = physical_law;
  return (-c.c2 * m + std::sqrt(c.c2 * c.c2 * m * m - 4.0 * c.c1 * (c.c3 * m * m - energy))) / (2.0 * c.c1);
}

const ActuatorMotor motor{16.0, units::ms(20.0), units::ms(2.0)};
/// (5.2) T_t 0.5 s, (5.1) K_p 15 Pa per rad/s and T_p 0.1 s, the motor above
inline const BoostPlantModels plant_models{{-5e4, 0.5, 0.0}, {15.0, 0.1, 0.0}, motor};

template <class T>
ThesisController<T> thesis_controller() {
  const BoostPlantModels& m = plant_models;
  BoostTuning t;
  t.speed_ceiling = units::rad_per_s(ceiling);
  auto comp = design_empirical_compensator<T>(test::empirical_compensator).value();
  return design_boost_controller<ThesisController<T>>(zero_slope<T>(), comp, m, t).value().controller;
}

/// The same cascade with the rise phase around its F_boost (K_p 15 Pa per rad/s, T_h 55 ms), the
/// conditional integrator or another.
template <class T, class FBoost = ConditionalIntegrator<T>>
using RiseController = BoostController<ZeroSlopeSetpoint<T>, WithRisePhase<FBoost>, EmpiricalCompensator<T>>;

template <class T, class FBoost = ConditionalIntegrator<T>>
RiseController<T, FBoost> rise_controller() {
  BoostTuning t;
  t.speed_ceiling = units::rad_per_s(ceiling);
  auto comp = design_empirical_compensator<T>(test::empirical_compensator).value();
  return design_boost_controller<RiseController<T, FBoost>>(zero_slope<T>(), comp, plant_models, t).value().controller;
}

/// The same cascade with the physical set point (4.13) of `physical_law`, which reads the air-flow
/// request, and f_turb at the flow `Flow` chooses.
template <class T, CompensatorAirFlow Flow = CompensatorAirFlow::achievable>
using PhysicalController = BoostController<PhysicalSetpoint<T>, ConditionalIntegrator<T>, EmpiricalCompensator<T>,
                                           WastegateServo<T>, 10, EcuSignals<T>,
                                           SpeedLoopStructure::reference_feedforward, Flow>;

template <class T, CompensatorAirFlow Flow = CompensatorAirFlow::achievable>
PhysicalController<T, Flow> physical_controller() {
  BoostTuning t;
  t.speed_ceiling = units::rad_per_s(ceiling);
  auto comp = design_empirical_compensator<T>(test::empirical_compensator).value();
  const PhysicalSetpoint<T> f1(physical_law, units::rad_per_s(ceiling));
  return design_boost_controller<PhysicalController<T, Flow>>(f1, comp, plant_models, t).value().controller;
}

template <class T>
EcuSignals<T> signals(double p_ref, double p, double n_t, double raw) {
  EcuSignals<T> s{};
  s.boost_pressure_request = units::Pressure<T>::from_value(T(p_ref));
  s.air_flow_request = units::MassFlow<T>::from_value(T(0.08));
  s.air_flow_achievable = units::MassFlow<T>::from_value(T(0.08));
  s.boost_pressure = units::Pressure<T>::from_value(T(p));
  s.turbo_speed = units::AngularVelocity<T>::from_value(T(n_t));
  s.air_flow = units::MassFlow<T>::from_value(T(0.08));
  s.fuel_flow = units::MassFlow<T>::from_value(T(0.08 / 14.7));
  s.ambient_pressure = units::Pressure<T>::from_value(T(100e3));
  s.ambient_temperature = units::Temperature<T>::from_value(T(298));
  s.wastegate_raw_position = T(raw);
  s.engine_speed = units::AngularVelocity<T>::from_value(T(314.0));
  return s;
}

/// Steps `c` on the actuator model through the servo's start-up search (at most 10 s), each step
/// on the signals `at(raw position reading)`; true once the servo runs.
template <class C, class At>
bool finish_search(C& c, plant::ElectricActuator& actuator, At at) {
  for (long k = 0; k < 10000 && c.servo().mode() == ServoMode::searching; ++k) {
    const auto y = c.step(at(actuator.sensor()));
    actuator.step(static_cast<double>(y.duty), 1e-3);
  }
  return c.servo().mode() == ServoMode::running;
}

}  // namespace spool::test

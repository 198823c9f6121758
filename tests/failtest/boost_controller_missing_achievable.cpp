// ok: a bundle without the achievable air-flow request, with f_turb at the air-mass meter's flow.
// ko: the same bundle with the default compensator flow, which reads it.
#include "spool/cascade/boost_controller.hpp"
#include "spool/compensator/empirical_compensator.hpp"
#include "spool/control/conditional_integrator.hpp"
#include "spool/setpoint/zero_slope_setpoint.hpp"

struct Signals {
  spool::units::Pressure<float> boost_pressure_request, boost_pressure, ambient_pressure;
  spool::units::MassFlow<float> air_flow_request, air_flow, fuel_flow;
  spool::units::AngularVelocity<float> turbo_speed;
  spool::units::Temperature<float> ambient_temperature;
  float wastegate_raw_position;
};

#ifndef SPOOL_FAILTEST_KO
constexpr auto air_flow = spool::CompensatorAirFlow::measured;
#else
constexpr auto air_flow = spool::CompensatorAirFlow::achievable;
#endif

spool::BoostController<spool::ZeroSlopeSetpoint<float>, spool::ConditionalIntegrator<float>, spool::EmpiricalCompensator<float>,
                       spool::WastegateServo<float>, 10, Signals, spool::SpeedLoopStructure::reference_feedforward, air_flow>
    controller;

// ok: the boost controller on the ECU's signals. ko: a bundle without the turbo speed.
#include "spool/cascade/boost_controller.hpp"
#include "spool/compensator/empirical_compensator.hpp"
#include "spool/control/conditional_integrator.hpp"
#include "spool/setpoint/zero_slope_setpoint.hpp"

struct Signals {
  spool::units::Pressure<float> boost_pressure_request, boost_pressure, ambient_pressure;
  spool::units::MassFlow<float> air_flow_request, air_flow_achievable, air_flow, fuel_flow;
#ifndef SPOOL_FAILTEST_KO
  spool::units::AngularVelocity<float> turbo_speed;
#endif
  spool::units::Temperature<float> ambient_temperature;
  float wastegate_raw_position;
};

spool::BoostController<spool::ZeroSlopeSetpoint<float>, spool::ConditionalIntegrator<float>, spool::EmpiricalCompensator<float>,
                       spool::WastegateServo<float>, 10, Signals>
    controller;

// The composed boost controller's 1 ms step as an ECU task calls it: one function, the
// controller a static object. Its translation unit (controller_step.cpp) holds only run-time
// code: its size and stack are the controller's own.
#pragma once

#include "spool/cascade/boost_controller.hpp"
#include "spool/compensator/empirical_compensator.hpp"
#include "spool/control/conditional_integrator.hpp"
#include "spool/detail/flatten.hpp"
#include "spool/setpoint/zero_slope_setpoint.hpp"

namespace spool::m4 {
using Controller = BoostController<ZeroSlopeSetpoint<float>, ConditionalIntegrator<float>, EmpiricalCompensator<float>>;
}  // namespace spool::m4

/// The controller the task steps: designed at start-up, then only stepped.
extern spool::m4::Controller spool_controller;

/// One 1 ms step of `spool_controller`.
extern "C" void spool_controller_step(const spool::EcuSignals<float>* in, spool::m4::Controller::output* out);

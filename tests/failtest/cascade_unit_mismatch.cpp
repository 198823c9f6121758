// ok: a speed loop's wastegate position drives the servo's set point (both units::Ratio).
// ko: a PID on boost pressure (its command a pressure) cannot drive the servo's set point.
#include "spool/compose/cascade.hpp"
#include "spool/control/pid.hpp"
#include "spool/servo/wastegate_servo.hpp"

#ifndef SPOOL_FAILTEST_KO
using Outer = spool::Pid<float, spool::units::si::pressure, spool::units::si::dimensionless>;
#else
using Outer = spool::Pid<float, spool::units::si::pressure, spool::units::si::pressure>;
#endif

spool::Cascade<Outer, spool::WastegateServo<float>> c;

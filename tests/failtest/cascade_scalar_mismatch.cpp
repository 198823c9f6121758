// ok: a float PID drives a float servo. ko: a double PID cannot drive a float servo.
#include "spool/compose/cascade.hpp"
#include "spool/control/pid.hpp"
#include "spool/servo/wastegate_servo.hpp"

#ifndef SPOOL_FAILTEST_KO
using Outer = spool::Pid<float>;
#else
using Outer = spool::Pid<double>;
#endif

spool::Cascade<Outer, spool::WastegateServo<float>> c;

#include "controller_step.hpp"

spool::m4::Controller spool_controller;

// Flattened (BoostController::step is too): every call the step makes into spool's blocks is
// inlined into this one function, as a hand-written ECU task would be. At -Os, GCC otherwise
// leaves each block's step out of line, and the calls and their frames cost more instructions
// and more stack (docs/performance.md, "On a Cortex-M4F"; -DSPOOL_FLATTEN= builds it so). The
// C library's functions stay calls.
extern "C" SPOOL_FLATTEN void spool_controller_step(const spool::EcuSignals<float>* in, spool::m4::Controller::output* out) {
  *out = spool_controller.step(*in);
}

#include "controller_step.hpp"

spool::m4::Controller spool_controller;

extern "C" void spool_controller_step(const spool::EcuSignals<float>* in, spool::m4::Controller::output* out) {
  *out = spool_controller.step(*in);
}

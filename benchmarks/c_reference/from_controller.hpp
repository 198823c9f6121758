// The C reference's parameters (boost_controller.h) copied from a designed C++ controller:
// every coefficient as the C++ blocks hold it, so that both compute with the same numbers.
#pragma once

extern "C" {
#include "c_reference/boost_controller.h"
}

#include "boost_controller_setup.hpp"

namespace spool::bench {

inline spool_c_parameters c_reference_parameters(const BenchBoostController<float>& controller) {
  spool_c_parameters p{};
  const auto& boost = controller.boost_loop();
  const auto f1 = boost.setpoint().coefficients();
  p.w_max = f1.max_map_speed;
  p.inv_span = f1.inv_pressure_ratio_span;
  p.inv_exponent = f1.inv_exponent;
  p.t_ref = f1.reference_temperature;
  p.setpoint_max = f1.max_speed;
  const auto& ci = boost.correction().coefficients();
  p.ci_ki_ts = ci.ki_ts;
  p.ci_closed_limit = ci.closed_limit;
  p.ci_open_limit = ci.open_limit;
  p.ci_min = ci.out_min;
  p.ci_max = ci.out_max;
  p.ci_hold_samples = ci.hold_samples;
  p.ceiling = boost.ceiling();
  p.inner_band = boost.inner_band();

  const auto& speed = controller.speed_loop();
  const auto& pid = speed.pid().coefficients();
  p.kp = pid.kp;
  p.ki = pid.ki;
  p.ad = pid.ad;
  p.bd = pid.bd;
  p.kb = pid.kb;
  p.u_min = pid.u_min;
  p.u_max = pid.u_max;
  p.i_min = pid.i_min;
  p.i_max = pid.i_max;
  p.derivative_on_measurement = pid.derivative_on_measurement;
  const auto comp = speed.compensator().coefficients();
  p.a1 = comp.a1;
  p.a2 = comp.a2;
  p.b = comp.b;
  p.c1 = comp.c1;
  p.c2 = comp.c2;
  p.m_min = comp.min_air_flow;
  p.m_max = comp.max_air_flow;
  p.exp_minus_b = comp.exp_minus_b;

  const auto& s = controller.servo().coefficients();
  p.f11 = s.f11;
  p.f21 = s.f21;
  p.g1 = s.g1;
  p.g2 = s.g2;
  p.m1 = s.m1;
  p.m2 = s.m2;
  p.l1 = s.l1;
  p.l2 = s.l2;
  p.servo_ki = s.ki;
  p.i_limit = s.i_limit;
  p.i_deadband = s.i_deadband;
  p.i_zone = s.i_zone;
  p.pwm_min = s.pwm_min;
  p.pwm_max = s.pwm_max;
  p.idle = s.idle;
  p.polarity = s.polarity;
  p.servo_u_min = s.u_min;
  p.servo_u_max = s.u_max;
  p.soft_speed = s.soft_speed;
  p.soft_decel = s.soft_decel;
  p.soft_lookahead = s.soft_lookahead;
  p.soft_pwm = s.soft_pwm;
  p.soft_min_speed = s.soft_min_speed;
  p.soft_landing = s.soft_landing;
  p.sealing = s.sealing;
  p.seal_setpoint = s.seal_setpoint;
  p.seal_start = s.seal_start;
  p.seal_pwm = s.seal_pwm;
  p.seal_ramp_step = s.seal_ramp_step;
  p.seal_max_samples = s.seal_max_samples;
  p.fault_duty = s.fault_duty;
  p.position_filter_pole = s.filter.pole();
  const auto& search = s.search.coefficients();
  p.search_ts = search.ts;
  p.sweep_pwm = search.sweep_pwm;
  p.min_movement = search.min_movement;
  p.min_span = search.min_span;
  p.timeout_samples = search.timeout_samples;
  p.search_filter_pole = search.filter.pole();
  const auto& cusum = search.cusum.coefficients();
  p.cusum_threshold = cusum.threshold;
  p.cusum_drift = cusum.drift;
  p.cusum_signal_threshold = cusum.signal_threshold;
  p.cusum_below_threshold = cusum.residual == CusumResidual::below_threshold;
  p.cusum_latch = cusum.latch;
  p.slow_divider = BenchBoostController<float>::slow_divider;
  return p;
}

inline spool_c_signals c_reference_signals(const EcuSignals<float>& s) {
  return {s.boost_pressure_request.value(), s.air_flow_request.value(),    s.air_flow_achievable.value(),
          s.boost_pressure.value(),         s.turbo_speed.value(),         s.air_flow.value(),
          s.fuel_flow.value(),              s.ambient_pressure.value(),    s.ambient_temperature.value(),
          s.wastegate_raw_position};
}

}  // namespace spool::bench

/* The complete boost controller step written by hand in C: the physical reference that the
 * composed C++ controller (benchmarks/boost_controller_setup.hpp) is counted against.
 *
 * The same controller and the same arithmetic, operation for operation and in float: the
 * zero-slope set point (4.16), the conditional integrator (4.26) and the turbo-overspeed
 * ceiling every `slow_divider` steps, the speed loop with its reference fed forward through
 * the empirical compensator's inverse (4.36), and every step the electric wastegate servo
 * (Kalman update and prediction (4.49), LQ state feedback (4.52) with its integrator, soft
 * landing, sealing, and the end-stop search at start-up). No units, no templates, no blocks:
 * one struct of parameters, one of state, one function. The instruction-count harness checks
 * that it gives all ten of the C++ controller's outputs to the bit, on every input it runs.
 *
 * The parameters are the designed controller's coefficients, copied from it
 * (benchmarks/c_reference/from_controller.hpp); nothing is designed here. */
#ifndef SPOOL_C_REFERENCE_BOOST_CONTROLLER_H
#define SPOOL_C_REFERENCE_BOOST_CONTROLLER_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

enum { SPOOL_C_SEARCH_WINDOW = 20 };

/* the same values as spool::ServoMode, spool::CompensatorSaturation, spool::EndStopSearchState */
enum { SPOOL_C_SEARCHING = 0, SPOOL_C_RUNNING = 1, SPOOL_C_FAULT = 2 };
enum { SPOOL_C_SAT_NONE = 0, SPOOL_C_SAT_CLOSED = 1, SPOOL_C_SAT_OPEN = 2 };
enum {
  SPOOL_C_UP_SWEEP = 0,
  SPOOL_C_DOWN_SWEEP = 1,
  SPOOL_C_SEARCH_DONE = 2,
  SPOOL_C_FAULT_NO_MOVEMENT = 3,
  SPOOL_C_FAULT_STOPS_TOO_CLOSE = 4,
  SPOOL_C_FAULT_TIMEOUT = 5
};

typedef struct {
  /* f1: N = w_max ((Pi - 1) inv_span)^inv_exponent sqrt(T01 / t_ref), within [0, setpoint_max] */
  float w_max, inv_span, inv_exponent, t_ref, setpoint_max;
  /* F_boost: the conditional integrator */
  float ci_ki_ts, ci_closed_limit, ci_open_limit, ci_min, ci_max;
  uint32_t ci_hold_samples;
  /* the boost loop: the overspeed ceiling, and the band outside which F_boost stands still */
  float ceiling, inner_band;
  /* F_speed: the PID of (4.46) */
  float kp, ki, ad, bd, kb, u_min, u_max, i_min, i_max;
  bool derivative_on_measurement;
  /* f_turb: N = a(m) exp(-b u) + c(m), a = a1 m + a2, c = c1 m + c2, m within [m_min, m_max] */
  float a1, a2, b, c1, c2, m_min, m_max, exp_minus_b;
  /* the servo */
  float f11, f21, g1, g2, m1, m2, l1, l2, servo_ki, i_limit, i_deadband, i_zone;
  float pwm_min, pwm_max, idle, polarity;
  float servo_u_min, servo_u_max; /* the servo motor input's range, + towards open */
  float soft_speed, soft_decel, soft_lookahead, soft_pwm, soft_min_speed;
  bool soft_landing, sealing;
  float seal_setpoint, seal_start, seal_pwm, seal_ramp_step;
  long seal_max_samples;
  float fault_duty, position_filter_pole;
  /* the end-stop search and its CUSUM rest detector */
  float search_ts, sweep_pwm, min_movement, min_span;
  long timeout_samples;
  float search_filter_pole, cusum_threshold, cusum_drift, cusum_signal_threshold;
  bool cusum_below_threshold, cusum_latch;
  uint32_t slow_divider;
} spool_c_parameters;

typedef struct {
  /* the slow loops */
  uint32_t phase;
  float last_position;
  float setpoint_last;
  float ci_i;
  uint32_t ci_blocked;
  float correction_applied;
  float pid_i, pid_d, pid_d_prev, pid_v, pid_u;
  bool pid_primed;
  float last_reference;
  bool reference_primed;
  int last_saturation;
  /* their outputs, held between runs */
  float reference, feedforward, correction, position, virtual_speed;
  int saturation;
  bool at_ceiling;
  /* the servo */
  int mode;
  uint16_t status;
  float x1, x2, i, y, r, raw_closed, inv_span_servo, filter_y;
  long seal_count;
  bool seal_backed_off, primed;
  /* the end-stop search */
  int search_state;
  float history[SPOOL_C_SEARCH_WINDOW];
  size_t filled, head;
  long samples;
  float open, closed, last, lo, hi, search_filter_y;
  bool search_primed;
  float cusum_t;
  bool cusum_alarm;
} spool_c_state;

typedef struct {
  spool_c_parameters p;
  spool_c_state s;
} spool_c_controller;

/* the ECU's signals, SI units; the position reading in sensor units */
typedef struct {
  float boost_pressure_request, air_flow_request, air_flow_achievable, boost_pressure, turbo_speed, air_flow, fuel_flow,
      ambient_pressure, ambient_temperature, wastegate_raw_position;
} spool_c_signals;

typedef struct {
  float duty, wastegate_request, turbo_speed_reference, turbo_speed_feedforward, turbo_speed_correction, virtual_speed;
  int saturation;
  bool at_ceiling;
  uint8_t servo_mode;
  uint16_t servo_status;
} spool_c_output;

/* Back to the start: the loops at rest, the servo searching for its end stops or, with
 * stops_known, running between the readings given. */
void spool_c_reset(spool_c_controller* c, bool stops_known, float raw_closed, float raw_open);

/* One 1 ms step. */
spool_c_output spool_c_step(spool_c_controller* c, const spool_c_signals* in);

#ifdef __cplusplus
}
#endif

#endif

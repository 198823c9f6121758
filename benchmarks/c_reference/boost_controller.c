/* The boost controller step by hand, in C (boost_controller.h). Each line does what the
 * library's block does, in the same order, so that the results agree to the bit: min, max
 * and clamp give what the C++ standard library's give (std::min(a, b) = b < a ? b : a,
 * std::max(a, b) = a < b ? b : a, std::clamp(v, lo, hi) = min(max(v, lo), hi), the same as
 * below for lo <= hi), which is how a NaN passes or is stopped. */
#include "boost_controller.h"

#include <math.h>

static inline float clampf(float v, float lo, float hi) { return v < lo ? lo : (hi < v ? hi : v); }
static inline float minf(float a, float b) { return b < a ? b : a; }
static inline float maxf(float a, float b) { return a < b ? b : a; }

/* ---- the speed loop's PID (4.46) --------------------------------------------------------- */

static void pid_reset(const spool_c_parameters* p, spool_c_state* s, float u0) {
  s->pid_i = clampf(0.0f, p->i_min, p->i_max);
  s->pid_d = 0.0f;
  s->pid_d_prev = 0.0f;
  s->pid_v = s->pid_u = s->pid_i;
  s->pid_primed = false;
  if (!isfinite(u0)) return;
  s->pid_v = s->pid_u = clampf(u0, p->u_min, p->u_max);
  s->pid_i = clampf(s->pid_u, p->i_min, p->i_max);
}

static float pid_step(const spool_c_parameters* p, spool_c_state* s, float r, float y, bool integrate) {
  if (!isfinite(r) || !isfinite(y)) return s->pid_u;
  const float e = r - y;
  const float d_in = p->derivative_on_measurement ? -y : e;
  const float d_prev = s->pid_primed ? s->pid_d_prev : d_in;
  const float pp = p->kp * e;
  const float i = integrate ? s->pid_i + p->ki * e : s->pid_i;
  const float d = p->ad * s->pid_d + p->bd * (d_in - d_prev);
  const float v = pp + i + d;
  if (!isfinite(v) || !isfinite(i) || !isfinite(d)) {
    s->pid_d_prev = d_in;
    s->pid_d = 0.0f;
    s->pid_primed = true;
    return s->pid_u;
  }
  const float u = clampf(v, p->u_min, p->u_max);
  s->pid_i = integrate ? clampf(i + p->kb * (u - v), p->i_min, p->i_max) : i;
  s->pid_d = d;
  s->pid_d_prev = d_in;
  s->pid_primed = true;
  s->pid_v = v;
  s->pid_u = u;
  return u;
}

/* ---- f_turb and its inverse (4.36) ------------------------------------------------------- */

static void laws(const spool_c_parameters* p, float air_flow, float* a, float* c) {
  const float m = isnan(air_flow) ? p->m_min : clampf(air_flow, p->m_min, p->m_max);
  *a = p->a1 * m + p->a2;
  *c = p->c1 * m + p->c2;
}

static float f_turb(const spool_c_parameters* p, float position, float air_flow) {
  const float u = isnan(position) ? 1.0f : clampf(position, 0.0f, 1.0f);
  float a, c;
  laws(p, air_flow, &a, &c);
  return a * expf(-p->b * u) + c;
}

/* ---- the servo's position filter and the search's ------------------------------------- */

static float lowpass(float pole, float* y, float u) {
  const float next = pole * *y + (1.0f - pole) * u;
  if (isfinite(next)) *y = next;
  return *y;
}

/* ---- the end-stop search --------------------------------------------------------------- */

static void search_reset(spool_c_state* s) {
  s->search_state = SPOOL_C_UP_SWEEP;
  s->samples = 0;
  s->filled = 0;
  s->head = 0;
  s->open = s->closed = 0.0f;
  s->lo = INFINITY;
  s->hi = -INFINITY;
  s->cusum_t = 0.0f;
  s->cusum_alarm = false;
  s->search_primed = false;
}

static bool cusum_step(const spool_c_parameters* p, spool_c_state* s, float residual) {
  float r;
  if (p->cusum_below_threshold) {
    r = fabsf(residual) < p->cusum_signal_threshold ? 1.0f : -1.0f;
  } else {
    if (!isfinite(residual)) return s->cusum_alarm;
    r = residual;
  }
  s->cusum_t = clampf(s->cusum_t + r - p->cusum_drift, 0.0f, p->cusum_threshold);
  s->cusum_alarm = (p->cusum_latch && s->cusum_alarm) || s->cusum_t >= p->cusum_threshold;
  return s->cusum_alarm;
}

static float search_fail(spool_c_state* s, int state) {
  s->search_state = state;
  return 0.0f;
}

/* the duty offset from idle, + towards open */
static float search_step(const spool_c_parameters* p, spool_c_state* s, float raw) {
  if (s->search_state >= SPOOL_C_SEARCH_DONE) return 0.0f;
  if (++s->samples > p->timeout_samples) return search_fail(s, SPOOL_C_FAULT_TIMEOUT);
  float derivative = NAN;
  if (fabsf(raw) < 1e6f) {
    if (!s->search_primed) {
      s->search_filter_y = raw;
      s->search_primed = true;
    }
    const float y = lowpass(p->search_filter_pole, &s->search_filter_y, raw);
    s->lo = minf(s->lo, y);
    s->hi = maxf(s->hi, y);
    if (s->filled == SPOOL_C_SEARCH_WINDOW) derivative = (y - s->history[s->head]) / ((float)SPOOL_C_SEARCH_WINDOW * p->search_ts);
    s->history[s->head] = y;
    s->head = (s->head + 1) % SPOOL_C_SEARCH_WINDOW;
    s->filled = s->filled + 1 < SPOOL_C_SEARCH_WINDOW ? s->filled + 1 : SPOOL_C_SEARCH_WINDOW;
    s->last = y;
  }
  if (!cusum_step(p, s, derivative)) return s->search_state == SPOOL_C_UP_SWEEP ? p->sweep_pwm : -p->sweep_pwm;
  if (s->search_state == SPOOL_C_UP_SWEEP) {
    s->open = s->last;
    s->search_state = SPOOL_C_DOWN_SWEEP;
    s->cusum_t = 0.0f;
    s->cusum_alarm = false;
    s->filled = 0;
    return -p->sweep_pwm;
  }
  s->closed = s->last;
  if (!(s->hi - s->lo >= p->min_movement)) return search_fail(s, SPOOL_C_FAULT_NO_MOVEMENT);
  if (!(fabsf(s->open - s->closed) >= p->min_span)) return search_fail(s, SPOOL_C_FAULT_STOPS_TOO_CLOSE);
  s->search_state = SPOOL_C_SEARCH_DONE;
  return 0.0f;
}

/* ---- the servo ------------------------------------------------------------------------- */

static void servo_start_running(spool_c_state* s, float raw) {
  const float yn = (raw - s->raw_closed) * s->inv_span_servo;
  const float y0 = isfinite(yn) ? clampf(yn, -0.5f, 1.5f) : 0.0f;
  s->filter_y = y0;
  s->y = s->x2 = y0;
  s->x1 = s->i = 0.0f;
  s->r = y0;
}

static float clamp_duty(const spool_c_parameters* p, float d) {
  return isfinite(d) ? clampf(d, p->pwm_min, p->pwm_max) : p->fault_duty;
}

typedef struct {
  float duty, position;
  uint8_t mode;
  uint16_t status;
} servo_output;

static servo_output servo_step(const spool_c_parameters* p, spool_c_state* s, float set_point, float raw) {
  if (s->mode == SPOOL_C_SEARCHING) {
    const float offset = search_step(p, s, raw);
    if (s->search_state == SPOOL_C_SEARCH_DONE) {
      s->raw_closed = s->closed;
      s->inv_span_servo = 1.0f / (s->open - s->raw_closed);
      s->mode = SPOOL_C_RUNNING;
      servo_start_running(s, raw);
      s->primed = isfinite(raw);
    } else if (s->search_state > SPOOL_C_SEARCH_DONE) {
      s->mode = SPOOL_C_FAULT;
      s->status = s->search_state == SPOOL_C_FAULT_NO_MOVEMENT       ? (uint16_t)(1u << 8)
                  : s->search_state == SPOOL_C_FAULT_STOPS_TOO_CLOSE ? (uint16_t)(1u << 9)
                                                                      : (uint16_t)(1u << 10);
    } else {
      return (servo_output){clamp_duty(p, p->idle + p->polarity * offset), 0.0f, (uint8_t)s->mode, s->status};
    }
  }
  if (s->mode == SPOOL_C_FAULT) return (servo_output){p->fault_duty, s->y, (uint8_t)s->mode, s->status};

  /* the measurement; a non-finite reading is skipped and the observer predicts on */
  if (!s->primed && isfinite(raw)) {
    servo_start_running(s, raw);
    s->primed = true;
  }
  const float y_raw = (raw - s->raw_closed) * s->inv_span_servo;
  if (isfinite(y_raw)) s->y = lowpass(p->position_filter_pole, &s->filter_y, clampf(y_raw, -0.5f, 1.5f));
  if (isfinite(set_point)) s->r = clampf(set_point, 0.0f, 1.0f);
  /* Kalman update */
  const float e_obs = s->y - s->x2;
  s->x1 += p->m1 * e_obs;
  s->x2 += p->m2 * e_obs;
  const float e = s->r - s->x2;
  const float v = p->l2 * e - p->l1 * s->x1 + s->i;
  /* limits and soft landing, in motor u (+ towards open); a profile's square root only when
     the valve moves towards its stop faster than soft_min_speed */
  float lo = p->servo_u_min, hi = p->servo_u_max;
  uint16_t status = 0;
  if (p->soft_landing) {
    if (-s->x1 > p->soft_min_speed) {
      const float ahead = s->x2 + s->x1 * p->soft_lookahead;
      const float to_closed = p->soft_speed + sqrtf(2.0f * p->soft_decel * maxf(ahead, 0.0f));
      if (-s->x1 > to_closed) {
        lo = clampf(p->soft_pwm * (-s->x1 - to_closed), lo, hi);
        status |= 1u << 1;
      }
    } else if (s->x1 > p->soft_min_speed) {
      const float ahead = s->x2 + s->x1 * p->soft_lookahead;
      const float to_open = p->soft_speed + sqrtf(2.0f * p->soft_decel * maxf(1.0f - ahead, 0.0f));
      if (s->x1 > to_open) {
        hi = clampf(-p->soft_pwm * (s->x1 - to_open), lo, hi);
        status |= 1u << 1;
      }
    }
  }
  float u = clampf(v, lo, hi);
  if (u != v) status |= 1u << 0;
  /* sealing */
  const bool closed_request = s->r <= p->seal_setpoint;
  if (!closed_request) {
    s->seal_count = 0;
    s->seal_backed_off = false;
  }
  bool seal = false;
  if (p->sealing && closed_request && !s->seal_backed_off && s->y <= p->seal_start) {
    if (++s->seal_count > p->seal_max_samples) {
      s->seal_backed_off = true;
    } else {
      seal = true;
      const float share = minf(1.0f, (float)s->seal_count * p->seal_ramp_step);
      u = clampf(u - share * p->seal_pwm, p->servo_u_min, p->servo_u_max);
      status |= 1u << 2;
    }
  }
  if (s->seal_backed_off) status |= 1u << 3;
  /* conditional integration */
  const bool pushing_limit = (u < v && e > 0.0f) || (u > v && e < 0.0f);
  if (!seal && fabsf(e) > p->i_deadband && fabsf(e) < p->i_zone && !pushing_limit)
    s->i = clampf(s->i + p->servo_ki * e, -p->i_limit, p->i_limit);
  /* Kalman prediction with the u applied */
  const float x1 = p->f11 * s->x1 + p->g1 * u;
  const float x2 = p->f21 * s->x1 + s->x2 + p->g2 * u;
  if (isfinite(x1) && isfinite(x2)) {
    s->x1 = x1;
    s->x2 = x2;
  } else {
    servo_start_running(s, raw);
  }
  if (!isfinite(s->i)) s->i = 0.0f;
  s->status = status;
  return (servo_output){clamp_duty(p, p->idle + p->polarity * u), s->y, (uint8_t)s->mode, status};
}

/* ---- the controller ----------------------------------------------------------------------- */

void spool_c_reset(spool_c_controller* c, bool stops_known, float raw_closed, float raw_open) {
  const spool_c_parameters* p = &c->p;
  spool_c_state* s = &c->s;
  s->phase = 0;
  s->last_position = 1.0f;
  s->setpoint_last = 0.0f;
  s->ci_i = clampf(0.0f, p->ci_min, p->ci_max);
  s->ci_blocked = 0;
  s->correction_applied = 0.0f;
  pid_reset(p, s, NAN);
  s->last_reference = s->pid_i;  /* the first reference is added to the integrator whole */
  s->reference_primed = true;
  s->last_saturation = SPOOL_C_SAT_NONE;
  s->reference = s->feedforward = s->correction = s->position = s->virtual_speed = 0.0f;
  s->saturation = SPOOL_C_SAT_NONE;
  s->at_ceiling = false;
  s->mode = SPOOL_C_SEARCHING;
  search_reset(s);
  for (size_t k = 0; k < SPOOL_C_SEARCH_WINDOW; ++k) s->history[k] = 0.0f;  /* written before read, */
  s->last = s->search_filter_y = s->filter_y = 0.0f;                          /* but not left undefined */
  s->status = 0;
  s->x1 = s->x2 = s->i = s->y = s->r = 0.0f;
  s->raw_closed = 0.0f;
  s->inv_span_servo = 1.0f;
  s->seal_count = 0;
  s->seal_backed_off = false;
  s->primed = false;
  if (!stops_known || !isfinite(raw_closed) || !isfinite(raw_open) || raw_open == raw_closed) return;
  s->raw_closed = raw_closed;
  s->inv_span_servo = 1.0f / (raw_open - raw_closed);
  s->mode = SPOOL_C_RUNNING;
}

/* the boost and the speed loop, every slow_divider steps */
static void slow_loops(const spool_c_parameters* p, spool_c_state* s, const spool_c_signals* in) {
  /* f1 (4.16), holding its last output on a request it cannot use */
  const float p01 = in->ambient_pressure, t01 = in->ambient_temperature;
  const float pi = in->boost_pressure_request / p01;
  if (p01 > 0.0f && t01 > 0.0f && isfinite(pi) && isfinite(t01)) {
    const float w = p->w_max * powf(maxf((pi - 1.0f) * p->inv_span, 0.0f), p->inv_exponent) * sqrtf(t01 / p->t_ref);
    if (isfinite(w)) s->setpoint_last = clampf(w, 0.0f, p->setpoint_max);
  }
  const float ff = s->setpoint_last;
  /* F_boost (4.26); it stands still while the speed is far from its reference */
  const bool transient = fabsf(clampf(ff + s->correction_applied, 0.0f, p->ceiling) - in->turbo_speed) > p->inner_band;
  const float r = in->boost_pressure_request, y = in->boost_pressure, u_wg = s->last_position;
  if (isfinite(r) && isfinite(y) && isfinite(u_wg)) {
    const float e = r - y;
    if ((u_wg <= p->ci_closed_limit && e > 0.0f) || (u_wg >= p->ci_open_limit && e < 0.0f)) {
      if (s->ci_blocked < p->ci_hold_samples) ++s->ci_blocked;
      if (s->ci_blocked >= p->ci_hold_samples) s->ci_i = clampf(0.0f, p->ci_min, p->ci_max);
    } else {
      s->ci_blocked = 0;
      const float next = s->ci_i + p->ci_ki_ts * e;
      if (!transient && isfinite(next)) s->ci_i = clampf(next, p->ci_min, p->ci_max);
    }
  }
  s->correction_applied = s->ci_i;
  /* omega_ref within [0, the overspeed ceiling] */
  const float sum = ff + s->correction_applied;
  const float ref = isfinite(sum) ? clampf(sum, 0.0f, p->ceiling) : clampf(ff, 0.0f, p->ceiling);
  const float applied = ref - ff;
  if (isfinite(applied)) s->correction_applied = applied;
  s->reference = ref;
  s->feedforward = ff;
  s->correction = applied;
  s->at_ceiling = sum > p->ceiling;

  /* F_speed with the reference fed forward through its integrator */
  if (isfinite(ref)) {
    const float rc = clampf(ref, p->u_min, p->u_max);
    if (s->reference_primed) {
      const float delta = rc - s->last_reference;
      if (isfinite(delta)) s->pid_i = clampf(s->pid_i + delta, p->i_min, p->i_max);
    }
    s->last_reference = rc;
    s->reference_primed = true;
  }
  const float e = ref - in->turbo_speed;
  const bool hold = (s->last_saturation == SPOOL_C_SAT_CLOSED && e > 0.0f) || (s->last_saturation == SPOOL_C_SAT_OPEN && e < 0.0f);
  const float v = pid_step(p, s, ref, in->turbo_speed, !hold);
  /* f_turb^-1, at the achievable air flow (the default CompensatorAirFlow::achievable) */
  float a, c;
  laws(p, in->air_flow_achievable, &a, &c);
  const float w_open = a * p->exp_minus_b + c, w_closed = a + c;
  if (!(v > w_open) || !isfinite(in->air_flow_achievable)) {
    s->position = 1.0f;
    s->virtual_speed = w_open;
    s->saturation = SPOOL_C_SAT_OPEN;
  } else if (!(v < w_closed)) {
    s->position = 0.0f;
    s->virtual_speed = w_closed;
    s->saturation = SPOOL_C_SAT_CLOSED;
  } else {
    s->position = clampf(-logf((v - c) / a) / p->b, 0.0f, 1.0f);
    s->virtual_speed = v;
    s->saturation = SPOOL_C_SAT_NONE;
  }
  s->last_saturation = s->saturation;
}

spool_c_output spool_c_step(spool_c_controller* c, const spool_c_signals* in) {
  const spool_c_parameters* p = &c->p;
  spool_c_state* s = &c->s;
  if (s->mode != SPOOL_C_RUNNING) {  /* the loops held at the open wastegate, bumplessly */
    pid_reset(p, s, f_turb(p, 1.0f, in->air_flow_achievable));
    s->reference_primed = false;
    s->last_saturation = SPOOL_C_SAT_NONE;
    s->ci_i = clampf(0.0f, p->ci_min, p->ci_max);
    s->ci_blocked = 0;
    s->correction_applied = 0.0f;
    s->last_position = 1.0f;
  }
  if (s->phase == 0) slow_loops(p, s, in);
  s->phase = s->phase + 1 == p->slow_divider ? 0 : s->phase + 1;
  s->last_position = s->position;
  const servo_output y = servo_step(p, s, s->position, in->wastegate_raw_position);
  return (spool_c_output){y.duty,          s->position,      s->reference,  s->feedforward, s->correction,
                          s->virtual_speed, s->saturation,    s->at_ceiling, y.mode,         y.status};
}

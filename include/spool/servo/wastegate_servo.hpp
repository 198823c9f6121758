// The electric wastegate servo of section 4.5 (Fig. 4.21), for an ECU's 1 ms task.
//
// Design time, from the motor model (3.38), G(s) = K / ((T s + 1) s) (the delay ignored):
//   (4.47)-(4.49)  x = [speed, position], A = [-1/T 0; 1 0], B = [K/T; 0], H = [0 1],
//                  zero-order hold at Ts: F, G
//   (4.51)-(4.53)  L = [l1 l2] = B^T P from the CARE with Q = diag(q1, q2), R = 1
//   (4.55)         l0 = l2: u = l2 (r - y) - l1 v^ + I
//   observer       steady-state Kalman filter on (F, G, H) (spool/control/kalman.hpp) for v^
//   integrator     I += l2 Ts / Ti (r - y) while deadband < |r - y| < zone and the output is
//                  not held at a limit in the direction of the error; |I| <= integrator_limit
//   (4.56)         a first-order low-pass on the measured position, cut-off (N_e - margin)/30 Hz
//
// Run time, per sample (input: set point in normalised travel, raw sensor reading):
//   1. until the end stops are known, the start-up search (end_stop_search.hpp) drives;
//   2. y = (raw - raw_closed) / (raw_open - raw_closed), limited to [-0.5, 1.5], low-pass filtered;
//   3. Kalman update with y; the control law on the estimate, u = l2 (r - x^2) - l1 x^1 + I;
//      limits; Kalman prediction with the applied u;
//   4. soft landing: towards each stop the speed is held to the profile v_land + sqrt(2 a d),
//      d the distance still to go (taken `soft_landing_lookahead` ahead, for the sensing
//      lag); faster than that, the PWM range narrows to braking only, at least
//      `soft_landing_pwm` per travel/s of excess (Fig. 5.32 narrows the range to +-0.1 around
//      idle; a fixed narrow range also limits the braking, which the profile keeps);
//   5. sealing: while the set point is the closed position (r <= `seal_setpoint`) and the
//      valve is within `seal_zone` of it, `seal_pwm` extra presses it shut, for at most
//      `seal_max_hold`; then it backs off until the set point leaves the closed position.
//      The integrator is frozen while sealing. With soft landing, sealing waits until the
//      valve is within `seal_landed` of the seat and its PWM ramps in over `seal_ramp`: a
//      full push from further out breaks the valve loose and drives it onto the seat.
// PWM duty d = 0.5 + u in [0, 1], 0.5 idle; `motor_opens_with_positive_pwm` = false flips
// the sign for a motor wired the other way. In a fault the output is `fault_duty`.
#pragma once

#include <Eigen/Dense>

#include <cmath>
#include <concepts>
#include <cstdint>
#include <string>

#include "spool/servo/end_stop_search.hpp"
#include "spool/block.hpp"
#include "spool/control/kalman.hpp"
#include "spool/control/lowpass.hpp"
#include "spool/control/lqr.hpp"
#include "spool/detail/limits.hpp"
#include "spool/expected.hpp"
#include "spool/linalg/zoh.hpp"
#include "spool/units.hpp"

namespace spool {

/// The motor of (3.38), as identified by identify_integrating_motor().
struct ActuatorMotor {
  double gain;                     ///< K_motor, travel/s per unit of u = d - 0.5
  units::Time<double> time_constant;
  units::Time<double> delay;
};

struct WastegateServoOptions {
  units::Time<double> sample_time = units::ms(1.0);
  double q_speed = 0.002;               ///< q1 of (4.51)
  double q_position = 9.0;              ///< q2 of (4.51); l2 = sqrt(q2)
  units::Time<double> integral_time = units::ms(300.0);  ///< Ti; +infinity: no integrator
  double integrator_limit = 0.15;       ///< |I| in duty: the integrator only trims friction and load
  double integrator_deadband = 0.004;   ///< |r - y| below this does not integrate (no stick-slip hunting)
  double integrator_zone = 0.03;        ///< nor above this: the integrator trims rest errors, not transients
  double process_noise_speed = 4.0;     ///< Kalman: variance of the speed model error per sample, (travel/s)^2
  double process_noise_position = 1e-8; ///< travel^2
  double measurement_noise = 1e-6;      ///< variance of the normalised position, travel^2
  units::Frequency<double> position_filter_cutoff = units::Hz(40.0);  ///< (4.56), lowpass_cutoff_for_engine_speed()
  double pwm_min = 0.0, pwm_max = 1.0, pwm_idle = 0.5;
  bool motor_opens_with_positive_pwm = true;
  double soft_landing_speed = 0.05;     ///< v_land, travel/s: the speed allowed at the stop itself
  double soft_landing_deceleration = 200.0;  ///< a, travel/s^2 of the speed profile v_land + sqrt(2 a d)
  units::Time<double> soft_landing_lookahead = units::ms(6.0);  ///< d is taken at y + v lookahead (sensing lag)
  double soft_landing_pwm = 0.3;        ///< duty per travel/s above the profile: the range narrows to braking
  double soft_landing_min_speed = 0.5;  ///< travel/s: below this it never engages (speed-estimate noise at rest)
  bool soft_landing = true;
  double seal_setpoint = 0.005;         ///< a set point at or below this is "closed"
  double seal_zone = 0.02;              ///< travel
  double seal_pwm = 0.05;
  double seal_landed = 0.004;           ///< travel: with soft landing, sealing waits until the valve is this close
  units::Time<double> seal_ramp = units::seconds(0.5);  ///< with soft landing, the seal PWM ramps in over this
  units::Time<double> seal_max_hold = units::seconds(2.0);
  bool sealing = true;
  double fault_duty = 0.5;              ///< output in a fault: idle, no torque
  EndStopSearchOptions search{};
};

enum class ServoMode : std::uint8_t { searching, running, fault };

/// Status bits of the servo's output.
struct ServoStatus {
  static constexpr std::uint16_t saturated = 1u << 0;
  static constexpr std::uint16_t soft_landing = 1u << 1;
  static constexpr std::uint16_t sealing = 1u << 2;
  static constexpr std::uint16_t seal_backed_off = 1u << 3;
  static constexpr std::uint16_t fault_no_movement = 1u << 8;
  static constexpr std::uint16_t fault_stops_too_close = 1u << 9;
  static constexpr std::uint16_t fault_search_timeout = 1u << 10;
  static constexpr std::uint16_t fault_tripped = 1u << 11;  ///< by a monitor outside the servo (trip())
};

template <std::floating_point T>
class WastegateServo {
 public:
  using scalar = T;
  struct input {
    units::Ratio<T> set_point;  ///< normalised travel, 0 closed, 1 open
    T raw_position;             ///< the position sensor's reading, sensor units
  };
  struct output {
    T duty;                       ///< PWM duty in [pwm_min, pwm_max]
    units::Ratio<T> position;     ///< filtered, normalised
    T speed;                      ///< observer estimate, travel/s
    ServoMode mode;
    std::uint16_t status;
  };
  struct Coefficients {
    T f11, f21, g1, g2;       ///< F = [f11 0; f21 1], G = [g1; g2] (4.49)
    T m1, m2;                 ///< Kalman filter gain M
    T l1, l2;                 ///< (4.52), l0 = l2
    T ki;                     ///< l2 Ts / Ti
    T i_limit, i_deadband, i_zone;
    T pwm_min, pwm_max, idle, polarity;
    T u_min, u_max;           ///< the motor input's range, + towards open: polarity (d - idle) for d in [pwm_min, pwm_max]
    T soft_speed, soft_decel, soft_lookahead, soft_pwm, soft_min_speed;  ///< soft_min_speed >= 0 (the step relies on it)
    bool soft_landing, sealing;
    T seal_setpoint, seal_start;  ///< sealing starts within seal_start of the seat (seal_landed with soft landing)
    T seal_pwm, seal_ramp_step;   ///< the push builds up by seal_ramp_step of seal_pwm per sample (1 without soft landing)
    long seal_max_samples;
    T fault_duty;
    LowPassFilter<T> filter;
    EndStopSearch<T> search;
  };

  WastegateServo() noexcept = default;
  explicit WastegateServo(const Coefficients& c) noexcept : c_(c) { reset(); }

  [[nodiscard]] output step(const input& in) noexcept {
    if (mode_ == ServoMode::searching) {
      const T offset = c_.search.step(in.raw_position);
      const auto s = c_.search.state();
      if (s == EndStopSearchState::done) {
        raw_closed_ = c_.search.closed_reading();
        inv_span_ = T(1) / (c_.search.open_reading() - raw_closed_);
        mode_ = ServoMode::running;
        start_running(in.raw_position);
        primed_ = std::isfinite(in.raw_position);
      } else if (is_fault(s)) {
        mode_ = ServoMode::fault;
        status_ = s == EndStopSearchState::fault_no_movement       ? ServoStatus::fault_no_movement
                  : s == EndStopSearchState::fault_stops_too_close ? ServoStatus::fault_stops_too_close
                                                                   : ServoStatus::fault_search_timeout;
      } else {
        return {clamp_duty(c_.idle + c_.polarity * offset), units::Ratio<T>::from_value(T(0)), T(0), mode_, status_};
      }
    }
    if (mode_ == ServoMode::fault) return {c_.fault_duty, units::Ratio<T>::from_value(y_), T(0), mode_, status_};

    // 2. measurement: a non-finite reading is skipped (the observer predicts on)
    const T raw = in.raw_position;
    if (!primed_ && std::isfinite(raw)) {
      start_running(raw);
      primed_ = true;
    }
    // a reading far outside the learned travel is limited to it (its diagnosis is the fault monitor's)
    const T y_raw = (raw - raw_closed_) * inv_span_;
    if (std::isfinite(y_raw))
      y_ = c_.filter.step({units::Ratio<T>::from_value(detail::clamp(y_raw, T(-0.5), T(1.5)))}).y.value();
    const T r_in = in.set_point.value();
    if (std::isfinite(r_in)) r_ = detail::clamp(r_in, T(0), T(1));
    // 3. Kalman update (current estimator)
    const T e_obs = y_ - x2_;
    x1_ += c_.m1 * e_obs;
    x2_ += c_.m2 * e_obs;
    const T e = r_ - x2_;
    const T v = c_.l2 * e - c_.l1 * x1_ + i_;
    // 4. limits, soft landing, in motor u (+ towards open)
    T lo = c_.u_min, hi = c_.u_max;
    std::uint16_t status = 0;
    if (c_.soft_landing) {
      // the speed profile towards the stop the valve moves to: v_land + sqrt(2 a d), d the
      // distance still to go; faster than the profile, braking only. Below soft_min_speed
      // (>= 0) neither profile can engage, and its square root is not taken.
      if (-x1_ > c_.soft_min_speed) {
        const T ahead = x2_ + x1_ * c_.soft_lookahead;
        const T to_closed = c_.soft_speed + std::sqrt(T(2) * c_.soft_decel * detail::max(ahead, T(0)));
        if (-x1_ > to_closed) {
          lo = detail::clamp(c_.soft_pwm * (-x1_ - to_closed), lo, hi);
          status |= ServoStatus::soft_landing;
        }
      } else if (x1_ > c_.soft_min_speed) {
        const T ahead = x2_ + x1_ * c_.soft_lookahead;
        const T to_open = c_.soft_speed + std::sqrt(T(2) * c_.soft_decel * detail::max(T(1) - ahead, T(0)));
        if (x1_ > to_open) {
          hi = detail::clamp(-c_.soft_pwm * (x1_ - to_open), lo, hi);
          status |= ServoStatus::soft_landing;
        }
      }
    }
    T u = detail::clamp(v, lo, hi);
    if (u != v) status |= ServoStatus::saturated;
    // 5. sealing
    const bool closed_request = r_ <= c_.seal_setpoint;
    if (!closed_request) {
      seal_count_ = 0;
      seal_backed_off_ = false;
    }
    bool seal = false;
    if (c_.sealing && closed_request && !seal_backed_off_ && y_ <= c_.seal_start) {
      if (++seal_count_ > c_.seal_max_samples) {
        seal_backed_off_ = true;
      } else {
        seal = true;
        const T share = detail::min(T(1), static_cast<T>(seal_count_) * c_.seal_ramp_step);
        u = detail::clamp(u - share * c_.seal_pwm, c_.u_min, c_.u_max);
        status |= ServoStatus::sealing;
      }
    }
    if (seal_backed_off_) status |= ServoStatus::seal_backed_off;
    // conditional integration: not while sealing, not within the deadband, and not further
    // into a limit the output is already held at
    const bool pushing_limit = (u < v && e > T(0)) || (u > v && e < T(0));
    if (!seal && std::abs(e) > c_.i_deadband && std::abs(e) < c_.i_zone && !pushing_limit)
      i_ = detail::clamp(i_ + c_.ki * e, -c_.i_limit, c_.i_limit);
    // Kalman prediction with the u applied
    const T x1 = c_.f11 * x1_ + c_.g1 * u;
    const T x2 = c_.f21 * x1_ + x2_ + c_.g2 * u;
    if (std::isfinite(x1) && std::isfinite(x2)) {
      x1_ = x1;
      x2_ = x2;
    } else {
      start_running(raw);
    }
    if (!std::isfinite(i_)) i_ = T(0);
    status_ = status;
    return {clamp_duty(c_.idle + c_.polarity * u), units::Ratio<T>::from_value(y_), x1_, mode_, status};
  }

  /// Back to the start-up search.
  /// Ports for spool::cascade (spool/compose/ports.hpp).
  static constexpr auto& reference_of(input& in) noexcept { return in.set_point; }
  static constexpr const auto& command_of(const output& out) noexcept { return out.duty; }

  void reset() noexcept {
    mode_ = ServoMode::searching;
    c_.search.reset();
    status_ = 0;
    x1_ = x2_ = i_ = y_ = r_ = T(0);
    raw_closed_ = T(0);
    inv_span_ = T(1);
    seal_count_ = 0;
    seal_backed_off_ = false;
    primed_ = false;
  }
  /// Skips the search with stops known from an earlier one (e.g. kept in non-volatile memory).
  void reset(T raw_closed, T raw_open) noexcept {
    reset();
    if (!std::isfinite(raw_closed) || !std::isfinite(raw_open) || raw_open == raw_closed) return;
    raw_closed_ = raw_closed;
    inv_span_ = T(1) / (raw_open - raw_closed);
    mode_ = ServoMode::running;
  }

  /// To the fault state from any mode, until reset(): a monitor outside the servo has found the
  /// actuator or its position sensor faulty (safety/actuator_monitor.hpp).
  void trip() noexcept {
    mode_ = ServoMode::fault;
    status_ = ServoStatus::fault_tripped;
  }

  [[nodiscard]] ServoMode mode() const noexcept { return mode_; }
  [[nodiscard]] const EndStopSearch<T>& search() const noexcept { return c_.search; }
  [[nodiscard]] T raw_closed() const noexcept { return raw_closed_; }
  [[nodiscard]] T raw_open() const noexcept { return raw_closed_ + T(1) / inv_span_; }
  [[nodiscard]] const Coefficients& coefficients() const noexcept { return c_; }

 private:
  // out of line even in a flattened step: it runs once per start and has three callers
  [[gnu::noinline, gnu::cold]] void start_running(T raw) noexcept {
    const T yn = (raw - raw_closed_) * inv_span_;
    const T y0 = std::isfinite(yn) ? detail::clamp(yn, T(-0.5), T(1.5)) : T(0);
    c_.filter.reset(units::Ratio<T>::from_value(y0));
    y_ = x2_ = y0;
    x1_ = i_ = T(0);
    r_ = y0;
  }
  [[nodiscard]] T clamp_duty(T d) const noexcept {
    return std::isfinite(d) ? detail::clamp(d, c_.pwm_min, c_.pwm_max) : c_.fault_duty;
  }

  Coefficients c_{};
  ServoMode mode_ = ServoMode::searching;
  std::uint16_t status_ = 0;
  T x1_{0}, x2_{0}, i_{0}, y_{0}, r_{0}, raw_closed_{0}, inv_span_{1};
  long seal_count_ = 0;
  bool seal_backed_off_ = false;
  bool primed_ = false;
};

/// The design of the servo from the motor model; every derived gain is in the coefficients.
struct WastegateServoDesign {
  ZohResult zoh;                 ///< F, G of (4.49)
  LqrResult lq;                  ///< L = [l1 l2] of (4.52), poles of A - B L
  KalmanGains kalman;
};

template <std::floating_point T>
[[nodiscard]] Expected<WastegateServo<T>> design_wastegate_servo(const ActuatorMotor& motor, const WastegateServoOptions& o,
                                                                 WastegateServoDesign* design = nullptr) {
  const std::string fn = "design_wastegate_servo: ";
  const double K = motor.gain, Tm = motor.time_constant.value(), ts = o.sample_time.value();
  if (!std::isfinite(K) || !(K > 0)) return make_error(Errc::invalid_argument, fn + "the motor gain K must be positive");
  if (!std::isfinite(Tm) || !(Tm > 0)) return make_error(Errc::invalid_argument, fn + "the motor time constant T must be positive");
  if (!(o.pwm_min < o.pwm_idle && o.pwm_idle < o.pwm_max))
    return make_error(Errc::invalid_argument, fn + "the PWM limits must satisfy pwm_min < pwm_idle < pwm_max");
  if (!(o.q_speed >= 0) || !(o.q_position > 0))
    return make_error(Errc::invalid_argument, fn + "Q of (4.51) needs q1 >= 0 and q2 > 0");
  if (!(o.integral_time.value() > 0)) return make_error(Errc::invalid_argument, fn + "the integral time must be positive");
  if (!(o.integrator_limit >= 0) || !(o.integrator_deadband >= 0))
    return make_error(Errc::invalid_argument, fn + "the integrator limit and deadband must be >= 0");
  if (!(o.soft_landing_speed > 0) || !(o.soft_landing_deceleration > 0) || !(o.soft_landing_lookahead.value() >= 0) ||
      !(o.soft_landing_min_speed >= 0))
    return make_error(Errc::invalid_argument,
                      fn + "the soft-landing speed and deceleration must be positive, the lookahead and soft_landing_min_speed >= 0");
  if (!(o.seal_landed >= 0 && o.seal_landed <= o.seal_zone) || !(o.seal_ramp.value() >= 0))
    return make_error(Errc::invalid_argument, fn + "the seal's landed distance must be in [0, seal_zone], its ramp time >= 0");
  if (!(o.soft_landing_pwm >= 0) || !(o.seal_pwm >= 0) || !(o.seal_max_hold.value() >= 0))
    return make_error(Errc::invalid_argument, fn + "the soft-landing PWM, the seal PWM and hold time >= 0");
  Eigen::MatrixXd A(2, 2), B(2, 1), H(1, 2), Q(2, 2), R(1, 1);
  A << -1.0 / Tm, 0.0, 1.0, 0.0;
  B << K / Tm, 0.0;
  H << 0.0, 1.0;
  Q << o.q_speed, 0.0, 0.0, o.q_position;
  R << 1.0;
  auto d = zoh(A, B, o.sample_time);
  if (!d) return make_error(d.error().code, fn + d.error().message);
  auto lq = lqr(A, B, Q, R);
  if (!lq) return make_error(lq.error().code, fn + lq.error().message);
  Eigen::MatrixXd Qn(2, 2), Rn(1, 1);
  Qn << o.process_noise_speed, 0.0, 0.0, o.process_noise_position;
  Rn << o.measurement_noise;
  auto kf = dlqe(d->F, Eigen::MatrixXd::Identity(2, 2), H, Qn, Rn);
  if (!kf) return make_error(kf.error().code, fn + kf.error().message);
  auto filter = design_lowpass<T>(o.position_filter_cutoff, o.sample_time);
  if (!filter) return make_error(filter.error().code, fn + filter.error().message);
  EndStopSearchOptions so = o.search;
  so.sample_time = o.sample_time;
  auto search = design_end_stop_search<T>(so);
  if (!search) return make_error(search.error().code, fn + search.error().message);
  if (design) *design = {*d, *lq, *kf};
  const double l2 = lq->K(0, 1);
  const double ki = std::isinf(o.integral_time.value()) ? 0.0 : l2 * ts / o.integral_time.value();
  // the limits in T, and the motor input's range (+ towards open) from them in T
  const T pwm_min = static_cast<T>(o.pwm_min), pwm_max = static_cast<T>(o.pwm_max), idle = static_cast<T>(o.pwm_idle);
  const bool opens_positive = o.motor_opens_with_positive_pwm;
  const T polarity = opens_positive ? T(1) : T(-1);
  const T u_min = opens_positive ? pwm_min - idle : idle - pwm_max;
  const T u_max = opens_positive ? pwm_max - idle : idle - pwm_min;
  typename WastegateServo<T>::Coefficients c{
      static_cast<T>(d->F(0, 0)), static_cast<T>(d->F(1, 0)), static_cast<T>(d->G(0, 0)), static_cast<T>(d->G(1, 0)),
      static_cast<T>(kf->M(0, 0)), static_cast<T>(kf->M(1, 0)), static_cast<T>(lq->K(0, 0)), static_cast<T>(l2),
      static_cast<T>(ki), static_cast<T>(o.integrator_limit), static_cast<T>(o.integrator_deadband),
      static_cast<T>(o.integrator_zone), pwm_min, pwm_max, idle, polarity, u_min, u_max,
      static_cast<T>(o.soft_landing_speed), static_cast<T>(o.soft_landing_deceleration),
      static_cast<T>(o.soft_landing_lookahead.value()), static_cast<T>(o.soft_landing_pwm),
      static_cast<T>(o.soft_landing_min_speed), o.soft_landing, o.sealing, static_cast<T>(o.seal_setpoint),
      static_cast<T>(o.soft_landing ? o.seal_landed : o.seal_zone), static_cast<T>(o.seal_pwm),
      static_cast<T>(o.soft_landing && o.seal_ramp.value() > 0 ? ts / o.seal_ramp.value() : 1.0), static_cast<long>(std::floor(o.seal_max_hold.value() / ts)),
      static_cast<T>(detail::clamp(o.fault_duty, o.pwm_min, o.pwm_max)), *filter, *search};
  return WastegateServo<T>(c);
}

}  // namespace spool

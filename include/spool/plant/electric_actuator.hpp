// Simulation model of an electric wastegate actuator: a DC motor and gearbox driving the
// valve between two hard stops. Continuous time, integrated with fixed-step RK4; the
// plant the wastegate servo (spool/servo/wastegate_servo.hpp) is tested on.
//
// State: position x in normalised travel (0 closed, 1 open, the hard stops) and velocity
// v in travel/s. With u = d - 0.5 the motor input (PWM duty d in [0, 1], 0.5 idle, d > 0.5
// drives towards open), delayed by L:
//
//   x' = v
//   v' = (K u(t - L) - v) / T  -  c_v v  -  F_c(v)  +  f_exh(t)  +  f_stop(x, v)
//
// The first term is the motor of (3.38): K / ((T s + 1) s) from u to x, with the back-EMF
// as its damping. Coulomb friction F_c is a_c sgn(v) in motion and holds the valve at rest
// up to a_c (stick-slip, Karnopp). f_exh is the exhaust force with its pulsations
// (exhaust_pulsation.hpp), f_stop a contact spring and damper beyond either stop.
//
// Position sensor: raw = raw_closed + (raw_open - raw_closed) x + noise, quantised to
// `sensor_bits` over [0, 1]; raw_closed and raw_open are what the end-stop search must find.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <random>

#include "spool/plant/exhaust_pulsation.hpp"

namespace spool::plant {

/// Defaults: about 90 degrees of travel, full travel in about 0.14 s at full PWM
/// (8 travel/s no-load speed at d = 1 after a 20 ms time constant, 2 ms delay).
struct ElectricActuatorParameters {
  double gain = 16.0;               ///< K of (3.38), travel/s per unit of u = d - 0.5
  double time_constant = 0.020;     ///< T of (3.38), s
  double delay = 0.002;             ///< L of (3.38), s
  double viscous = 0.0;             ///< c_v, 1/s, beyond the motor's own damping
  double coulomb = 10.0;            ///< a_c, travel/s^2 (the motor gives up to K/(2T) = 400)
  double stop_stiffness = 1.0e6;    ///< travel/s^2 per travel of penetration
  double stop_damping = 1400.0;     ///< 1/s, while in contact
  double travel_degrees = 90.0;     ///< for display
  double raw_closed = 0.12;         ///< sensor reading at the closed stop, fraction of its range
  double raw_open = 0.84;           ///< at the open stop
  double sensor_noise = 0.0005;     ///< standard deviation, sensor fraction
  int sensor_bits = 12;
  double substep = 1.0e-4;          ///< RK4 step, s (the contact spring needs it)
};

/// The exhaust force used with the default electric actuator: at 3000 rpm a mean of 20 travel/s^2
/// (5 % of the motor's authority K / (2 T), pushing open), proportional to engine speed, with
/// the pulsations of exhaust_pulsation.hpp.
[[nodiscard]] inline ExhaustPulsation electric_actuator_exhaust(double engine_speed_rpm) noexcept {
  ExhaustPulsation e;
  e.engine_speed_rpm = engine_speed_rpm;
  e.mean = 20.0 * engine_speed_rpm / 3000.0;
  return e;
}

class ElectricActuator {
 public:
  explicit ElectricActuator(const ElectricActuatorParameters& p = {}, ExhaustPulsation exhaust = {}, std::uint32_t seed = 1)
      : p_(p), exhaust_(exhaust), rng_(seed) {}

  /// Advances by dt with PWM duty `duty` held (zero-order hold over the sample).
  void step(double duty, double dt) {
    const double d = std::isfinite(duty) ? std::clamp(duty, 0.0, 1.0) : 0.5;
    const int n = std::max(1, static_cast<int>(std::lround(dt / p_.substep)));
    const double h = dt / n;
    for (int i = 0; i < n; ++i) {
      inputs_.push_back({t_ + p_.delay, d - 0.5});
      while (inputs_.size() > 1 && inputs_[1].time <= t_) inputs_.pop_front();
      const double u = inputs_.front().time <= t_ ? inputs_.front().u : 0.0;
      const bool was_in_contact = x_ < 0.0 || x_ > 1.0;
      const double v_before = v_;
      rk4(u, h);
      t_ += h;
      if (!was_in_contact && (x_ < 0.0 || x_ > 1.0)) {
        last_impact_speed_ = std::abs(v_before);
        max_impact_speed_ = std::max(max_impact_speed_, last_impact_speed_);
        if (impacts_++ == 0) first_impact_speed_ = last_impact_speed_;
      }
    }
  }

  /// The sensor's reading now: offset, gain, noise, quantisation.
  [[nodiscard]] double sensor() {
    const double raw = p_.raw_closed + (p_.raw_open - p_.raw_closed) * x_ + p_.sensor_noise * normal_(rng_);
    const double q = std::ldexp(1.0, p_.sensor_bits) - 1.0;
    return std::round(std::clamp(raw, 0.0, 1.0) * q) / q;
  }

  [[nodiscard]] double position() const noexcept { return x_; }
  [[nodiscard]] double velocity() const noexcept { return v_; }
  [[nodiscard]] double time() const noexcept { return t_; }
  /// The highest speed at which the valve has met a stop since construction or clear_impacts().
  [[nodiscard]] double max_impact_speed() const noexcept { return max_impact_speed_; }
  /// The speed of the first contact since construction or clear_impacts(): the landing itself,
  /// before any rebound or chatter at the seat.
  [[nodiscard]] double first_impact_speed() const noexcept { return first_impact_speed_; }
  /// How many times the valve has met a stop since construction or clear_impacts().
  [[nodiscard]] long impacts() const noexcept { return impacts_; }
  void clear_impacts() noexcept {
    max_impact_speed_ = first_impact_speed_ = 0.0;
    impacts_ = 0;
  }
  [[nodiscard]] const ElectricActuatorParameters& parameters() const noexcept { return p_; }
  void set_position(double x) noexcept {
    x_ = x;
    v_ = 0.0;
  }
  /// Blocks the valve (a seized actuator) between the given positions.
  void restrict_travel(double lo, double hi) noexcept {
    lo_ = lo;
    hi_ = hi;
  }

 private:
  struct Delayed {
    double time, u;
  };

  [[nodiscard]] double acceleration(double x, double v, double u, double t) const noexcept {
    double a = (p_.gain * u - v) / p_.time_constant - p_.viscous * v + exhaust_.force(t);
    if (x < lo_) a += p_.stop_stiffness * (lo_ - x) - p_.stop_damping * std::min(v, 0.0);
    if (x > hi_) a += -p_.stop_stiffness * (x - hi_) - p_.stop_damping * std::max(v, 0.0);
    constexpr double v_rest = 1e-4;  // travel/s: below this the valve counts as at rest
    if (std::abs(v) > v_rest) return a - p_.coulomb * (v > 0 ? 1.0 : -1.0);
    return std::abs(a) <= p_.coulomb ? -v / 1e-3 : a - p_.coulomb * (a > 0 ? 1.0 : -1.0);  // stiction holds it
  }

  void rk4(double u, double h) noexcept {
    auto f = [&](double x, double v, double t, double& dx, double& dv) {
      dx = v;
      dv = acceleration(x, v, u, t);
    };
    double k1x, k1v, k2x, k2v, k3x, k3v, k4x, k4v;
    f(x_, v_, t_, k1x, k1v);
    f(x_ + 0.5 * h * k1x, v_ + 0.5 * h * k1v, t_ + 0.5 * h, k2x, k2v);
    f(x_ + 0.5 * h * k2x, v_ + 0.5 * h * k2v, t_ + 0.5 * h, k3x, k3v);
    f(x_ + h * k3x, v_ + h * k3v, t_ + h, k4x, k4v);
    x_ += h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    v_ += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }

  ElectricActuatorParameters p_;
  ExhaustPulsation exhaust_;
  std::mt19937 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::deque<Delayed> inputs_;
  double x_ = 0.5, v_ = 0.0, t_ = 0.0, lo_ = 0.0, hi_ = 1.0;
  double last_impact_speed_ = 0.0, max_impact_speed_ = 0.0, first_impact_speed_ = 0.0;
  long impacts_ = 0;
};

}  // namespace spool::plant

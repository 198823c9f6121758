// Simulation model of an electric wastegate actuator: a DC motor and gearbox driving the
// valve between two hard stops. Continuous time, integrated with fixed-step RK4; the
// plant the wastegate servo (spool/servo/wastegate_servo.hpp) is tested on, and the actuator
// of the coupled engine plant (spool/plant/engine/turbocharged_engine.hpp). Allocation-free.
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
#include <array>
#include <cstddef>
#include <numbers>
#include <random>
#include <tuple>

#include "spool/detail/round_to_long.hpp"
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
  double substep = 1.0e-4;          ///< RK4 step, s, near the stops (the contact spring needs it)
  /// RK4 step in free motion, s, where the valve cannot reach a stop within two such steps; 0 is
  /// `substep` everywhere. Longer steps there are accurate (the fastest free mode is the 1 ms of
  /// the stiction law) and cheap.
  double free_substep = 0.0;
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
  /// Changes of the input the delay line holds (one per sample within L is needed); beyond
  /// this the oldest is dropped, shortening the delay.
  static constexpr std::size_t delay_capacity = 256;

  explicit ElectricActuator(const ElectricActuatorParameters& p = {}, ExhaustPulsation exhaust = {}, std::uint32_t seed = 1)
      : p_(p), exhaust_(exhaust), rng_(seed) {
    for (std::size_t i = 0; i < exhaust_.orders.size(); ++i) {
      phasor_c_[i] = std::cos(exhaust_.phases[i]);
      phasor_s_[i] = std::sin(exhaust_.phases[i]);
    }
  }

  /// Advances by dt with PWM duty `duty` held (zero-order hold over the sample). Allocation-free.
  void step(double duty, double dt) noexcept {
    const double d = std::isfinite(duty) ? std::clamp(duty, 0.0, 1.0) : 0.5;
    if (!(dt > 0.0)) return;
    const double mean_start = exhaust_.mean;
    if (p_.free_substep > p_.substep && held_by_friction(d, dt)) {
      // at rest, and no force within the interval can break it loose: nothing moves
      const Rotation& r = rotation(dt, 2);
      (void)turn_half(r);
      (void)turn_half(r);
      t_ += dt;
      push_input({t_ - dt + p_.delay, d - 0.5});
      exhaust_.mean = mean_start + mean_rate_ * dt;
      return;
    }
    // the free substep if the valve cannot reach a stop within two intervals, the fine one if it can
    const double reach = 2.0 * dt * (std::abs(v_) + 1.0);
    const bool free = p_.free_substep > p_.substep && x_ - lo_ > reach && hi_ - x_ > reach;
    const double steps = dt / (free ? p_.free_substep : p_.substep);
    const int n = std::max(1, static_cast<int>(spool::detail::round_to_long(steps)));
    const double h = dt / n;
    const Rotation& r = rotation(h, free ? 1 : 0);
    for (int i = 0; i < n; ++i) {
      push_input({t_ + p_.delay, d - 0.5});
      // an input takes effect at the substep nearest to its time (t_ is a sum of substeps)
      const double now = t_ + 0.5 * h;
      while (count_ > 1 && input(1).time <= now) pop_input();
      const double u = input(0).time <= now ? input(0).u : 0.0;
      const bool was_in_contact = x_ < 0.0 || x_ > 1.0;
      const double v_before = v_;
      substep(u, h, r, i * h);
      t_ += h;
      if (!was_in_contact && (x_ < 0.0 || x_ > 1.0)) {
        last_impact_speed_ = std::abs(v_before);
        max_impact_speed_ = std::max(max_impact_speed_, last_impact_speed_);
        if (impacts_++ == 0) first_impact_speed_ = last_impact_speed_;
      }
    }
    exhaust_.mean = mean_start + mean_rate_ * dt;
    // the pulsation's phasors, brought back to unit length (one Newton step for 1 / |z|)
    for (std::size_t i = 0; i < orders; ++i) {
      const double g = 1.5 - 0.5 * (phasor_c_[i] * phasor_c_[i] + phasor_s_[i] * phasor_s_[i]);
      phasor_c_[i] *= g;
      phasor_s_[i] *= g;
    }
  }

  /// The exhaust force's mean, its rate of change (travel/s^3) over the coming step, and the
  /// engine speed its pulsations follow, from now on (the coupled engine plant sets them from
  /// the pressure drop across the valve at each step).
  void set_exhaust(double mean_force, double engine_speed_rpm, double mean_force_rate = 0.0) noexcept {
    exhaust_.mean = std::isfinite(mean_force) ? mean_force : 0.0;
    exhaust_.engine_speed_rpm = std::isfinite(engine_speed_rpm) ? engine_speed_rpm : 0.0;
    mean_rate_ = std::isfinite(mean_force_rate) ? mean_force_rate : 0.0;
  }
  /// The crank angle the pulsations have turned through since construction, rad.
  [[nodiscard]] double crank_angle() const noexcept { return crank_angle_; }

  /// v' of the model at position x, velocity v, delayed motor input u = d - 0.5 and exhaust
  /// force f_exh: for reference integrators of the same model.
  [[nodiscard]] double acceleration(double x, double v, double u, double f_exh) const noexcept {
    const double a = drive(x, v, u, f_exh);
    if (std::abs(v) > v_rest) return a - p_.coulomb * (v > 0 ? 1.0 : -1.0);
    return std::abs(a) <= p_.coulomb ? -v / 1e-3 : a - p_.coulomb * (a > 0 ? 1.0 : -1.0);  // stiction holds it
  }

  /// The sensor's reading now: offset, gain, noise, quantisation.
  [[nodiscard]] double sensor() {
    const double raw = raw_position() + p_.sensor_noise * normal_(rng_);
    const double q = std::ldexp(1.0, p_.sensor_bits) - 1.0;
    return std::round(std::clamp(raw, 0.0, 1.0) * q) / q;
  }
  /// The sensor's noise-free, unquantised reading: raw_closed + (raw_open - raw_closed) x.
  [[nodiscard]] double raw_position() const noexcept { return p_.raw_closed + (p_.raw_open - p_.raw_closed) * x_; }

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
  [[nodiscard]] const ExhaustPulsation& exhaust() const noexcept { return exhaust_; }
  void set_position(double x) noexcept {
    x_ = x;
    v_ = 0.0;
  }
  /// Sets the Coulomb friction a_c, travel/s^2 (a fouled shaft: for fault injection).
  void set_coulomb_friction(double a) noexcept { p_.coulomb = std::isfinite(a) ? std::max(a, 0.0) : p_.coulomb; }
  /// Blocks the valve (a seized actuator) between the given positions.
  void restrict_travel(double lo, double hi) noexcept {
    lo_ = lo;
    hi_ = hi;
  }

 private:
  struct Delayed {
    double time, u;
  };
  static constexpr std::size_t orders = std::tuple_size_v<decltype(ExhaustPulsation::orders)>;

  // the delay line: a ring of the inputs not yet applied and the one in force
  [[nodiscard]] const Delayed& input(std::size_t i) const noexcept { return delayed_[(head_ + i) % delay_capacity]; }
  void push_input(Delayed in) noexcept {
    if (count_ > 0 && input(count_ - 1).u == in.u) return;  // the line holds changes only
    if (count_ == delay_capacity) pop_input();
    delayed_[(head_ + count_) % delay_capacity] = in;
    ++count_;
  }
  void pop_input() noexcept {
    head_ = (head_ + 1) % delay_capacity;
    --count_;
  }

  // the pulsations' phasors turn by order_i w_e h / 2 per half substep; the rotation of each
  // kind of substep (fine, free, a whole interval at rest) is kept until its length or the
  // engine speed changes
  struct Rotation {
    double h = -1.0, rpm = -1.0, half_angle = 0.0;
    std::array<double, orders> c{}, s{};
  };
  const Rotation& rotation(double h, std::size_t kind) noexcept {
    Rotation& r = rotations_[kind];
    if (h != r.h || exhaust_.engine_speed_rpm != r.rpm) {
      r.h = h;
      r.rpm = exhaust_.engine_speed_rpm;
      r.half_angle = exhaust_.engine_speed_rpm * std::numbers::pi / 30.0 * h / 2.0;
      for (std::size_t i = 0; i < orders; ++i) {
        const double a = exhaust_.orders[i] * r.half_angle;
        if (std::abs(a) < 0.5) {
          // Taylor series to a^12 and a^13: below 2e-15 for |a| < 0.5, and no call into libm
          // when the engine speed changes from step to step
          const double q = a * a;
          r.c[i] = 1 - q / 2 * (1 - q / 12 * (1 - q / 30 * (1 - q / 56 * (1 - q / 90 * (1 - q / 132)))));
          r.s[i] = a * (1 - q / 6 * (1 - q / 20 * (1 - q / 42 * (1 - q / 72 * (1 - q / 110 * (1 - q / 156))))));
        } else {
          r.c[i] = std::cos(a);
          r.s[i] = std::sin(a);
        }
      }
    }
    return r;
  }
  // the pulsation factor 1 + sum a_i sin(.) after turning the phasors by half a substep
  [[nodiscard]] double turn_half(const Rotation& r) noexcept {
    double s = 1.0;
    for (std::size_t i = 0; i < orders; ++i) {
      const double c = phasor_c_[i] * r.c[i] - phasor_s_[i] * r.s[i];
      phasor_s_[i] = phasor_s_[i] * r.c[i] + phasor_c_[i] * r.s[i];
      phasor_c_[i] = c;
      s += exhaust_.amplitudes[i] * phasor_s_[i];
    }
    crank_angle_ += r.half_angle;
    return s;
  }
  [[nodiscard]] double pulsation_now() const noexcept {
    double s = 1.0;
    for (std::size_t i = 0; i < orders; ++i) s += exhaust_.amplitudes[i] * phasor_s_[i];
    return s;
  }

  static constexpr double v_rest = 1e-4;  // travel/s: below this the valve counts as at rest

  // every force but Coulomb friction: motor, viscous, exhaust, the stops' springs and dampers
  [[nodiscard]] double drive(double x, double v, double u, double f_exh) const noexcept {
    double a = (p_.gain * u - v) / p_.time_constant - p_.viscous * v + f_exh;
    if (x < lo_) a += p_.stop_stiffness * (lo_ - x) - p_.stop_damping * std::min(v, 0.0);
    if (x > hi_) a += -p_.stop_stiffness * (x - hi_) - p_.stop_damping * std::max(v, 0.0);
    return a;
  }

  // Whether the valve is at rest and stays so over the next dt: off the stops, v = 0, and the
  // largest drive any input in force during the interval and any phase of the pulsations can
  // give stays within the friction's hold a_c.
  [[nodiscard]] bool held_by_friction(double d, double dt) const noexcept {
    if (v_ != 0.0 || !(x_ > lo_ && x_ < hi_)) return false;
    double pulse = 1.0;
    for (std::size_t i = 0; i < orders; ++i) pulse += std::abs(exhaust_.amplitudes[i]);
    const double f_max = (std::abs(exhaust_.mean) + std::abs(mean_rate_) * dt) * pulse;
    double u_max = std::abs(d - 0.5);  // the new input, if it takes effect within the interval
    for (std::size_t i = 0; i < count_; ++i) u_max = std::max(u_max, std::abs(input(i).u));
    return p_.gain * u_max / p_.time_constant + f_max <= p_.coulomb;
  }

  // which smooth piece of the model the state is on: contact (below, none, above) and friction
  // (sliding down, at rest, sliding up)
  [[nodiscard]] int piece(double x, double v) const noexcept {
    return 3 * (x < lo_ ? 0 : x > hi_ ? 2 : 1) + (v < -v_rest ? 0 : v > v_rest ? 2 : 1);
  }

  // one classical RK4 step from (x, v) over h with the exhaust force at its start, middle and end
  void rk4(double& x, double& v, double u, double h, double f0, double f_half, double f1) const noexcept {
    const double x0 = x, v0 = v;
    const double k1x = v0, k1v = acceleration(x0, v0, u, f0);
    const double k2x = v0 + 0.5 * h * k1v, k2v = acceleration(x0 + 0.5 * h * k1x, v0 + 0.5 * h * k1v, u, f_half);
    const double k3x = v0 + 0.5 * h * k2v, k3v = acceleration(x0 + 0.5 * h * k2x, v0 + 0.5 * h * k2v, u, f_half);
    const double k4x = v0 + h * k3v, k4v = acceleration(x0 + h * k3x, v0 + h * k3v, u, f1);
    x = x0 + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    v = v0 + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }

  // One substep of length h, `tau` into the step. If the state moves onto another piece of the
  // model (a stop touched or left, the valve coming to rest), the step is taken again in two
  // parts split where the crossing is, estimated linearly from the first try: RK4 across the
  // kink in the right-hand side would lose its order there. A valve whose speed passes through
  // zero where friction can hold it (|drive| <= a_c) stops there: it would in the model's
  // narrow rest band, which a fixed step would jump over.
  void substep(double u, double h, const Rotation& r, double tau) noexcept {
    const double x0 = x_, v0 = v_, angle0 = crank_angle_;
    const double m0 = exhaust_.mean + mean_rate_ * tau;
    const double f0 = m0 * pulsation_now();
    const double f_half = (m0 + mean_rate_ * 0.5 * h) * turn_half(r);
    const double f1 = (m0 + mean_rate_ * h) * turn_half(r);
    rk4(x_, v_, u, h, f0, f_half, f1);
    const bool reverses = (v0 > v_rest && v_ < v_rest) || (v0 < -v_rest && v_ > -v_rest);
    if (!reverses && piece(x_, v_) == piece(x0, v0)) return;
    // the fraction of h at the first crossing of a piece's boundary
    auto crossing = [](double a, double b, double level) { return (level - a) / (b - a); };
    double theta = 1.0;
    if ((x0 < lo_) != (x_ < lo_)) theta = std::min(theta, crossing(x0, x_, lo_));
    if ((x0 > hi_) != (x_ > hi_)) theta = std::min(theta, crossing(x0, x_, hi_));
    const double theta_stop = reverses ? crossing(v0, v_, 0.0) : 1.0;
    const bool stops_first = theta_stop < theta;
    theta = std::min(theta, theta_stop);
    if ((v0 < -v_rest) != (v_ < -v_rest) && !reverses) theta = std::min(theta, crossing(v0, v_, -v_rest));
    if ((v0 > v_rest) != (v_ > v_rest) && !reverses) theta = std::min(theta, crossing(v0, v_, v_rest));
    if (!(theta > 0.0 && theta < 1.0)) return;  // at an end already: the first try stands
    // the forces of the two parts from the crank angle (the phasors stay as the first try left them)
    const double w = 2.0 * r.half_angle / h;
    auto force = [&](double t) { return (m0 + mean_rate_ * t) * exhaust_.pulsation_at_angle(angle0 + w * t); };
    const double h1 = theta * h, h2 = h - h1, f_split = force(h1);
    x_ = x0;
    v_ = v0;
    rk4(x_, v_, u, h1, f0, force(0.5 * h1), f_split);
    if (stops_first && std::abs(drive(x_, 0.0, u, f_split)) <= p_.coulomb) v_ = 0.0;
    rk4(x_, v_, u, h2, f_split, force(h1 + 0.5 * h2), f1);
  }

  ElectricActuatorParameters p_;
  ExhaustPulsation exhaust_;
  std::mt19937 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::array<Delayed, delay_capacity> delayed_{};
  std::size_t head_ = 0, count_ = 0;
  std::array<double, orders> phasor_c_{}, phasor_s_{};
  std::array<Rotation, 3> rotations_{};
  double crank_angle_ = 0.0, mean_rate_ = 0.0;
  double x_ = 0.5, v_ = 0.0, t_ = 0.0, lo_ = 0.0, hi_ = 1.0;
  double last_impact_speed_ = 0.0, max_impact_speed_ = 0.0, first_impact_speed_ = 0.0;
  long impacts_ = 0;
};

}  // namespace spool::plant

// Simulation model of a vacuum (pneumatic) wastegate actuator, open loop on PWM duty
// (section 2.3, Figs. 2.4 and 5.33-5.36). Continuous time, integrated with fixed-step RK4.
//
// A solenoid valve, driven at duty d in [0, 1], sets the vacuum in the diaphragm chamber.
// The vacuum level p (a fraction of the supply vacuum) follows d to first order, faster
// when venting (the spring closes the valve) than when drawing vacuum (opening):
//
//   p' = (d - p) / tau,   tau = tau_open if d > p, tau_close otherwise
//
// The rod (x normalised, 0 closed, 1 open) is a mass on the diaphragm and the spring, with
// friction and the exhaust force, per unit mass:
//
//   x'' = A p - k (x + x0) - c x' - F_c(x') + f_exh(t) + f_stop(x, x')
//
// The spring preload k x0 holds the valve shut until the diaphragm and exhaust forces exceed
// it. This gives the saturation zone near closed, and it shifts with the exhaust force, that
// is with the operating point (Fig. 5.33). The diaphragm reaching its stop gives the one near
// open. Coulomb friction gives the hysteresis. The exhaust force moves the position at
// constant duty (Fig. 5.34). Since the chamber pressure approaches its target exponentially
// and the net force falls as the valve nears its rest, the motion slows as it approaches the
// end. The mass and spring resonate (sqrt(k) rad/s), so pulsations near that frequency move
// the valve (section 5.12).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

#include "spool/detail/round_to_long.hpp"
#include "spool/plant/exhaust_pulsation.hpp"

namespace spool::plant {

struct VacuumActuatorParameters {
  double tau_open = 0.060;          ///< s, drawing vacuum
  double tau_close = 0.030;         ///< s, venting
  double spring = std::pow(2.0 * std::numbers::pi * 110.0, 2);  ///< k, 1/s^2 (110 Hz resonance)
  double preload = 0.25;            ///< x0, travel
  double diaphragm = 0.0;           ///< A, travel/s^2 at full vacuum; 0: k (1.45 + x0), full travel at p = 0.69
  double damping = 2.0 * 0.12 * 2.0 * std::numbers::pi * 110.0;  ///< c, 1/s (damping ratio 0.12)
  double coulomb_fraction = 0.015;  ///< F_c as a fraction of k: hysteresis of about 2 x 0.015 of travel
  double stop_stiffness = 2.0e8;    ///< 1/s^2: the diaphragm's force presses 0.1 % into a stop
  double stop_damping = 20000.0;
  double sensor_noise = 0.0005;     ///< position measurement for the figures (not used in control)
  double substep = 2.0e-5;          ///< RK4 step, s
};

/// The exhaust force used with the vacuum actuator: at 3000 rpm a mean that moves the rod 5 % of
/// travel against the spring, proportional to engine speed, with the pulsations of
/// exhaust_pulsation.hpp.
[[nodiscard]] inline ExhaustPulsation vacuum_actuator_exhaust(double engine_speed_rpm, const VacuumActuatorParameters& p = {}) noexcept {
  ExhaustPulsation e;
  e.engine_speed_rpm = engine_speed_rpm;
  e.mean = 0.05 * p.spring * engine_speed_rpm / 3000.0;
  return e;
}

class VacuumActuator {
 public:
  explicit VacuumActuator(const VacuumActuatorParameters& p = {}, ExhaustPulsation exhaust = {}, std::uint32_t seed = 2)
      : p_(p), exhaust_(exhaust), rng_(seed) {
    if (!(p_.diaphragm > 0)) p_.diaphragm = p_.spring * (1.45 + p_.preload);
  }

  void step(double duty, double dt) {
    const double d = std::isfinite(duty) ? std::clamp(duty, 0.0, 1.0) : 0.0;
    const int n = std::max(1, static_cast<int>(spool::detail::round_to_long(dt / p_.substep)));
    const double h = dt / n;
    for (int i = 0; i < n; ++i) {
      rk4(d, h);
      t_ += h;
    }
  }

  [[nodiscard]] double position() const noexcept { return x_; }
  [[nodiscard]] double velocity() const noexcept { return v_; }
  [[nodiscard]] double vacuum() const noexcept { return p_vac_; }
  [[nodiscard]] double time() const noexcept { return t_; }
  [[nodiscard]] double measured_position() { return x_ + p_.sensor_noise * normal_(rng_); }
  void set_state(double x, double vacuum) noexcept {
    x_ = x;
    v_ = 0.0;
    p_vac_ = vacuum;
  }

 private:
  [[nodiscard]] double acceleration(double x, double v, double p, double t) const noexcept {
    double a = p_.diaphragm * p - p_.spring * (x + p_.preload) - p_.damping * v + exhaust_.force(t);
    if (x < 0.0) a += p_.stop_stiffness * (-x) - p_.stop_damping * std::min(v, 0.0);
    if (x > 1.0) a += -p_.stop_stiffness * (x - 1.0) - p_.stop_damping * std::max(v, 0.0);
    const double fc = p_.coulomb_fraction * p_.spring;
    constexpr double v_rest = 1e-4;
    if (std::abs(v) > v_rest) return a - fc * (v > 0 ? 1.0 : -1.0);
    return std::abs(a) <= fc ? -v / 1e-4 : a - fc * (a > 0 ? 1.0 : -1.0);
  }

  void rk4(double d, double h) noexcept {
    const double tau = d > p_vac_ ? p_.tau_open : p_.tau_close;
    auto f = [&](double x, double v, double p, double t, double& dx, double& dv, double& dp) {
      dx = v;
      dv = acceleration(x, v, p, t);
      dp = (d - p) / tau;
    };
    double k1[3], k2[3], k3[3], k4[3];
    f(x_, v_, p_vac_, t_, k1[0], k1[1], k1[2]);
    f(x_ + 0.5 * h * k1[0], v_ + 0.5 * h * k1[1], p_vac_ + 0.5 * h * k1[2], t_ + 0.5 * h, k2[0], k2[1], k2[2]);
    f(x_ + 0.5 * h * k2[0], v_ + 0.5 * h * k2[1], p_vac_ + 0.5 * h * k2[2], t_ + 0.5 * h, k3[0], k3[1], k3[2]);
    f(x_ + h * k3[0], v_ + h * k3[1], p_vac_ + h * k3[2], t_ + h, k4[0], k4[1], k4[2]);
    x_ += h / 6.0 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]);
    v_ += h / 6.0 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]);
    p_vac_ += h / 6.0 * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2]);
  }

  VacuumActuatorParameters p_;
  ExhaustPulsation exhaust_;
  std::mt19937 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  double x_ = 0.0, v_ = 0.0, p_vac_ = 0.0, t_ = 0.0;
};

}  // namespace spool::plant

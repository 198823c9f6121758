// The force of the exhaust flow on a wastegate valve, with the pulsations of a four-stroke
// engine (section 4.6.1): each cylinder opens its exhaust valve once per two revolutions,
// so the pressure before the turbine, and with it the force on the valve, pulsates at the
// engine orders 0.5 (RPS/2, one cylinder), 1 (RPS) and, for four cylinders, 2 (2 RPS, the
// firing frequency), the lines the thesis marks in Figs. 5.37-5.38. Simulation (plant) side.
//
//   f(t) = f_mean (1 + sum_i a_i sin(2 pi order_i RPS t + phase_i))
//
// in the units of the actuator model that uses it (an acceleration of normalised travel).
#pragma once

#include <array>
#include <cmath>
#include <numbers>

namespace spool::plant {

struct ExhaustPulsation {
  double engine_speed_rpm = 3000.0;
  double mean = 0.0;                                    ///< f_mean, pushing the valve open
  std::array<double, 3> orders{0.5, 1.0, 2.0};          ///< engine orders, per revolution
  std::array<double, 3> amplitudes{0.15, 0.25, 0.8};    ///< a_i, relative to the mean
  std::array<double, 3> phases{0.0, 1.1, 2.3};          ///< rad

  /// f at time t, the engine speed constant since t = 0.
  [[nodiscard]] double force(double t) const noexcept { return force_at_angle(engine_speed_rpm * std::numbers::pi / 30.0 * t); }
  /// f at the crank angle `theta` (rad, counted from t = 0): order i is sin(order_i theta + phase_i).
  [[nodiscard]] double force_at_angle(double theta) const noexcept { return mean * pulsation_at_angle(theta); }
  /// The factor 1 + sum_i a_i sin(order_i theta + phase_i) on the mean at the crank angle theta.
  [[nodiscard]] double pulsation_at_angle(double theta) const noexcept {
    double s = 1.0;
    for (std::size_t i = 0; i < orders.size(); ++i) s += amplitudes[i] * std::sin(orders[i] * theta + phases[i]);
    return s;
  }
};

}  // namespace spool::plant

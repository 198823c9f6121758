// What every nonlinear static compensator of section 4.4 offers, so that the empirical and
// the physical one are interchangeable as a type parameter of the speed controller.
//
//   N_t,ss = f_turb(u_wg)  <=>  u_wg = f_turb^-1(N_t,ss)                                  (4.27)
//
// at an operating point (air and fuel flow, ambient conditions; the empirical compensator
// uses the air flow only). The position u_wg is normalised: 0 closed, 1 open. The inverse
// is always defined: a speed outside what the wastegate can give at this operating point is
// taken to the nearest end of the travel, and the inverse reports the position it returns
// together with the speed f_turb gives for it, so that the PID's anti-windup can feed back
// f_turb(sat(u_wg)) (Fig. 4.20). A non-finite input gives the open wastegate (the safe end).
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>

#include "spool/units.hpp"

namespace spool {

template <std::floating_point T>
struct CompensatorInput {
  units::MassFlow<T> air_flow;                ///< the engine's air flow (in BoostController its request by default)
  units::MassFlow<T> fuel_flow;               ///< m_f; the exhaust flow is air_flow + m_f
  units::Pressure<T> ambient_pressure;        ///< p_amb
  units::Temperature<T> ambient_temperature;  ///< T_amb
};

enum class CompensatorSaturation { none, closed, open };

template <std::floating_point T>
struct CompensatorInversion {
  units::Ratio<T> position;          ///< u_wg in [0, 1]
  units::AngularVelocity<T> speed;   ///< f_turb(position): the requested speed, unless saturated
  CompensatorSaturation saturation;  ///< which end of the travel the request was taken to
};

template <std::floating_point T>
struct CompensatorRange {
  units::AngularVelocity<T> open;    ///< f_turb(1): the lowest speed the wastegate can give
  units::AngularVelocity<T> closed;  ///< f_turb(0): the highest
};

/// f_turb and f_turb^-1 of (4.27) at an operating point. (The members are noexcept; the
/// concept cannot ask it of a call, since Boost.Units' quantity copy is not declared noexcept.)
template <class C>
concept Compensator = requires(const C& c, units::Ratio<typename C::scalar> u, units::AngularVelocity<typename C::scalar> w,
                               const CompensatorInput<typename C::scalar>& op) {
  typename C::scalar;
  requires std::floating_point<typename C::scalar>;
  { c.speed(u, op) } -> std::same_as<units::AngularVelocity<typename C::scalar>>;
  { c.inverse(w, op) } -> std::same_as<CompensatorInversion<typename C::scalar>>;
  { c.range(op) } -> std::same_as<CompensatorRange<typename C::scalar>>;
};

/// |f_turb^-1(N_t, op) - u| over a set of steady states, in fractions of the travel: the
/// figure the speed loop sees of a compensator fit.
struct PositionError {
  double mean = 0, max = 0;
};

/// The position error of `c`'s inverse over `samples` (each with `position` and
/// `turbo_speed`); `operating_point(sample)` gives its CompensatorInput.
template <Compensator C, class Samples, class OperatingPoint>
[[nodiscard]] PositionError position_error(const C& c, const Samples& samples, OperatingPoint operating_point) {
  PositionError e;
  std::size_t n = 0;
  for (const auto& s : samples) {
    const double d = std::abs(static_cast<double>(c.inverse(s.turbo_speed, operating_point(s)).position.value()) - s.position);
    e.mean += d;
    e.max = std::max(e.max, d);
    ++n;
  }
  if (n > 0) e.mean /= static_cast<double>(n);
  return e;
}

}  // namespace spool

// The empirical nonlinear static compensator of section 4.4.2:
//
//   N_t = a(m) e^(-b u) + c(m),  a(m) = a1 m + a2,  c(m) = c1 m + c2                (4.33)-(4.35)
//   u   = -ln((N_t - c(m)) / a(m)) / b                                               (4.36)
//
// with m the air flow in kg/s, N_t in rad/s and u the normalised wastegate position. For
// b > 0 and a(m) > 0 the function falls monotonically from a + c (closed) to a e^(-b) + c
// (open), so the inverse has one solution. The inverse clamps its argument to that range
// first, so the logarithm is always defined. The air flow is clamped to the range the laws
// were fitted on (outside it a(m) could change sign). Fit it with
// fit_empirical_compensator() (spool/compensator/fit_empirical_compensator.hpp).
#pragma once

#include <cmath>
#include <concepts>
#include <string>

#include "spool/compensator/compensator.hpp"
#include "spool/detail/limits.hpp"
#include "spool/expected.hpp"
#include "spool/units.hpp"

namespace spool {

/// Design-time parameters of (4.35): a1 and c1 in (rad/s) / (kg/s), a2 and c2 in rad/s, b dimensionless.
struct EmpiricalCompensatorParameters {
  double a1, a2, b, c1, c2;
  units::MassFlow<double> min_air_flow, max_air_flow;  ///< where the laws hold
};

template <std::floating_point T>
class EmpiricalCompensator {
 public:
  using scalar = T;

  EmpiricalCompensator() noexcept = default;
  explicit EmpiricalCompensator(const EmpiricalCompensatorParameters& p) noexcept
      : a1_(static_cast<T>(p.a1)), a2_(static_cast<T>(p.a2)), b_(static_cast<T>(p.b)), c1_(static_cast<T>(p.c1)),
        c2_(static_cast<T>(p.c2)), m_min_(static_cast<T>(p.min_air_flow.value())),
        m_max_(static_cast<T>(p.max_air_flow.value())), e_b_(std::exp(-static_cast<T>(p.b))) {}

  /// f_turb (4.35).
  [[nodiscard]] units::AngularVelocity<T> speed(units::Ratio<T> position, const CompensatorInput<T>& op) const noexcept {
    const T u = std::isnan(position.value()) ? T(1) : detail::clamp(position.value(), T(0), T(1));
    const Laws l = laws(op);
    return units::AngularVelocity<T>::from_value(l.a * std::exp(-b_ * u) + l.c);
  }

  /// f_turb^-1 (4.36), with the speed clamped to [f_turb(1), f_turb(0)].
  [[nodiscard]] CompensatorInversion<T> inverse(units::AngularVelocity<T> speed, const CompensatorInput<T>& op) const noexcept {
    const Laws l = laws(op);
    const T w_open = l.a * e_b_ + l.c, w_closed = l.a + l.c;
    const T w = speed.value();
    if (!(w > w_open) || !std::isfinite(op.air_flow.value()))  // NaN included: the open end
      return {units::Ratio<T>::from_value(T(1)), units::AngularVelocity<T>::from_value(w_open), CompensatorSaturation::open};
    if (!(w < w_closed))
      return {units::Ratio<T>::from_value(T(0)), units::AngularVelocity<T>::from_value(w_closed), CompensatorSaturation::closed};
    const T u = detail::clamp(-std::log((w - l.c) / l.a) / b_, T(0), T(1));
    return {units::Ratio<T>::from_value(u), speed, CompensatorSaturation::none};
  }

  [[nodiscard]] CompensatorRange<T> range(const CompensatorInput<T>& op) const noexcept {
    const Laws l = laws(op);
    return {units::AngularVelocity<T>::from_value(l.a * e_b_ + l.c), units::AngularVelocity<T>::from_value(l.a + l.c)};
  }

  /// What inverse() and speed() use: a = a1 m + a2, c = c1 m + c2 for m within
  /// [min_air_flow, max_air_flow], b, and exp(-b) (the open end's factor).
  struct Coefficients {
    T a1, a2, b, c1, c2, min_air_flow, max_air_flow, exp_minus_b;
  };
  [[nodiscard]] Coefficients coefficients() const noexcept { return {a1_, a2_, b_, c1_, c2_, m_min_, m_max_, e_b_}; }

 private:
  struct Laws {
    T a, c;
  };
  [[nodiscard]] Laws laws(const CompensatorInput<T>& op) const noexcept {
    const T m = std::isnan(op.air_flow.value()) ? m_min_ : detail::clamp(op.air_flow.value(), m_min_, m_max_);
    return {a1_ * m + a2_, c1_ * m + c2_};
  }

  T a1_{0}, a2_{1}, b_{1}, c1_{0}, c2_{0}, m_min_{0}, m_max_{1}, e_b_{std::exp(T(-1))};
};

/// The run-time compensator, after checking that (4.35) is monotone and finite on the flow range.
template <std::floating_point T>
[[nodiscard]] Expected<EmpiricalCompensator<T>> design_empirical_compensator(const EmpiricalCompensatorParameters& p) {
  const double m0 = p.min_air_flow.value(), m1 = p.max_air_flow.value();
  for (double v : {p.a1, p.a2, p.b, p.c1, p.c2, m0, m1})
    if (!std::isfinite(v)) return make_error(Errc::not_finite, "design_empirical_compensator: every parameter must be finite");
  if (!(m0 >= 0) || !(m1 > m0))
    return make_error(Errc::invalid_argument, "design_empirical_compensator: the air-flow range must satisfy 0 <= min < max");
  if (!(p.b > 0))
    return make_error(Errc::invalid_argument,
                      "design_empirical_compensator: b = " + std::to_string(p.b) + " must be positive (speed falling as the wastegate opens)");
  if (!(p.a1 * m0 + p.a2 > 0) || !(p.a1 * m1 + p.a2 > 0))
    return make_error(Errc::invalid_argument,
                      "design_empirical_compensator: a(m) = a1 m + a2 must be positive over the whole air-flow range");
  if (!(p.a1 * m0 + p.a2 + p.c1 * m0 + p.c2 > 0) || !(p.a1 * m1 + p.a2 + p.c1 * m1 + p.c2 > 0))
    return make_error(Errc::invalid_argument,
                      "design_empirical_compensator: the closed-wastegate speed a(m) + c(m) must be positive over the air-flow range");
  return EmpiricalCompensator<T>(p);
}

}  // namespace spool

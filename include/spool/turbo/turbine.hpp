// Turbine flow and efficiency models (3.21)-(3.37). Run-time evaluation, templated on the
// scalar; parameters from spool/turbo/fit_turbine.hpp. In map terms: TFP (3.22) in
// kg K^0.5 / (s Pa), TSP (3.23) in (rad/s) / K^0.5, Pi_t = p_em / p_t >= 1 (3.21).
//
// Restriction with effective area (3.24)-(3.25):
//   TFP = A_eff(Pi_t, TSP) Psi0(1 / Pi_t) / sqrt(R_exh),  A_eff = (k11 TSP + k12) Pi_t + k21 TSP + k22
// Square root (3.26), in the published form of Eriksson and Nielsen (2014):
//   TFP = k0 sqrt(1 - Pi_t^(-k1))
// (the thesis prints the exponent as a factor, "1 - 1/Pi_t k1").
//
// Blade speed ratio (3.33)-(3.34):
//   BSR = w r_t / sqrt(2 c_p T_em (1 - Pi_t^(-(gamma-1)/gamma))) = TSP r_t / sqrt(2 c_p (1 - Pi_t^(-(gamma-1)/gamma)))
//   eta = eta_max (1 - ((BSR - BSR_opt) / BSR_opt)^2)
// Linear enthalpy (3.35)-(3.37) (Hadeef et al. 2012), per kelvin of inlet temperature:
//   dh / T_em = a(TSP) TFP + b(TSP),  eta = (a TFP + b) / (c_p (1 - Pi_t^(-(gamma-1)/gamma)))
//   with a and b interpolated linearly over TSP between breakpoints that start at a(0) = b(0) = 0,
//   and extrapolated linearly above the last one.
// Efficiencies are clamped to [eta_min, 1]; every evaluation is finite for any input.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>

#include "spool/turbo/compressor.hpp"
#include "spool/turbo/gas.hpp"
#include "spool/units.hpp"

namespace spool {

template <std::floating_point T>
struct RestrictionTurbine {
  T k11, k12, k21, k22;
  Gas<T> gas = exhaust<T>();

  [[nodiscard]] T effective_area(T pressure_ratio, T tsp) const noexcept {
    return (k11 * tsp + k12) * pressure_ratio + k21 * tsp + k22;
  }
  [[nodiscard]] T tfp(T pressure_ratio, T tsp) const noexcept {
    const T pi = std::max(detail::finite_or(pressure_ratio, T(1)), T(1));
    const T s = std::max(detail::finite_or(tsp, T(0)), T(0));
    const T v = effective_area(pi, s) * flow_function(T(1) / pi, gas) / std::sqrt(gas.R.value());
    return std::max(detail::finite_or(v, T(0)), T(0));
  }
};

template <std::floating_point T>
struct SquareRootTurbine {
  T k0, k1;
  [[nodiscard]] T tfp(T pressure_ratio, T /*tsp*/ = T(0)) const noexcept {
    const T pi = std::max(detail::finite_or(pressure_ratio, T(1)), T(1));
    const T v = k0 * std::sqrt(std::max(T(1) - std::pow(pi, -k1), T(0)));
    return std::max(detail::finite_or(v, T(0)), T(0));
  }
  /// The same from ln(Pi_t), for a caller that shares the logarithm with other models.
  [[nodiscard]] T tfp_from_log(T log_pressure_ratio) const noexcept {
    const T l = std::max(detail::finite_or(log_pressure_ratio, T(0)), T(0));
    const T v = k0 * std::sqrt(std::max(-std::expm1(-k1 * l), T(0)));
    return std::max(detail::finite_or(v, T(0)), T(0));
  }
};

/// Mass flow through a turbine from its TFP model (3.22): m = TFP p_em / sqrt(T_em).
template <std::floating_point T, class Model>
[[nodiscard]] inline units::MassFlow<T> turbine_mass_flow(const Model& model, units::Pressure<T> p_em,
                                                          units::Temperature<T> t_em, units::Pressure<T> p_t,
                                                          units::AngularVelocity<T> w) noexcept {
  if (!(p_em.value() > T(0)) || !(t_em.value() > T(0)) || !(p_t.value() > T(0)))
    return units::MassFlow<T>::from_value(T(0));
  const T tfp = model.tfp(p_em.value() / p_t.value(), turbine_speed_parameter(w, t_em));
  const T m = tfp * p_em.value() / std::sqrt(t_em.value());
  return units::MassFlow<T>::from_value(std::max(detail::finite_or(m, T(0)), T(0)));
}

/// Isentropic expansion head per kelvin of inlet temperature, c_p (1 - Pi_t^(-(gamma-1)/gamma)),
/// from ln(Pi_t) (Pi_t below 1 counts as 1): the term (3.32) and (3.33)-(3.37) share.
template <std::floating_point T>
[[nodiscard]] inline T expansion_head_per_kelvin_from_log(T log_pressure_ratio, const Gas<T>& gas) noexcept {
  const T l = std::max(detail::finite_or(log_pressure_ratio, T(0)), T(0));
  return -gas.cp().value() * std::expm1(-gas.isentropic_exponent() * l);
}

/// BSR (3.33) from the head of expansion_head_per_kelvin_from_log() and TSP, for a wheel of
/// radius r_t: TSP r_t / sqrt(2 head); zero without a head.
template <std::floating_point T>
[[nodiscard]] inline T blade_speed_ratio_from_head(T head_per_kelvin, T tsp, units::Length<T> radius) noexcept {
  return head_per_kelvin > T(0) ? detail::finite_or(tsp, T(0)) * radius.value() / std::sqrt(T(2) * head_per_kelvin) : T(0);
}

namespace detail {
template <class T>
[[nodiscard]] inline T expansion_head_per_kelvin(T pressure_ratio, const Gas<T>& gas) noexcept {
  const T pi = std::max(finite_or(pressure_ratio, T(1)), T(1));
  return gas.cp().value() * (T(1) - std::pow(pi, -gas.isentropic_exponent()));
}
}  // namespace detail

template <std::floating_point T>
struct BsrTurbineEfficiency {
  T max_efficiency;
  T optimal_bsr;
  units::Length<T> radius;  ///< r_t
  T min_efficiency = T(0);
  Gas<T> gas = exhaust<T>();

  [[nodiscard]] T bsr(T pressure_ratio, T tsp) const noexcept {
    return bsr_from_head(detail::expansion_head_per_kelvin(pressure_ratio, gas), tsp);
  }
  [[nodiscard]] T efficiency_at(T pressure_ratio, T tsp) const noexcept { return efficiency_at_bsr(bsr(pressure_ratio, tsp)); }

  /// (3.33) from the head of expansion_head_per_kelvin_from_log().
  [[nodiscard]] T bsr_from_head(T head_per_kelvin, T tsp) const noexcept {
    return blade_speed_ratio_from_head(head_per_kelvin, tsp, radius);
  }
  /// eta from the head per kelvin and TSP (the TFP is not used): the form every turbine
  /// efficiency model has, for a caller that holds any of them.
  [[nodiscard]] T efficiency_at_head(T head_per_kelvin, T tsp, T /*tfp*/) const noexcept {
    return efficiency_at_bsr(bsr_from_head(head_per_kelvin, tsp));
  }
  /// (3.34) at a blade speed ratio.
  [[nodiscard]] T efficiency_at_bsr(T blade_speed_ratio) const noexcept {
    const T x = (blade_speed_ratio - optimal_bsr) / optimal_bsr;
    const T eta = max_efficiency * (T(1) - x * x);
    return std::clamp(detail::finite_or(eta, min_efficiency), min_efficiency, T(1));
  }
};

template <std::floating_point T, std::size_t N>
struct LinearEnthalpyTurbineEfficiency {
  static_assert(N >= 2, "The linear-enthalpy model needs the breakpoint at TSP = 0 and at least one speed line.");
  std::array<T, N> tsp;  ///< breakpoints, strictly increasing, tsp[0] = 0
  std::array<T, N> a;    ///< slope of dh/T_em over TFP at each breakpoint, a[0] = 0
  std::array<T, N> b;    ///< intercept, b[0] = 0
  T min_efficiency = T(0);
  Gas<T> gas = exhaust<T>();

  struct Coefficients {
    T a, b;
  };
  /// a(TSP), b(TSP): linear between breakpoints, linear extrapolation above the last.
  [[nodiscard]] Coefficients coefficients(T s) const noexcept {
    s = std::max(detail::finite_or(s, T(0)), T(0));
    std::size_t i = 0;
    while (i + 2 < N && s > tsp[i + 1]) ++i;
    const T t = (s - tsp[i]) / (tsp[i + 1] - tsp[i]);
    return {a[i] + t * (a[i + 1] - a[i]), b[i] + t * (b[i + 1] - b[i])};
  }
  [[nodiscard]] T efficiency_at(T pressure_ratio, T tsp_value, T tfp) const noexcept {
    return efficiency_at_head(detail::expansion_head_per_kelvin(pressure_ratio, gas), tsp_value, tfp);
  }
  /// (3.37) from the head per kelvin of expansion_head_per_kelvin_from_log().
  [[nodiscard]] T efficiency_at_head(T head_per_kelvin, T tsp_value, T tfp) const noexcept {
    const Coefficients c = coefficients(tsp_value);
    const T h = head_per_kelvin;
    const T eta = h > T(0) ? (c.a * detail::finite_or(tfp, T(0)) + c.b) / h : min_efficiency;
    return std::clamp(detail::finite_or(eta, min_efficiency), min_efficiency, T(1));
  }
};

}  // namespace spool

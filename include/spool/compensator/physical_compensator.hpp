// The physical nonlinear static compensator of section 4.4.1. Its natural direction is the
// inverse: from a turbo speed and the operating point to the wastegate position,
//
//   m_e  = m_a + m_f
//   T_em = T_amb + (T_0 + K_t m_e - T_amb) exp(-h_tot A / (m_e c_p,exh))              (4.28)
//   p_t  = p_amb + m_e^2 / C_exh                                                     (4.29)
//   Pi_t = C_Pi TSP^k + 1,  TSP = N_t / sqrt(T_em)                                   (4.30), (3.23)
//   p_em = Pi_t p_t                                                                  (4.31)
//   m_t  = TFP(Pi_t, TSP) p_em / sqrt(T_em)       (the turbine model, (3.22))
//   m_wg = m_e - m_t                                                                 (3.29)
//   A_eff,wg(u) = m_wg / (p_em / sqrt(R_exh T_em) Psi0(p_t / p_em))                  (4.32)
//
// solved for u in closed form for the linear area A_eff,wg = a_1 u of (4.32), by bisection
// on [0, 1] for a higher-degree (monotone) area polynomial. The forward direction
// f_turb(u) is the speed at which this chain gives u: the chain falls monotonically with
// N_t (more speed needs more turbine flow, so less wastegate flow at a higher p_em), and
// at N_t -> 0 it asks for an infinitely open wastegate, so the root is bracketed by
// [0, N_max] and found by the Illinois variant of regula falsi in at most the scalar's
// mantissa bits plus two steps: bounded.
// The turbine is any TFP model of spool/turbo/turbine.hpp (SquareRootTurbine,
// RestrictionTurbine); the parameters come from fit_physical_compensator().
#pragma once

#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>

#include "spool/compensator/compensator.hpp"
#include "spool/detail/limits.hpp"
#include "spool/expected.hpp"
#include "spool/turbo/turbine.hpp"
#include "spool/turbo/wastegate.hpp"
#include "spool/units.hpp"

namespace spool {

/// Design-time parameters of (4.28)-(4.32).
template <class Turbine, std::size_t Degree = 1>
struct PhysicalCompensatorParameters {
  units::Temperature<double> zero_flow_temperature;  ///< T_0 of (4.28)
  double temperature_flow_gain;                      ///< K_t of (4.28), K / (kg/s)
  double heat_transfer;                              ///< h_tot A of (4.28), W/K
  double backpressure_constant;                      ///< C_exh of (4.29), kg^2 / (s^2 Pa)
  double pressure_ratio_gain;                        ///< C_Pi of (4.30), TSP in (rad/s) / sqrt(K)
  double pressure_ratio_exponent;                    ///< k of (4.30)
  Turbine turbine;                                   ///< TFP model, scalar double
  WastegateOrifice<double, Degree> wastegate;        ///< area polynomial and the exhaust gas
  units::AngularVelocity<double> max_speed;          ///< upper end of the forward search (the turbo's limit)
};

namespace detail {
template <class T>
[[nodiscard]] SquareRootTurbine<T> scalar_cast(const SquareRootTurbine<double>& m) noexcept {
  return {static_cast<T>(m.k0), static_cast<T>(m.k1)};
}
template <class T>
[[nodiscard]] RestrictionTurbine<T> scalar_cast(const RestrictionTurbine<double>& m) noexcept {
  return {static_cast<T>(m.k11), static_cast<T>(m.k12), static_cast<T>(m.k21), static_cast<T>(m.k22),
          Gas<T>{static_cast<T>(m.gas.gamma), units::J_per_kgK(static_cast<T>(m.gas.R.value()))}};
}
template <class T, std::size_t D>
[[nodiscard]] WastegateOrifice<T, D> scalar_cast(const WastegateOrifice<double, D>& m) noexcept {
  WastegateOrifice<T, D> r{};
  for (std::size_t i = 0; i < D; ++i) r.area_coefficients[i] = static_cast<T>(m.area_coefficients[i]);
  r.gas = Gas<T>{static_cast<T>(m.gas.gamma), units::J_per_kgK(static_cast<T>(m.gas.R.value()))};
  return r;
}
}  // namespace detail

template <std::floating_point T, class Turbine = SquareRootTurbine<double>, std::size_t Degree = 1>
class PhysicalCompensator {
 public:
  using scalar = T;
  using parameters = PhysicalCompensatorParameters<Turbine, Degree>;

  PhysicalCompensator() noexcept = default;
  explicit PhysicalCompensator(const parameters& p) noexcept
      : t0_(static_cast<T>(p.zero_flow_temperature.value())), k_t_(static_cast<T>(p.temperature_flow_gain)),
        h_a_(static_cast<T>(p.heat_transfer)), c_exh_(static_cast<T>(p.backpressure_constant)),
        c_pi_(static_cast<T>(p.pressure_ratio_gain)), k_pi_(static_cast<T>(p.pressure_ratio_exponent)),
        w_max_(static_cast<T>(p.max_speed.value())), turbine_(detail::scalar_cast<T>(p.turbine)),
        wastegate_(detail::scalar_cast<T>(p.wastegate)) {}

  /// The speed-independent part of the chain at an operating point: (4.28), (4.29).
  struct Exhaust {
    T flow, t_em, sqrt_t_em, p_t;
  };
  [[nodiscard]] Exhaust exhaust(const CompensatorInput<T>& op) const noexcept {
    const T m_e = op.air_flow.value() + op.fuel_flow.value();
    const T t_amb = op.ambient_temperature.value();
    const T t_em = t_amb + (t0_ + k_t_ * m_e - t_amb) * std::exp(-h_a_ / (m_e * wastegate_.gas.cp().value()));
    return {m_e, t_em, std::sqrt(t_em), op.ambient_pressure.value() + m_e * m_e / c_exh_};
  }

  /// The position the chain (4.30)-(4.32) asks for at speed w, not clamped: > 1 when even
  /// the open wastegate passes too little, < 0 when the turbine alone cannot pass the flow.
  [[nodiscard]] T unclamped_position(T w, const Exhaust& e) const noexcept {
    const T tsp = w / e.sqrt_t_em;
    const T pi_t = c_pi_ * std::pow(tsp, k_pi_) + T(1);
    const T p_em = pi_t * e.p_t;
    const T m_t = turbine_.tfp(pi_t, tsp) * p_em / e.sqrt_t_em;
    const T g = p_em / (std::sqrt(wastegate_.gas.R.value()) * e.sqrt_t_em) * flow_function(T(1) / pi_t, wastegate_.gas);
    const T area = (e.flow - m_t) / g;  // +inf at w = 0, where Psi0(1) = 0
    if constexpr (Degree == 1) {
      return area / wastegate_.area_coefficients[0];
    } else {
      if (!(area > T(0))) return area;
      const T a_open = wastegate_.effective_area(units::Ratio<T>::from_value(T(1))).value();
      if (!(area < a_open)) return T(1) + (area - a_open) / a_open;
      T lo = T(0), hi = T(1);
      for (int i = 0; i < max_steps; ++i) {
        const T mid = T(0.5) * (lo + hi);
        (wastegate_.effective_area(units::Ratio<T>::from_value(mid)).value() < area ? lo : hi) = mid;
      }
      return T(0.5) * (lo + hi);
    }
  }

  /// f_turb: the speed at which the chain gives position u: the root of g(N) = u(N) - u on
  /// [0, N_max] by the Illinois variant of regula falsi. It keeps the root bracketed like
  /// bisection but converges superlinearly on this smooth, monotone chain; a step that would
  /// leave the bracket, or one from the end where g is infinite (N = 0), bisects instead.
  /// It stops when the bracket is a few ulps wide, after at most `max_steps` steps.
  [[nodiscard]] units::AngularVelocity<T> speed(units::Ratio<T> position, const CompensatorInput<T>& op) const noexcept {
    if (!valid(op)) return units::AngularVelocity<T>::from_value(T(0));
    const T u = std::isnan(position.value()) ? T(1) : detail::clamp(position.value(), T(0), T(1));
    const Exhaust e = exhaust(op);
    T lo = T(0), hi = w_max_;
    T g_lo = std::numeric_limits<T>::infinity(), g_hi = unclamped_position(hi, e) - u;
    if (!(g_hi < T(0))) return units::AngularVelocity<T>::from_value(hi);
    int side = 0;
    T best = hi, g_best = -g_hi;  // the evaluated speed with the smallest |g|
    for (int i = 0; i < max_steps && hi - lo > T(4) * std::numeric_limits<T>::epsilon() * hi; ++i) {
      T mid = std::isfinite(g_lo) ? hi - g_hi * (hi - lo) / (g_hi - g_lo) : T(0.5) * (lo + hi);
      if (!(mid > lo && mid < hi)) mid = T(0.5) * (lo + hi);
      const T g = unclamped_position(mid, e) - u;
      if (std::abs(g) < g_best) {
        best = mid;
        g_best = std::abs(g);
      }
      if (!(g <= T(0))) {  // still too slow; a NaN counts as too slow
        lo = mid;
        g_lo = g;
        if (side > 0) g_hi *= T(0.5);  // the same end twice: the Illinois halving of the other
        side = 1;
      } else {
        hi = mid;
        g_hi = g;
        if (side < 0) g_lo *= T(0.5);
        side = -1;
      }
      if (g == T(0)) break;
    }
    return units::AngularVelocity<T>::from_value(best);
  }

  /// f_turb^-1: (4.28)-(4.32) at the requested speed, clamped to the travel.
  [[nodiscard]] CompensatorInversion<T> inverse(units::AngularVelocity<T> speed_request,
                                                const CompensatorInput<T>& op) const noexcept {
    const T w = speed_request.value();
    if (!valid(op) || !std::isfinite(w)) return at_end(T(1), op);
    const T u = unclamped_position(detail::clamp(w, T(0), w_max_), exhaust(op));
    if (!(u < T(1))) return at_end(T(1), op);  // NaN included
    if (!(u > T(0))) return at_end(T(0), op);
    return {units::Ratio<T>::from_value(u), units::AngularVelocity<T>::from_value(detail::clamp(w, T(0), w_max_)),
            CompensatorSaturation::none};
  }

  [[nodiscard]] CompensatorRange<T> range(const CompensatorInput<T>& op) const noexcept {
    return {speed(units::Ratio<T>::from_value(T(1)), op), speed(units::Ratio<T>::from_value(T(0)), op)};
  }

 private:
  static constexpr int max_steps = std::numeric_limits<T>::digits + 2;

  [[nodiscard]] static bool valid(const CompensatorInput<T>& op) noexcept {
    const T m = op.air_flow.value() + op.fuel_flow.value();
    return m > T(0) && std::isfinite(m) && op.ambient_pressure.value() > T(0) && std::isfinite(op.ambient_pressure.value()) &&
           op.ambient_temperature.value() > T(0) && std::isfinite(op.ambient_temperature.value());
  }
  [[nodiscard]] CompensatorInversion<T> at_end(T u, const CompensatorInput<T>& op) const noexcept {
    return {units::Ratio<T>::from_value(u), speed(units::Ratio<T>::from_value(u), op),
            u > T(0.5) ? CompensatorSaturation::open : CompensatorSaturation::closed};
  }

  T t0_{900}, k_t_{0}, h_a_{0}, c_exh_{1}, c_pi_{0}, k_pi_{2}, w_max_{0};
  decltype(detail::scalar_cast<T>(std::declval<Turbine>())) turbine_{};
  WastegateOrifice<T, Degree> wastegate_{};
};

/// The run-time compensator, after checking its parameters.
template <std::floating_point T, class Turbine, std::size_t Degree>
[[nodiscard]] Expected<PhysicalCompensator<T, Turbine, Degree>> design_physical_compensator(
    const PhysicalCompensatorParameters<Turbine, Degree>& p) {
  const char* fn = "design_physical_compensator: ";
  for (double v : {p.zero_flow_temperature.value(), p.temperature_flow_gain, p.heat_transfer, p.backpressure_constant,
                   p.pressure_ratio_gain, p.pressure_ratio_exponent, p.max_speed.value()})
    if (!std::isfinite(v)) return make_error(Errc::not_finite, std::string(fn) + "every parameter must be finite");
  if (!(p.zero_flow_temperature.value() > 0)) return make_error(Errc::invalid_argument, std::string(fn) + "T_0 must be positive");
  if (!(p.heat_transfer >= 0)) return make_error(Errc::invalid_argument, std::string(fn) + "h_tot A must be >= 0");
  if (!(p.backpressure_constant > 0)) return make_error(Errc::invalid_argument, std::string(fn) + "C_exh must be positive");
  if (!(p.pressure_ratio_gain > 0) || !(p.pressure_ratio_exponent > 0))
    return make_error(Errc::invalid_argument, std::string(fn) + "C_Pi and k of (4.30) must be positive");
  if (!(p.max_speed.value() > 0)) return make_error(Errc::invalid_argument, std::string(fn) + "the maximum speed must be positive");
  // the wastegate area must grow over the travel for the inverse to be unique
  double previous = 0;
  for (int i = 1; i <= 100; ++i) {
    const double a = p.wastegate.effective_area(units::ratio(i / 100.0)).value();
    if (!(a > previous))
      return make_error(Errc::invalid_argument, std::string(fn) + "the wastegate area must increase over the travel (it does not at u = " +
                                                    std::to_string(i / 100.0) + ")");
    previous = a;
  }
  return PhysicalCompensator<T, Turbine, Degree>(p);
}

}  // namespace spool

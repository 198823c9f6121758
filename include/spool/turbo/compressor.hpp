// Compressor mass-flow and efficiency models (3.9)-(3.20). Run-time evaluation, templated
// on the scalar; parameters from the fitting functions of spool/turbo/fit_compressor.hpp.
//
// Basic ellipse (3.9)-(3.11) (Eriksson and Nielsen 2014):
//   Phi = k1 sqrt(1 - (max(min(Psi, k2), 0) / k2)^2),   m = N D^3 p_bc / (R T_bc) Phi
//
// Extended ellipse (3.12)-(3.18) (Leufven and Eriksson 2013; Eriksson and Nielsen 2014), in
// corrected quantities and the normalised corrected speed n = N_corr / N_max:
//   m_C(n) = c1 + c2 n^c3 for n <= c5, c0 + c4 n above, c0 = c1 + c2 c5^c3 - c4 c5   (3.12)-(3.13)
//   Pi_C(n) = c6 + c7 n^c8,  m_Z(n) = c9 n^c10,  Pi_Z(n) = 1 + Pi_max c11 n^c12,
//   C(n) = c13 + c14 n^c15                                                        (3.14)-(3.17)
//   m_corr = m_Z + (m_C - m_Z) max(0.01, 1 - f^C)^(1/C),  f = max(0, (Pi - Pi_C) / (Pi_Z - Pi_C))  (3.18)
// Two corrections of the thesis' print: the fraction of (3.18) reads (Pi_C - Pi_Z)/(Pi_C - Pi_Z),
// which is always one; the published form is (Pi - Pi_C)/(Pi_Z - Pi_C), one on the zero-slope
// line and zero on the choke line. And (3.12) prints c5^3 where continuity of (3.13) at
// n = c5 needs c5^c3. f is floored at zero so that a pressure ratio below the choke line
// gives the choke flow instead of a NaN.
//
// Efficiency (3.19)-(3.20):
//   chi = [m_corr - m_max; sqrt(Pi - 1) + 1 - Pi_max],   eta = max(eta_max - chi^T Q chi, eta_min)
//
// Every evaluation returns a finite value for any input: NaN or out-of-domain inputs are
// taken to the edge of the domain (zero speed, unit pressure ratio).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <numbers>

#include "spool/turbo/corrected.hpp"
#include "spool/turbo/gas.hpp"
#include "spool/units.hpp"

namespace spool {

namespace detail {
template <class T> [[nodiscard]] constexpr T finite_or(T x, T fallback) noexcept { return std::isfinite(x) ? x : fallback; }
}  // namespace detail

template <std::floating_point T>
struct BasicEllipseCompressor {
  T k1, k2;
  units::Length<T> diameter;
  Gas<T> gas = air<T>();

  /// Phi for Psi (3.10).
  [[nodiscard]] T flow_parameter_at(T psi) const noexcept {
    const T s = std::clamp(detail::finite_or(psi, k2), T(0), k2) / k2;
    return k1 * std::sqrt(std::max(T(1) - s * s, T(0)));
  }

  /// Mass flow at inlet p_bc, T_bc, speed w and pressure ratio Pi (3.7), (3.10), (3.11).
  [[nodiscard]] units::MassFlow<T> mass_flow(units::Pressure<T> p_bc, units::Temperature<T> t_bc,
                                             units::AngularVelocity<T> w, T pressure_ratio) const noexcept {
    const T wv = w.value();
    if (!(wv > T(0)) || !std::isfinite(wv) || !(p_bc.value() > T(0)) || !(t_bc.value() > T(0)))
      return units::MassFlow<T>::from_value(T(0));
    const T pi = std::max(detail::finite_or(pressure_ratio, T(1)), T(1));
    return flow(p_bc.value(), t_bc.value(), wv, std::pow(pi, gas.isentropic_exponent()) - T(1));
  }
  /// The same from the isentropic temperature rise Pi^((gamma-1)/gamma) - 1 (of (3.6)), for a
  /// caller that has it already.
  [[nodiscard]] units::MassFlow<T> mass_flow_at_rise(units::Pressure<T> p_bc, units::Temperature<T> t_bc,
                                                     units::AngularVelocity<T> w, T isentropic_rise) const noexcept {
    const T wv = w.value();
    if (!(wv > T(0)) || !std::isfinite(wv) || !(p_bc.value() > T(0)) || !(t_bc.value() > T(0)))
      return units::MassFlow<T>::from_value(T(0));
    return flow(p_bc.value(), t_bc.value(), wv, std::max(detail::finite_or(isentropic_rise, T(0)), T(0)));
  }

 private:
  // (3.7), (3.10), (3.11) on checked inputs
  [[nodiscard]] units::MassFlow<T> flow(T p, T t, T wv, T rise) const noexcept {
    const T psi = head_parameter_at_rise(rise, units::Temperature<T>::from_value(t), units::AngularVelocity<T>::from_value(wv),
                                         diameter, gas);
    const T n = wv / (T(2) * std::numbers::pi_v<T>);
    const T d = diameter.value();
    const T m = n * d * d * d * p / (gas.R.value() * t) * flow_parameter_at(psi);
    return units::MassFlow<T>::from_value(detail::finite_or(m, T(0)));
  }
};

template <std::floating_point T>
struct ExtendedEllipseCompressor {
  std::array<T, 15> c;                          ///< c1..c15 as c[0]..c[14]
  units::AngularVelocity<T> max_speed;          ///< N_max of the normalisation, corrected
  T max_pressure_ratio;                         ///< Pi_max of (3.16)
  units::Pressure<T> reference_pressure;        ///< of the corrected quantities (3.5)
  units::Temperature<T> reference_temperature;

  struct Lines {
    T choke_flow, choke_pressure_ratio, zero_slope_flow, zero_slope_pressure_ratio, exponent;
  };

  /// The choke and zero-slope lines and the exponent at normalised corrected speed n (3.12)-(3.17).
  [[nodiscard]] Lines lines(T n) const noexcept {
    n = std::max(detail::finite_or(n, T(0)), T(0));
    const T c0 = c[0] + c[1] * std::pow(c[4], c[2]) - c[3] * c[4];
    const T m_c = n <= c[4] ? c[0] + c[1] * std::pow(n, c[2]) : c0 + c[3] * n;
    return {m_c, c[5] + c[6] * std::pow(n, c[7]), c[8] * std::pow(n, c[9]),
            T(1) + max_pressure_ratio * c[10] * std::pow(n, c[11]), c[12] + c[13] * std::pow(n, c[14])};
  }

  /// Corrected mass flow at normalised corrected speed n and pressure ratio Pi (3.18).
  [[nodiscard]] T corrected_mass_flow_at(T n, T pressure_ratio) const noexcept {
    const Lines l = lines(n);
    const T pi = detail::finite_or(pressure_ratio, T(1));
    const T span = l.zero_slope_pressure_ratio - l.choke_pressure_ratio;
    const T f = span > T(0) ? std::max((pi - l.choke_pressure_ratio) / span, T(0)) : T(1);
    const T cexp = std::max(l.exponent, T(1e-3));
    const T shape = std::pow(std::max(T(0.01), T(1) - std::pow(f, cexp)), T(1) / cexp);
    return detail::finite_or(l.zero_slope_flow + (l.choke_flow - l.zero_slope_flow) * shape, T(0));
  }

  /// Mass flow at inlet p_bc, T_bc, speed w and pressure ratio Pi, through the corrected quantities (3.5).
  [[nodiscard]] units::MassFlow<T> mass_flow(units::Pressure<T> p_bc, units::Temperature<T> t_bc,
                                             units::AngularVelocity<T> w, T pressure_ratio) const noexcept {
    if (!(p_bc.value() > T(0)) || !(t_bc.value() > T(0)) || !std::isfinite(p_bc.value()) || !std::isfinite(t_bc.value()))
      return units::MassFlow<T>::from_value(T(0));
    const T n = corrected_speed(w, t_bc, reference_temperature).value() / max_speed.value();
    const T m_corr = corrected_mass_flow_at(n, pressure_ratio);
    const auto m = actual_mass_flow(units::MassFlow<T>::from_value(m_corr), p_bc, t_bc, reference_pressure,
                                    reference_temperature);
    return units::MassFlow<T>::from_value(detail::finite_or(m.value(), T(0)));
  }
};

template <std::floating_point T>
struct CompressorEfficiency {
  T max_efficiency_flow;       ///< m_corr at the efficiency peak, kg/s
  T max_efficiency_ratio;      ///< Pi_max of (3.19), in the sqrt(Pi - 1) + 1 coordinate
  T max_efficiency;            ///< eta_max
  T min_efficiency;            ///< eta_min
  T q11, q12, q22;             ///< Q_eta, symmetric positive definite

  /// eta at corrected mass flow (kg/s) and pressure ratio (3.19)-(3.20).
  [[nodiscard]] T efficiency_at(T corrected_mass_flow, T pressure_ratio) const noexcept {
    const T m = detail::finite_or(corrected_mass_flow, max_efficiency_flow);
    const T pi = std::max(detail::finite_or(pressure_ratio, T(1)), T(1));
    const T x1 = m - max_efficiency_flow;
    const T x2 = std::sqrt(pi - T(1)) + T(1) - max_efficiency_ratio;
    const T eta = max_efficiency - (q11 * x1 * x1 + T(2) * q12 * x1 * x2 + q22 * x2 * x2);
    return std::clamp(detail::finite_or(eta, min_efficiency), min_efficiency, max_efficiency);
  }
};

}  // namespace spool

// Corrected quantities of compressor and turbine maps.
//
//   compressor (3.5):   m_corr = m (p_ref / p_bc) sqrt(T_bc / T_ref),   N_corr = N sqrt(T_ref / T_bc)
//   turbine (3.22-3.23): TFP = m_t sqrt(T_em) / p_em,                      TSP = N / sqrt(T_em)
//   dimensionless (3.6-3.8): Psi = dh_0s / (N^2 D^2),  Phi = m R T_bc / (N D^3 p_bc)
//
// N in (3.6)-(3.8) is in revolutions per second, as in the thesis; spool's ports carry
// angular velocity (rad/s) and convert. TFP is in kg K^0.5 / (s Pa) and TSP in
// (rad/s) / K^0.5, plain scalars since Boost.Units has no half-power dimensions here.
#pragma once

#include <cmath>
#include <concepts>
#include <numbers>

#include "spool/turbo/gas.hpp"
#include "spool/units.hpp"

namespace spool {

template <std::floating_point T>
[[nodiscard]] inline units::MassFlow<T> corrected_mass_flow(units::MassFlow<T> m, units::Pressure<T> p_in,
                                                            units::Temperature<T> t_in, units::Pressure<T> p_ref,
                                                            units::Temperature<T> t_ref) noexcept {
  return units::MassFlow<T>::from_value(m.value() * (p_ref.value() / p_in.value()) *
                                        std::sqrt(t_in.value() / t_ref.value()));
}

template <std::floating_point T>
[[nodiscard]] inline units::MassFlow<T> actual_mass_flow(units::MassFlow<T> m_corr, units::Pressure<T> p_in,
                                                         units::Temperature<T> t_in, units::Pressure<T> p_ref,
                                                         units::Temperature<T> t_ref) noexcept {
  return units::MassFlow<T>::from_value(m_corr.value() * (p_in.value() / p_ref.value()) /
                                        std::sqrt(t_in.value() / t_ref.value()));
}

template <std::floating_point T>
[[nodiscard]] inline units::AngularVelocity<T> corrected_speed(units::AngularVelocity<T> w, units::Temperature<T> t_in,
                                                               units::Temperature<T> t_ref) noexcept {
  return units::AngularVelocity<T>::from_value(w.value() * std::sqrt(t_ref.value() / t_in.value()));
}

template <std::floating_point T>
[[nodiscard]] inline units::AngularVelocity<T> actual_speed(units::AngularVelocity<T> w_corr, units::Temperature<T> t_in,
                                                            units::Temperature<T> t_ref) noexcept {
  return units::AngularVelocity<T>::from_value(w_corr.value() * std::sqrt(t_in.value() / t_ref.value()));
}

/// TFP (3.22), kg K^0.5 / (s Pa).
template <std::floating_point T>
[[nodiscard]] inline T turbine_flow_parameter(units::MassFlow<T> m_t, units::Temperature<T> t_em,
                                              units::Pressure<T> p_em) noexcept {
  return m_t.value() * std::sqrt(t_em.value()) / p_em.value();
}

/// TSP (3.23), (rad/s) / K^0.5.
template <std::floating_point T>
[[nodiscard]] inline T turbine_speed_parameter(units::AngularVelocity<T> w, units::Temperature<T> t_em) noexcept {
  return w.value() / std::sqrt(t_em.value());
}

/// Psi of (3.7) from the isentropic temperature rise Pi^((gamma-1)/gamma) - 1, for a caller
/// that has it already: c_p T_in rise / (N D)^2, with N = w / (2 pi) in revolutions per second.
template <std::floating_point T>
[[nodiscard]] inline T head_parameter_at_rise(T isentropic_rise, units::Temperature<T> t_in, units::AngularVelocity<T> w,
                                              units::Length<T> diameter, const Gas<T>& gas) noexcept {
  const T n = w.value() / (T(2) * std::numbers::pi_v<T>);
  const T d = diameter.value();
  return gas.cp().value() * t_in.value() * isentropic_rise / (n * n * d * d);
}

/// Psi of (3.7): the dimensionless head, with N = w / (2 pi) in revolutions per second.
template <std::floating_point T>
[[nodiscard]] inline T head_parameter(T pressure_ratio, units::Temperature<T> t_in, units::AngularVelocity<T> w,
                                      units::Length<T> diameter, const Gas<T>& gas) noexcept {
  return head_parameter_at_rise(std::pow(pressure_ratio, gas.isentropic_exponent()) - T(1), t_in, w, diameter, gas);
}

/// Phi of (3.8): the dimensionless flow rate.
template <std::floating_point T>
[[nodiscard]] inline T flow_parameter(units::MassFlow<T> m, units::Pressure<T> p_in, units::Temperature<T> t_in,
                                      units::AngularVelocity<T> w, units::Length<T> diameter, const Gas<T>& gas) noexcept {
  const T n = w.value() / (T(2) * std::numbers::pi_v<T>);
  const T d = diameter.value();
  return m.value() * gas.R.value() * t_in.value() / (n * d * d * d * p_in.value());
}

}  // namespace spool

// The ports shared by the three turbo-speed set-point methods f1 of section 4.2, so that
// they are interchangeable as a type: the request and the inlet conditions in, a turbo
// speed set point out.
#pragma once

#include <cmath>
#include <concepts>

#include "spool/detail/limits.hpp"
#include "spool/units.hpp"

namespace spool {

template <std::floating_point T>
struct SetpointInput {
  units::Pressure<T> boost_pressure_request;  ///< p_02,SP: after the compressor (intercooler drop neglected)
  units::MassFlow<T> mass_flow_request;       ///< m_c,SP (not used by the zero-slope method)
  units::Pressure<T> inlet_pressure;          ///< p_01, before the compressor
  units::Temperature<T> inlet_temperature;    ///< T_01
};

template <std::floating_point T>
struct SetpointOutput {
  units::AngularVelocity<T> turbo_speed;  ///< within [0, the method's maximum speed]
};

namespace detail {
/// Holds the last valid set point: a set point never jumps to zero on one bad sample.
template <class T>
struct HeldSetpoint {
  T last = T(0);
  T max_speed = T(0);  ///< set through set_ceiling(): finite and >= 0
  void set_ceiling(double w) noexcept { max_speed = std::isfinite(w) && w > 0 ? static_cast<T>(w) : T(0); }
  [[nodiscard]] SetpointOutput<T> emit(T w) noexcept {
    if (std::isfinite(w)) last = detail::clamp(w, T(0), max_speed);
    return {units::AngularVelocity<T>::from_value(last)};
  }
};
}  // namespace detail

}  // namespace spool

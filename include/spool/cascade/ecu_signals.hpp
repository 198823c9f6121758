// The signals an ECU hands the boost controller each 1 ms task: the requests from the torque
// structure, the sensors of Table 4.1 and the fuel flow the injection computed.
//
// The composed controller (boost_controller.hpp) reads them by name, so a bundle of the
// project's own may replace this one: it must have each member below with the same quantity
// type. A member that is missing or of another quantity fails to compile with a sentence that
// names it (check_ecu_signals()).
//
// The two air-flow requests differ only where the throttle cannot hold the request. While the
// torque structure's throttle loop holds an air mass, both are that request. At wide-open
// throttle, `air_flow_request` is the flow the engine will breathe at the requested boost (the
// set point of the compressor flow f1 needs) and `air_flow_achievable` is the flow it breathes
// at the present boost, the air-mass meter's (docs/cascade/boost_controller.md, the fifth of the
// choices beyond the thesis).
#pragma once

#include <concepts>
#include <type_traits>

#include "spool/units.hpp"

namespace spool {

template <std::floating_point T>
struct EcuSignals {
  units::Pressure<T> boost_pressure_request;  ///< p_ic,ref
  units::MassFlow<T> air_flow_request;        ///< m_c,SP: the air flow at the requested boost, for the set point (4.13), (4.14)
  units::MassFlow<T> air_flow_achievable;     ///< m_c,SP limited to what the engine breathes now, for f_turb by default
  units::Pressure<T> boost_pressure;          ///< p_ic, after the intercooler
  units::AngularVelocity<T> turbo_speed;      ///< N_t
  units::MassFlow<T> air_flow;                ///< m_a, from the air-mass meter (the supervisor's checks; f_turb if chosen)
  units::MassFlow<T> fuel_flow;               ///< m_f, from the injection
  units::Pressure<T> ambient_pressure;        ///< p_amb, also taken as the compressor inlet p_01
  units::Temperature<T> ambient_temperature;  ///< T_amb, also taken as T_01
  T wastegate_raw_position;                   ///< the position sensor's reading, sensor units
  units::AngularVelocity<T> engine_speed;     ///< omega_e; used by the baseline's wastegate table
};

namespace detail {
// Each getter is invocable on a bundle exactly when the bundle has that member.
inline constexpr auto get_boost_pressure_request = [](const auto& s) -> decltype((s.boost_pressure_request)) { return s.boost_pressure_request; };
inline constexpr auto get_air_flow_request = [](const auto& s) -> decltype((s.air_flow_request)) { return s.air_flow_request; };
inline constexpr auto get_air_flow_achievable = [](const auto& s) -> decltype((s.air_flow_achievable)) { return s.air_flow_achievable; };
inline constexpr auto get_boost_pressure = [](const auto& s) -> decltype((s.boost_pressure)) { return s.boost_pressure; };
inline constexpr auto get_turbo_speed = [](const auto& s) -> decltype((s.turbo_speed)) { return s.turbo_speed; };
inline constexpr auto get_air_flow = [](const auto& s) -> decltype((s.air_flow)) { return s.air_flow; };
inline constexpr auto get_fuel_flow = [](const auto& s) -> decltype((s.fuel_flow)) { return s.fuel_flow; };
inline constexpr auto get_ambient_pressure = [](const auto& s) -> decltype((s.ambient_pressure)) { return s.ambient_pressure; };
inline constexpr auto get_ambient_temperature = [](const auto& s) -> decltype((s.ambient_temperature)) { return s.ambient_temperature; };
inline constexpr auto get_engine_speed = [](const auto& s) -> decltype((s.engine_speed)) { return s.engine_speed; };
inline constexpr auto get_wastegate_raw_position = [](const auto& s) -> decltype((s.wastegate_raw_position)) { return s.wastegate_raw_position; };

template <class S, auto Get>
inline constexpr bool has_signal = std::is_invocable_v<decltype(Get), const S&>;
template <class S, auto Get, class Q>
consteval bool signal_is() {
  if constexpr (has_signal<S, Get>) return std::is_same_v<std::remove_cvref_t<std::invoke_result_t<decltype(Get), const S&>>, Q>;
  else return true;  // its absence is reported by has_signal
}

/// The signals bundle S is checked member by member; each failure is one sentence.
/// `air_flow_achievable` is needed only where the compensator reads it.
template <class S, class T, bool ReadsAchievable = true>
consteval bool check_ecu_signals() {
  static_assert(has_signal<S, get_boost_pressure_request>, "The controller's signals have no `boost_pressure_request`: f1 and F_boost need the requested boost pressure.");
  static_assert(signal_is<S, get_boost_pressure_request, units::Pressure<T>>(), "The signal `boost_pressure_request` must be a units::Pressure of the controller's scalar type.");
  static_assert(has_signal<S, get_air_flow_request>, "The controller's signals have no `air_flow_request`: the set point f1 needs the air flow at the requested boost.");
  static_assert(signal_is<S, get_air_flow_request, units::MassFlow<T>>(), "The signal `air_flow_request` must be a units::MassFlow of the controller's scalar type.");
  static_assert(!ReadsAchievable || has_signal<S, get_air_flow_achievable>, "The controller's signals have no `air_flow_achievable`: the compensator f_turb reads the air-flow request limited to what the engine breathes now (CompensatorAirFlow::achievable, the default).");
  static_assert(signal_is<S, get_air_flow_achievable, units::MassFlow<T>>(), "The signal `air_flow_achievable` must be a units::MassFlow of the controller's scalar type.");
  static_assert(has_signal<S, get_boost_pressure>, "The controller's signals have no `boost_pressure`: F_boost feeds back on the measured boost pressure.");
  static_assert(signal_is<S, get_boost_pressure, units::Pressure<T>>(), "The signal `boost_pressure` must be a units::Pressure of the controller's scalar type.");
  static_assert(has_signal<S, get_turbo_speed>, "The controller's signals have no `turbo_speed`: F_speed feeds back on the measured turbo speed.");
  static_assert(signal_is<S, get_turbo_speed, units::AngularVelocity<T>>(), "The signal `turbo_speed` must be a units::AngularVelocity of the controller's scalar type.");
  static_assert(has_signal<S, get_air_flow>, "The controller's signals have no `air_flow`: the air-mass meter's flow is part of the bundle (f_turb reads it with CompensatorAirFlow::measured, the supervisor's checks always).");
  static_assert(signal_is<S, get_air_flow, units::MassFlow<T>>(), "The signal `air_flow` must be a units::MassFlow of the controller's scalar type.");
  static_assert(has_signal<S, get_fuel_flow>, "The controller's signals have no `fuel_flow`: the compensator f_turb needs the exhaust flow, air plus fuel.");
  static_assert(signal_is<S, get_fuel_flow, units::MassFlow<T>>(), "The signal `fuel_flow` must be a units::MassFlow of the controller's scalar type.");
  static_assert(has_signal<S, get_ambient_pressure>, "The controller's signals have no `ambient_pressure`: f1 and f_turb need it.");
  static_assert(signal_is<S, get_ambient_pressure, units::Pressure<T>>(), "The signal `ambient_pressure` must be a units::Pressure of the controller's scalar type.");
  static_assert(has_signal<S, get_ambient_temperature>, "The controller's signals have no `ambient_temperature`: f1 and f_turb need it.");
  static_assert(signal_is<S, get_ambient_temperature, units::Temperature<T>>(), "The signal `ambient_temperature` must be a units::Temperature (kelvin) of the controller's scalar type.");
  static_assert(has_signal<S, get_wastegate_raw_position>, "The controller's signals have no `wastegate_raw_position`: the wastegate servo feeds back on the position sensor.");
  static_assert(signal_is<S, get_wastegate_raw_position, T>(), "The signal `wastegate_raw_position` must be the controller's scalar type (sensor units).");
  return true;
}
}  // namespace detail

}  // namespace spool

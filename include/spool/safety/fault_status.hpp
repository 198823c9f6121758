// The status word of the supervised boost controller (supervised_boost_controller.hpp): one bit
// per fault a monitor has found, per protection that acts, and per fallback that is running.
// A sensor's fault bit is set while its detector reports it; the actuator's are latched with
// the servo's fault state (until reset()); a fallback bit is set while the fallback runs, which
// includes the healthy time the supervisor waits before it hands back.
#pragma once

#include <cstdint>

namespace spool {

struct FaultStatus {
  // turbo speed sensor (sensor_monitors.hpp)
  static constexpr std::uint32_t turbo_speed_dropout = 1u << 0;      ///< reads zero or below any running speed
  static constexpr std::uint32_t turbo_speed_stuck = 1u << 1;        ///< unchanged while the boost pressure moved
  static constexpr std::uint32_t turbo_speed_noise = 1u << 2;        ///< bursts of jumps no shaft can make
  static constexpr std::uint32_t turbo_speed_implausible = 1u << 3;  ///< below what the compressor model gives
  // boost pressure sensor
  static constexpr std::uint32_t boost_pressure_range = 1u << 4;         ///< outside the sensor's valid range
  static constexpr std::uint32_t boost_pressure_implausible = 1u << 5;   ///< below what the turbo speed gives
  // wastegate actuator and its position sensor (actuator_monitor.hpp)
  static constexpr std::uint32_t wastegate_servo_fault = 1u << 6;        ///< the servo's own (start-up search)
  static constexpr std::uint32_t wastegate_outside_stops = 1u << 7;      ///< the position reads beyond the learned stops
  static constexpr std::uint32_t wastegate_no_movement = 1u << 8;        ///< driven, but it does not follow
  static constexpr std::uint32_t wastegate_overload = 1u << 9;           ///< the motor's I^2 t budget is spent
  // protections (protections.hpp)
  static constexpr std::uint32_t overspeed = 1u << 12;      ///< the turbo beyond its hard limit: wastegate open
  static constexpr std::uint32_t overboost = 1u << 13;      ///< latched until the request falls: wastegate open
  static constexpr std::uint32_t surge_limited = 1u << 14;  ///< the request was cut to the surge margin
  static constexpr std::uint32_t request_limited = 1u << 15;  ///< the request was cut to the overboost release level
  // what runs
  static constexpr std::uint32_t fallback_boost_feedback = 1u << 16;  ///< the turbo speed is not used
  static constexpr std::uint32_t fallback_feedforward = 1u << 17;     ///< the boost pressure is not used
  static constexpr std::uint32_t safe_state = 1u << 18;               ///< the wastegate is held open

  static constexpr std::uint32_t turbo_speed_faults = turbo_speed_dropout | turbo_speed_stuck | turbo_speed_noise | turbo_speed_implausible;
  static constexpr std::uint32_t boost_pressure_faults = boost_pressure_range | boost_pressure_implausible;
  static constexpr std::uint32_t actuator_faults = wastegate_servo_fault | wastegate_outside_stops | wastegate_no_movement | wastegate_overload;
};

}  // namespace spool

// The monitor of the electric wastegate actuator and its position sensor, stepped every fast
// step while the servo runs (servo/wastegate_servo.hpp). Three faults:
//
//   outside stops: the reading, normalised with the stops the start-up search learned,
//       y = (raw - raw_closed) / (raw_open - raw_closed), lies below -margin or above
//       1 + margin (or is not finite) for `outside_samples` samples: a broken wire, a short,
//       a sensor that slipped on its shaft;
//   no movement:  |r - y| above `tracking_band` while the duty drives with more than
//       `push_duty` from idle, for `no_movement_samples` samples: the motor or its driver is
//       open, or the valve is jammed;
//   overload:     the motor's I^2 t budget, on the current the duty would drive through the
//       stalled motor (Table 4.1 has no current sensor; a project that measures it passes it
//       instead, any finite `current` is used):
//         i = i_stall |d - d_idle| / (d_max - d_idle)   (or the measured current)
//         E[k] = clamp(E[k-1] + (i^2 - i_cont^2) Ts, 0, E_max),   fault while E >= E_max
//       where i_cont is the current the motor carries for ever and E_max the heat it may store
//       above that. A stalled motor at full duty spends the budget in E_max / (i_stall^2 -
//       i_cont^2); it comes back as the motor cools at the rate i_cont^2 when idle.
//
// The supervisor trips the servo to its fault state on any of them (latched until reset()).
// Run time: noexcept, no heap; a non-finite duty counts as full duty.
#pragma once

#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>

#include "spool/detail/limits.hpp"
#include "spool/safety/debounce.hpp"
#include "spool/safety/fault_status.hpp"
#include "spool/units.hpp"

namespace spool {

template <std::floating_point T>
class ActuatorMonitor {
 public:
  using scalar = T;
  struct input {
    T raw_position;            ///< the position sensor's reading
    T raw_closed, raw_open;    ///< the stops the servo learned
    units::Ratio<T> set_point; ///< what the servo is asked to hold
    T duty;                    ///< what it drives
    T current = std::numeric_limits<T>::quiet_NaN();  ///< A, measured; NaN: estimated from the duty
  };
  struct output {
    std::uint32_t faults;  ///< FaultStatus::wastegate_outside_stops, _no_movement, _overload
    T heat;                ///< E, A^2 s
  };
  struct Coefficients {
    T margin;
    std::uint32_t outside_samples;
    T tracking_band, push_duty;
    std::uint32_t no_movement_samples;
    T idle, inv_drive_range;  ///< d_idle, 1 / (d_max - d_idle)
    T stall_current, continuous_current_squared, heat_budget, sample_time;
  };

  ActuatorMonitor() noexcept = default;
  explicit ActuatorMonitor(const Coefficients& c) noexcept : c_(c) {}

  [[nodiscard]] output step(const input& in) noexcept {
    const T span = in.raw_open - in.raw_closed;
    const T y = (in.raw_position - in.raw_closed) / span;
    const bool inside = y >= -c_.margin && y <= T(1) + c_.margin;  // NaN: outside
    const bool outside = detail::debounce(outside_count_, !inside, c_.outside_samples);

    const T push = std::isfinite(in.duty) ? std::abs(in.duty - c_.idle) : T(1) / c_.inv_drive_range;
    const bool behind = !(std::abs(in.set_point.value() - y) <= c_.tracking_band);
    const bool stalled = detail::debounce(stall_count_, behind && push > c_.push_duty, c_.no_movement_samples);

    const T i =
        std::isfinite(in.current) ? in.current : c_.stall_current * detail::min(push * c_.inv_drive_range, T(1));
    const T heat = heat_ + (i * i - c_.continuous_current_squared) * c_.sample_time;
    // a current off the scale: the budget spent
    heat_ = std::isfinite(heat) ? detail::clamp(heat, T(0), c_.heat_budget) : c_.heat_budget;

    std::uint32_t f = 0;
    if (outside) f |= FaultStatus::wastegate_outside_stops;
    if (stalled) f |= FaultStatus::wastegate_no_movement;
    if (heat_ >= c_.heat_budget) f |= FaultStatus::wastegate_overload;
    return {f, heat_};
  }

  void reset() noexcept {
    outside_count_ = stall_count_ = 0;
    heat_ = T(0);
  }
  [[nodiscard]] const Coefficients& coefficients() const noexcept { return c_; }

 private:
  Coefficients c_{T(0.1), 1, T(0.2), T(0.2), 1, T(0.5), T(2), T(0), T(0), std::numeric_limits<T>::infinity(), T(0)};
  std::uint32_t outside_count_ = 0, stall_count_ = 0;
  T heat_ = T(0);
};

}  // namespace spool

// Monitors of the two sensors the cascade feeds back on, turbo speed and boost pressure. Each
// is a run-time block stepped every fast step; its output is the FaultStatus bits it finds
// now. Healing (how long a sensor must be healthy before the loop that uses it takes over
// again) is the supervisor's (supervised_boost_controller.hpp).
//
// TurboSpeedMonitor, on N_t alone:
//   dropout: N_t below `dropout_speed` (a running turbocharger is never that slow: a reading
//            of zero, or a sensor that gives 0 when it sees no edges), or not finite, for
//            `dropout_samples` samples;
//   stuck:   N_t within `stuck_band` of one value for `stuck_samples` samples while the boost
//            pressure moved by more than `stuck_pressure_change` from where it was when the
//            value was taken (a sensor that holds its last value when the edges stop); it
//            stays until the reading moves;
//   noise:   a CUSUM (detect/cusum.hpp, not latched) on r = 1 for each jump of more than
//            `burst_jump` from one sample to the next (more than the shaft can accelerate),
//            r = 0 otherwise; with drift d and threshold h it alarms after a burst of about
//            h / (1 - d) jumps, clears with the first quiet sample (the supervisor's recovery
//            time is the hysteresis), and jumps further apart than about 1 / d samples never
//            add up.
//
// BoostPressureMonitor: p_ic outside [min, max] or not finite for `samples` samples (a broken
// wire or a short reads at a rail).
//
// PlausibilityMonitor<Setpoint>, the two sensors against each other through the compressor
// model: the set point f1 of the controller (setpoint/), given the measured p_ic and m_a as
// the request, is the turbo speed the compressor needs for that pressure ratio at that flow:
//   e = (N_t - f1(p_ic, m_a, p_01, T_01)) / N_scale
// Two CUSUMs (direct residuals) accumulate (e_0 - e) - tol_low and (e - e_0) - tol_high, where
// e_0 is the residual of a healthy pair (f1 is a fit: its bias on the engine, calibrated from
// a fault-free run). A low N_t against
// p_ic alarms `turbo_speed_implausible`, a high one `boost_pressure_implausible`: one residual
// cannot tell which sensor is wrong, so each side blames the sensor whose fallback errs
// towards less boost (docs/safety/supervisor.md, "Isolation"). The residual is only
// accumulated where the compressor's speed lines are steep enough to tell (p_ic / p_01 above
// `min_pressure_ratio` and a flow above `min_air_flow`); elsewhere both statistics decay by
// their drift.
//
// Each monitor also flags a reading that fails its check now, before any debounce (`suspect`):
// the supervisor does not give such a reading to the loops but holds the last good one.
//
// Run time: noexcept, no heap; any input (NaN included) gives a defined status.
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <string>

#include "spool/block.hpp"
#include "spool/detect/cusum.hpp"
#include "spool/expected.hpp"
#include "spool/safety/debounce.hpp"
#include "spool/safety/fault_status.hpp"
#include "spool/setpoint/setpoint_ports.hpp"
#include "spool/units.hpp"

namespace spool {

template <std::floating_point T>
class TurboSpeedMonitor {
 public:
  using scalar = T;
  struct input {
    units::AngularVelocity<T> turbo_speed;
    units::Pressure<T> boost_pressure;
  };
  struct output {
    std::uint32_t faults;  ///< FaultStatus::turbo_speed_dropout, _stuck, _noise
    bool suspect;          ///< this reading failed a check (before any debounce): not for the loops
  };
  struct Coefficients {
    T dropout_speed;
    std::uint32_t dropout_samples;
    T stuck_band;
    std::uint32_t stuck_samples;
    T stuck_pressure_change;
    T burst_jump;
    Cusum<T> burst;
  };

  TurboSpeedMonitor() noexcept = default;
  explicit TurboSpeedMonitor(const Coefficients& c) noexcept : c_(c) {}

  [[nodiscard]] output step(const input& in) noexcept {
    const T n = in.turbo_speed.value(), p = in.boost_pressure.value();
    const bool finite = std::isfinite(n);
    const bool dropout = detail::debounce(dropout_count_, !(finite && n >= c_.dropout_speed), c_.dropout_samples);
    if (finite) {
      if (!(std::abs(n - held_) <= c_.stuck_band)) {
        held_ = n;
        held_pressure_ = p;
        stuck_count_ = 0;
        stuck_ = false;
      } else {
        const bool held = detail::debounce(stuck_count_, true, c_.stuck_samples);
        if (!std::isfinite(held_pressure_)) held_pressure_ = p;
        if (held && std::abs(p - held_pressure_) > c_.stuck_pressure_change) stuck_ = true;
      }
    }
    const bool jump = finite && std::isfinite(last_) && std::abs(n - last_) > c_.burst_jump;
    const bool burst = c_.burst.step({jump ? T(1) : T(0)}).alarm;
    if (finite) last_ = n;
    std::uint32_t f = 0;
    if (dropout) f |= FaultStatus::turbo_speed_dropout;
    if (stuck_) f |= FaultStatus::turbo_speed_stuck;
    if (burst) f |= FaultStatus::turbo_speed_noise;
    return {f, !finite || !(n >= c_.dropout_speed) || jump};
  }

  void reset() noexcept {
    c_.burst.reset();
    dropout_count_ = stuck_count_ = 0;
    stuck_ = false;
    held_ = held_pressure_ = last_ = std::numeric_limits<T>::quiet_NaN();
  }
  [[nodiscard]] const Coefficients& coefficients() const noexcept { return c_; }

 private:
  Coefficients c_{T(0), 1, T(0), 1, T(0), std::numeric_limits<T>::infinity(), Cusum<T>{}};
  std::uint32_t dropout_count_ = 0, stuck_count_ = 0;
  bool stuck_ = false;
  T held_ = std::numeric_limits<T>::quiet_NaN(), held_pressure_ = std::numeric_limits<T>::quiet_NaN();
  T last_ = std::numeric_limits<T>::quiet_NaN();
};

template <std::floating_point T>
class BoostPressureMonitor {
 public:
  using scalar = T;
  struct input {
    units::Pressure<T> boost_pressure;
  };
  struct output {
    std::uint32_t faults;  ///< FaultStatus::boost_pressure_range
    bool suspect;          ///< this reading is out of range (before the debounce): not for the loops
    bool above;            ///< it is above the range (a short to supply, or a real overboost)
  };
  struct Coefficients {
    T min, max;
    std::uint32_t samples;
  };

  BoostPressureMonitor() noexcept = default;
  explicit BoostPressureMonitor(const Coefficients& c) noexcept : c_(c) {}

  [[nodiscard]] output step(const input& in) noexcept {
    const T p = in.boost_pressure.value();
    const bool in_range = p >= c_.min && p <= c_.max;  // NaN: out of range
    const bool fault = detail::debounce(count_, !in_range, c_.samples);
    return {fault ? FaultStatus::boost_pressure_range : 0u, !in_range, p > c_.max};
  }
  void reset() noexcept { count_ = 0; }
  [[nodiscard]] const Coefficients& coefficients() const noexcept { return c_; }

 private:
  Coefficients c_{-std::numeric_limits<T>::infinity(), std::numeric_limits<T>::infinity(), 1};
  std::uint32_t count_ = 0;
};

template <class Setpoint>
class PlausibilityMonitor {
 public:
  using scalar = typename Setpoint::scalar;
  using T = scalar;
  struct input {
    units::AngularVelocity<T> turbo_speed;
    units::Pressure<T> boost_pressure;
    units::MassFlow<T> air_flow;
    units::Pressure<T> ambient_pressure;
    units::Temperature<T> ambient_temperature;
  };
  struct output {
    std::uint32_t faults;  ///< FaultStatus::turbo_speed_implausible, boost_pressure_implausible
    T residual;            ///< e, NaN where it is not evaluated
  };
  struct Coefficients {
    Setpoint model;   ///< f1, evaluated at the measured p_ic and m_a
    T inv_scale;      ///< 1 / N_scale
    T offset;         ///< e_0, the residual of a healthy pair (f1's own bias)
    T min_pressure_ratio, min_air_flow;
    Cusum<T> low, high;  ///< drifts tol_low and tol_high
  };

  PlausibilityMonitor() noexcept = default;
  explicit PlausibilityMonitor(const Coefficients& c) noexcept : c_(c) {}

  [[nodiscard]] output step(const input& in) noexcept {
    const T p = in.boost_pressure.value(), p01 = in.ambient_pressure.value(), n = in.turbo_speed.value();
    const bool valid = std::isfinite(n) && p01 > T(0) && p >= c_.min_pressure_ratio * p01 && in.air_flow.value() >= c_.min_air_flow &&
                       std::isfinite(p + in.air_flow.value() + in.ambient_temperature.value());
    T e = std::numeric_limits<T>::quiet_NaN();
    T r_low = T(0), r_high = T(0);  // outside the valid region the statistics decay by their drifts
    if (valid) {
      const auto f1 = c_.model.step({in.boost_pressure, in.air_flow, in.ambient_pressure, in.ambient_temperature});
      e = (n - f1.turbo_speed.value()) * c_.inv_scale;
      if (std::isfinite(e)) {
        r_low = c_.offset - e;
        r_high = e - c_.offset;
      }
    }
    std::uint32_t f = 0;
    if (c_.low.step({r_low}).alarm) f |= FaultStatus::turbo_speed_implausible;
    if (c_.high.step({r_high}).alarm) f |= FaultStatus::boost_pressure_implausible;
    return {f, e};
  }

  void reset() noexcept {
    c_.model.reset();
    c_.low.reset();
    c_.high.reset();
  }
  [[nodiscard]] const Coefficients& coefficients() const noexcept { return c_; }

 private:
  Coefficients c_{Setpoint{}, T(0), T(0), T(1), T(0), Cusum<T>{}, Cusum<T>{}};
};

}  // namespace spool

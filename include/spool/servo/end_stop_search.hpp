// The start-up end-stop search of section 4.5.2 (Ni et al. 2013): with the position
// controller on standby, a slow up-sweep to the open stop and then a down-sweep to the
// closed one. Each stop is confirmed by CUSUM (4.57) on the position derivative: the
// statistic grows while |dy/dt| is below a threshold (the valve has stopped) and the alarm
// marks the stop. The two raw sensor readings are stored, and the servo normalises the
// travel with them (0 closed, 1 open).
//
// The derivative is taken on the low-pass filtered raw reading, over a window of W samples,
// (y_f[k] - y_f[k-W]) / (W Ts), so that sensor noise does not hide the rest. At the alarm,
// the stop is the filtered reading.
//
// Faults, each into a latched state with the fault duty (idle by default: no torque):
//   no_movement       the sensor moved less than `min_movement` over the whole search
//   stops_too_close   the stops found are less than `min_span` apart
//   timeout           no confirmation within `timeout`
// Run time: noexcept, allocation-free; a non-finite reading (or one beyond 1e6) counts as
// "moving" for the CUSUM and is left out of the filter.
#pragma once

#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>

#include "spool/control/lowpass.hpp"
#include "spool/detail/limits.hpp"
#include "spool/detect/cusum.hpp"
#include "spool/expected.hpp"
#include "spool/units.hpp"

namespace spool {

enum class EndStopSearchState : std::uint8_t { up_sweep, down_sweep, done, fault_no_movement, fault_stops_too_close, fault_timeout };

[[nodiscard]] constexpr bool is_fault(EndStopSearchState s) noexcept {
  return s == EndStopSearchState::fault_no_movement || s == EndStopSearchState::fault_stops_too_close ||
         s == EndStopSearchState::fault_timeout;
}

struct EndStopSearchOptions {
  units::Time<double> sample_time = units::ms(1.0);
  double sweep_pwm = 0.06;                        ///< duty offset from idle during a sweep
  double derivative_threshold = 0.08;             ///< |dy/dt| below this counts as stopped, sensor units/s
  double confirmation_samples = 120;              ///< CUSUM threshold: samples at rest to confirm
  double cusum_drift = 0.2;
  units::Frequency<double> filter_cutoff = units::Hz(40.0);
  units::Time<double> timeout = units::seconds(8.0);
  double min_movement = 0.02;                     ///< sensor units
  double min_span = 0.2;                          ///< sensor units between the two stops
};

template <std::floating_point T>
class EndStopSearch {
 public:
  static constexpr std::size_t window = 20;  ///< W, samples of the derivative

  struct Coefficients {
    T ts, sweep_pwm, min_movement, min_span;
    long timeout_samples;
    LowPassFilter<T> filter;
    Cusum<T> cusum;
  };

  EndStopSearch() noexcept = default;
  explicit EndStopSearch(const Coefficients& c) noexcept : c_(c) { reset(); }

  void reset() noexcept {
    state_ = EndStopSearchState::up_sweep;
    samples_ = 0;
    filled_ = 0;
    head_ = 0;
    open_ = closed_ = T(0);
    lo_ = std::numeric_limits<T>::infinity();
    hi_ = -std::numeric_limits<T>::infinity();
    c_.cusum.reset();
    primed_ = false;
  }

  /// One sample: the raw reading in; the duty offset from idle to apply (+ towards open).
  [[nodiscard]] T step(T raw) noexcept {
    if (state_ == EndStopSearchState::done || is_fault(state_)) return T(0);
    if (++samples_ > c_.timeout_samples) return fail(EndStopSearchState::fault_timeout);
    T derivative = std::numeric_limits<T>::quiet_NaN();
    if (std::abs(raw) < T(1e6)) {  // finite and plausibly a sensor reading
      if (!primed_) {
        c_.filter.reset(units::Ratio<T>::from_value(raw));
        primed_ = true;
      }
      const T y = c_.filter.step({units::Ratio<T>::from_value(raw)}).y.value();
      lo_ = detail::min(lo_, y);
      hi_ = detail::max(hi_, y);
      if (filled_ == window) derivative = (y - history_[head_]) / (T(window) * c_.ts);
      history_[head_] = y;
      head_ = (head_ + 1) % window;
      filled_ = detail::min(filled_ + 1, window);
      last_ = y;
    }
    if (!c_.cusum.step({derivative}).alarm) return state_ == EndStopSearchState::up_sweep ? c_.sweep_pwm : -c_.sweep_pwm;
    if (state_ == EndStopSearchState::up_sweep) {
      open_ = last_;
      state_ = EndStopSearchState::down_sweep;
      c_.cusum.reset();
      filled_ = 0;  // the derivative restarts with the motion the other way
      return -c_.sweep_pwm;
    }
    closed_ = last_;
    if (!(hi_ - lo_ >= c_.min_movement)) return fail(EndStopSearchState::fault_no_movement);
    if (!(std::abs(open_ - closed_) >= c_.min_span)) return fail(EndStopSearchState::fault_stops_too_close);
    state_ = EndStopSearchState::done;
    return T(0);
  }

  [[nodiscard]] EndStopSearchState state() const noexcept { return state_; }
  [[nodiscard]] T open_reading() const noexcept { return open_; }
  [[nodiscard]] T closed_reading() const noexcept { return closed_; }
  [[nodiscard]] long samples() const noexcept { return samples_; }
  [[nodiscard]] const Coefficients& coefficients() const noexcept { return c_; }

 private:
  T fail(EndStopSearchState s) noexcept {
    state_ = s;
    return T(0);
  }

  Coefficients c_{};
  EndStopSearchState state_ = EndStopSearchState::up_sweep;
  std::array<T, window> history_{};
  std::size_t filled_ = 0, head_ = 0;
  long samples_ = 0;
  T open_{0}, closed_{0}, last_{0}, lo_{0}, hi_{0};
  bool primed_ = false;
};

template <std::floating_point T>
[[nodiscard]] Expected<EndStopSearch<T>> design_end_stop_search(const EndStopSearchOptions& o) {
  const double ts = o.sample_time.value();
  for (double v : {ts, o.sweep_pwm, o.derivative_threshold, o.confirmation_samples, o.cusum_drift, o.timeout.value(),
                   o.min_movement, o.min_span})
    if (!std::isfinite(v)) return make_error(Errc::not_finite, "design_end_stop_search: every option must be finite");
  if (!(ts > 0)) return make_error(Errc::invalid_argument, "design_end_stop_search: the sample time must be positive");
  if (!(o.sweep_pwm > 0 && o.sweep_pwm <= 0.5))
    return make_error(Errc::invalid_argument, "design_end_stop_search: the sweep PWM must lie in (0, 0.5]");
  if (!(o.timeout.value() > ts)) return make_error(Errc::invalid_argument, "design_end_stop_search: the timeout must exceed a sample");
  if (!(o.min_movement > 0) || !(o.min_span > 0))
    return make_error(Errc::invalid_argument, "design_end_stop_search: the minimum movement and span must be positive");
  auto filter = design_lowpass<T>(o.filter_cutoff, o.sample_time);
  if (!filter) return make_error(filter.error().code, "design_end_stop_search: " + filter.error().message);
  auto cusum = design_cusum<T>({.threshold = o.confirmation_samples, .drift = o.cusum_drift, .residual = CusumResidual::below_threshold,
                                .signal_threshold = o.derivative_threshold, .latch = true});
  if (!cusum) return make_error(cusum.error().code, "design_end_stop_search: " + cusum.error().message);
  return EndStopSearch<T>({static_cast<T>(ts), static_cast<T>(o.sweep_pwm), static_cast<T>(o.min_movement),
                           static_cast<T>(o.min_span), static_cast<long>(std::ceil(o.timeout.value() / ts)), *filter, *cusum});
}

}  // namespace spool

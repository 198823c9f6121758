// A sensor of the plant side: what the ECU reads instead of the true signal. Simulation code:
// noexcept and allocation-free per update; finite for any input.
//
//   sensing element   tau y' = x - y                 (first-order lag; tau = 0: none)
//   sampling          every `sample_time`, at the first plant step that reaches it, the
//                     reading is taken and held until the next sample
//   reading           q(offset + gain y + n),  n ~ N(0, noise^2) drawn at each sample,
//                     q() rounding to `resolution` and limiting to [reading_min, reading_max]
//
// The lag is integrated exactly for a signal linear over each plant step (first-order hold):
//   y+ = a y + (1 - a) x1 + (a - (1 - a) tau / dt) (x1 - x0),   a = exp(-dt / tau).
// The noise is Gaussian by Marsaglia's polar method on a SplitMix64 stream, one stream per
// sensor, so that each sensor's noise is reproducible from its seed alone.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace spool::plant {

struct SensorParameters {
  double time_constant = 0.0;  ///< s, first-order lag of the sensing element; 0 for none
  double sample_time = 1e-3;   ///< s; 0 samples at every plant step
  double noise = 0.0;          ///< standard deviation of the additive noise, in the reading's unit
  double resolution = 0.0;     ///< quantisation step of the reading; 0 for none
  double gain = 1.0;           ///< reading per unit of the sensed signal
  double offset = 0.0;
  double reading_min = -std::numeric_limits<double>::max();  ///< the range the reading is limited to
  double reading_max = std::numeric_limits<double>::max();
};

namespace detail {
/// Standard normal deviates: Marsaglia's polar method on SplitMix64 (Steele, Lea and Flood 2014),
/// two per accepted point.
class GaussianStream {
 public:
  explicit GaussianStream(std::uint64_t seed = 1) noexcept : state_(seed) {}
  [[nodiscard]] double next() noexcept {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    // Marsaglia's polar form: a point uniform in the unit disc, no trigonometric functions;
    // each try succeeds with probability pi / 4, and the tries are capped so the draw is bounded
    double a = 0.0, b = 0.0, q = 0.0;
    for (int tries = 0; tries < 64 && !(q > 0.0 && q < 1.0); ++tries) {
      a = 2.0 * uniform() - 1.0;
      b = 2.0 * uniform() - 1.0;
      q = a * a + b * b;
    }
    if (!(q > 0.0 && q < 1.0)) return 0.0;
    const double f = std::sqrt(-2.0 * std::log(q) / q);
    spare_ = b * f;
    has_spare_ = true;
    return a * f;
  }

 private:
  [[nodiscard]] std::uint64_t bits() noexcept {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // in [0, 1): 53 random bits
  [[nodiscard]] double uniform() noexcept { return static_cast<double>(bits() >> 11) * 0x1.0p-53; }

  std::uint64_t state_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};
}  // namespace detail

class Sensor {
 public:
  explicit Sensor(const SensorParameters& p = {}, std::uint64_t seed = 1) noexcept : p_(p), noise_(seed) {}

  /// The element settled at `value`, a fresh sample taken now.
  void reset(double value) noexcept {
    x_ = y_ = finite(value, 0.0);
    clock_ = 0.0;
    sample();
  }

  /// The plant has advanced by dt and the true signal is now `value` (linear in between).
  void update(double value, double dt) noexcept {
    const double x1 = finite(value, x_);
    if (!(dt > 0.0)) return;
    if (p_.time_constant > 0.0) {
      if (dt != lag_dt_) {
        lag_dt_ = dt;
        lag_a_ = std::exp(-dt / p_.time_constant);
        lag_b_ = lag_a_ - (1.0 - lag_a_) * p_.time_constant / dt;
      }
      y_ = lag_a_ * y_ + (1.0 - lag_a_) * x1 + lag_b_ * (x1 - x_);
    } else {
      y_ = x1;
    }
    x_ = x1;
    clock_ += dt;
    // a sample is due once the clock reaches the period (within rounding of the steps' sum)
    if (clock_ >= p_.sample_time * (1.0 - 1e-9)) {
      clock_ = std::max(clock_ - p_.sample_time, 0.0);
      if (clock_ >= p_.sample_time) clock_ = 0.0;  // steps longer than the period: one sample per step
      sample();
    }
  }

  [[nodiscard]] double reading() const noexcept { return reading_; }
  /// The sensing element's output before sampling, noise and quantisation.
  [[nodiscard]] double element() const noexcept { return y_; }
  [[nodiscard]] const SensorParameters& parameters() const noexcept { return p_; }

 private:
  [[nodiscard]] static double finite(double v, double fallback) noexcept { return std::isfinite(v) ? v : fallback; }
  void sample() noexcept {
    double r = p_.offset + p_.gain * y_;
    if (p_.noise > 0.0) r += p_.noise * noise_.next();
    if (p_.resolution > 0.0) r = std::round(r / p_.resolution) * p_.resolution;
    reading_ = std::clamp(finite(r, p_.offset), p_.reading_min, p_.reading_max);
  }

  SensorParameters p_;
  detail::GaussianStream noise_;
  double x_ = 0.0, y_ = 0.0, reading_ = 0.0, clock_ = 0.0;
  double lag_dt_ = -1.0, lag_a_ = 0.0, lag_b_ = 0.0;
};

}  // namespace spool::plant

// The cumulative-sum (CUSUM) change detector of (4.57).
//
//   T[k] = max(0, T[k-1] + r[k] - drift),  T[0] = 0,   alarm when T[k] >= threshold
//
// (Nyberg and Frisk 2014; Page 1954). The residual r is either given directly, or made by a
// threshold test on a signal, as the end-stop search of section 4.5.2 does on the position
// derivative: r = +1 while |signal| < signal_threshold (the actuator has stopped), r = -1
// otherwise. The statistic then grows by one per sample at rest and the alarm comes
// `threshold` samples after the stop, while the drift lets an occasional noisy sample
// through without an alarm. The thesis writes r[k-1]; spool uses the sample just taken, which
// moves the alarm one sample earlier and is otherwise the same.
//
// Ports:   input  { residual }       the residual, or the signal under the threshold test
//          output { statistic, alarm }
// The statistic is kept in [0, threshold] once it alarms, so it can neither overflow nor take
// long to fall back when the alarm is not latched. A non-finite input counts as "not at rest"
// (r = -1 in the threshold test) or is ignored (direct residual).
#pragma once

#include <cmath>
#include <concepts>
#include <string>

#include "spool/block.hpp"
#include "spool/detail/limits.hpp"
#include "spool/expected.hpp"

namespace spool {

enum class CusumResidual {
  direct,          ///< the input is the residual r
  below_threshold  ///< r = +1 if |input| < signal_threshold, else -1
};

struct CusumOptions {
  double threshold;                 ///< alarm level of T
  double drift = 0.0;               ///< subtracted from every residual
  CusumResidual residual = CusumResidual::direct;
  double signal_threshold = 0.0;    ///< for below_threshold: |input| below this counts as at rest
  bool latch = true;                ///< the alarm stays until reset()
};

template <std::floating_point T>
class Cusum {
 public:
  using scalar = T;
  struct input {
    T residual;
  };
  struct output {
    T statistic;
    bool alarm;
  };
  struct Coefficients {
    T threshold, drift, signal_threshold;
    CusumResidual residual;
    bool latch;
  };

  constexpr Cusum() noexcept = default;
  constexpr explicit Cusum(const Coefficients& c) noexcept : c_(c) {}

  [[nodiscard]] constexpr output step(const input& in) noexcept {
    T r;
    if (c_.residual == CusumResidual::below_threshold) {
      r = std::abs(in.residual) < c_.signal_threshold ? T(1) : T(-1);  // NaN compares false: not at rest
    } else {
      if (!std::isfinite(in.residual)) return {t_, alarm_};
      r = in.residual;
    }
    t_ = detail::clamp(t_ + r - c_.drift, T(0), c_.threshold);
    alarm_ = (c_.latch && alarm_) || t_ >= c_.threshold;
    return {t_, alarm_};
  }

  constexpr void reset() noexcept {
    t_ = T(0);
    alarm_ = false;
  }
  [[nodiscard]] constexpr const Coefficients& coefficients() const noexcept { return c_; }

 private:
  Coefficients c_{T(1), T(0), T(0), CusumResidual::direct, true};
  T t_{0};
  bool alarm_{false};
};

template <std::floating_point T>
[[nodiscard]] Expected<Cusum<T>> design_cusum(const CusumOptions& o) {
  if (!std::isfinite(o.threshold) || !std::isfinite(o.drift) || !std::isfinite(o.signal_threshold))
    return make_error(Errc::not_finite, "design_cusum: the threshold, drift and signal threshold must be finite");
  if (!(o.threshold > 0)) return make_error(Errc::invalid_argument, "design_cusum: the threshold must be positive");
  if (o.drift < 0) return make_error(Errc::invalid_argument, "design_cusum: the drift must not be negative");
  if (o.residual == CusumResidual::below_threshold && !(o.signal_threshold > 0))
    return make_error(Errc::invalid_argument, "design_cusum: the threshold test needs a positive signal threshold");
  if (o.residual == CusumResidual::below_threshold && !(o.drift < 1))
    return make_error(Errc::invalid_argument,
                      "design_cusum: with residuals of +-1 a drift of 1 or more never lets the statistic grow");
  return Cusum<T>({static_cast<T>(o.threshold), static_cast<T>(o.drift), static_cast<T>(o.signal_threshold), o.residual,
                   o.latch});
}

static_assert(assert_block<Cusum<float>>());
static_assert(assert_block<Cusum<double>>());

}  // namespace spool

// The conditional integrator of the boost loop (4.26).
//
//   F_boost(s) = 0        if u_wg = 0 (closed) and p_ic < p_ic,ref   (cannot raise boost further)
//              = 0        if u_wg = 1 (open)   and p_ic > p_ic,ref   (cannot lower boost further)
//              = K_I / s  otherwise
//
// The integrator removes the static error that the set-point feed-forward leaves. While
// the wastegate sits at a limit with the error pushing further into it, the integrator is
// frozen; when that has held for `hold_samples` consecutive samples it is read as a large
// change of operating point and the integrator is reset to zero, so that a new correction
// is built from scratch (section 4.3.2). Integration is backward Euler, I += K_I Ts e.
//
// One addition to (4.26): step_held(), which the cascade calls while its inner loop is still in
// transient (the turbo speed far from its reference), stops the integrator where it is. F_boost is to
// remove the static error the feed-forward leaves; during a step the boost error is the inner
// loop's transient, and integrating it winds the correction up against a response that is
// already on its way (an overshoot once the boost arrives). With step() alone this is (4.26) as
// published.
//
// Ports:   input  { reference, measurement }  InputUnit (boost pressure),
//                 { wastegate_position }      Ratio, 0 closed, 1 open (the thesis' convention)
//          output { correction }              OutputUnit (turbo speed), within the limits
//                 { blocked }                 true while the condition of (4.26) holds
// Run time: a non-finite input holds the output and the state.
#pragma once

#include <cmath>
#include <concepts>
#include <cstdint>
#include <string>

#include "spool/block.hpp"
#include "spool/detail/limits.hpp"
#include "spool/expected.hpp"
#include "spool/units.hpp"

namespace spool {

struct ConditionalIntegratorOptions {
  units::Time<double> sample_time;
  double integral_gain;               ///< K_I, output unit per input unit per second
  std::uint32_t hold_samples = 5;     ///< consecutive blocked samples before the reset
  double position_tolerance = 0.005;  ///< a position within this of 0 or 1 counts as at the limit
  double output_min = -1.0;           ///< in the output unit
  double output_max = 1.0;
};

template <std::floating_point T, class InputUnit = units::si::pressure, class OutputUnit = units::si::angular_velocity>
class ConditionalIntegrator {
 public:
  using scalar = T;
  using input_signal = boost::units::quantity<InputUnit, T>;
  using output_signal = boost::units::quantity<OutputUnit, T>;
  struct input {
    input_signal reference;
    input_signal measurement;
    units::Ratio<T> wastegate_position;
  };
  struct output {
    output_signal correction;
    bool blocked;
  };
  struct Coefficients {
    T ki_ts, closed_limit, open_limit, out_min, out_max;
    std::uint32_t hold_samples;
  };

  constexpr ConditionalIntegrator() noexcept = default;
  constexpr explicit ConditionalIntegrator(const Coefficients& c) noexcept : c_(c) { reset(); }

  [[nodiscard]] constexpr output step(const input& in) noexcept { return step_with<true>(in); }
  /// One sample standing still: no integration (the reset of (4.26) still acts).
  [[nodiscard]] constexpr output step_held(const input& in) noexcept { return step_with<false>(in); }

  /// Ports for spool::cascade (spool/compose/ports.hpp).
  static constexpr auto& reference_of(input& in) noexcept { return in.reference; }
  static constexpr const auto& command_of(const output& out) noexcept { return out.correction; }

  constexpr void reset() noexcept {
    i_ = detail::clamp(T(0), c_.out_min, c_.out_max);
    blocked_count_ = 0;
  }

  [[nodiscard]] constexpr const Coefficients& coefficients() const noexcept { return c_; }

 private:
  template <bool Integrate>
  [[nodiscard]] constexpr output step_with(const input& in) noexcept {
    const T r = in.reference.value(), y = in.measurement.value(), u = in.wastegate_position.value();
    if (!std::isfinite(r) || !std::isfinite(y) || !std::isfinite(u))
      return {output_signal::from_value(i_), blocked_count_ > 0};
    const T e = r - y;
    const bool blocked = (u <= c_.closed_limit && e > T(0)) || (u >= c_.open_limit && e < T(0));
    if (blocked) {
      if (blocked_count_ < c_.hold_samples) ++blocked_count_;
      if (blocked_count_ >= c_.hold_samples) i_ = detail::clamp(T(0), c_.out_min, c_.out_max);
    } else {
      blocked_count_ = 0;
      const T next = i_ + c_.ki_ts * e;
      if (Integrate && std::isfinite(next)) i_ = detail::clamp(next, c_.out_min, c_.out_max);
    }
    return {output_signal::from_value(i_), blocked};
  }

  Coefficients c_{T(0), T(0), T(1), T(-1), T(1), 1};
  T i_{0};
  std::uint32_t blocked_count_{0};
};

template <std::floating_point T, class InputUnit = units::si::pressure, class OutputUnit = units::si::angular_velocity>
[[nodiscard]] Expected<ConditionalIntegrator<T, InputUnit, OutputUnit>> design_conditional_integrator(
    const ConditionalIntegratorOptions& o) {
  const double Ts = o.sample_time.value();
  for (auto [v, name] : {std::pair{Ts, "the sample time"}, {o.integral_gain, "K_I"},
                         {o.position_tolerance, "the position tolerance"}, {o.output_min, "output_min"},
                         {o.output_max, "output_max"}})
    if (!std::isfinite(v))
      return make_error(Errc::not_finite, std::string("design_conditional_integrator: ") + name + " is not finite");
  if (!(Ts > 0.0)) return make_error(Errc::invalid_argument, "design_conditional_integrator: the sample time must be positive");
  if (o.hold_samples == 0)
    return make_error(Errc::invalid_argument, "design_conditional_integrator: hold_samples must be at least 1");
  if (!(o.position_tolerance >= 0.0 && o.position_tolerance < 0.5))
    return make_error(Errc::invalid_argument, "design_conditional_integrator: the position tolerance must lie in [0, 0.5)");
  if (!(o.output_min < o.output_max))
    return make_error(Errc::invalid_argument, "design_conditional_integrator: output_min must be below output_max");
  typename ConditionalIntegrator<T, InputUnit, OutputUnit>::Coefficients c{
      static_cast<T>(o.integral_gain * Ts), static_cast<T>(o.position_tolerance),
      static_cast<T>(1.0 - o.position_tolerance), static_cast<T>(o.output_min), static_cast<T>(o.output_max),
      o.hold_samples};
  for (T x : {c.ki_ts, c.out_min, c.out_max})
    if (!std::isfinite(x))
      return make_error(Errc::not_finite, "design_conditional_integrator: a coefficient overflows the scalar type");
  return ConditionalIntegrator<T, InputUnit, OutputUnit>(c);
}

static_assert(assert_block<ConditionalIntegrator<float>>());
static_assert(assert_block<ConditionalIntegrator<double>>());

}  // namespace spool

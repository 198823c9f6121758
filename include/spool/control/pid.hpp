// Discrete PID controller (4.46) with filtered derivative (4.45), output limits and
// anti-windup by back-calculation from the output actually applied (Fig. 4.20).
//
//   F(z) = Kp (1 + Ts z / (Ti (z - 1)) + Td (z - 1) / (mu Td (z - 1) + Ts z))        (4.46)
//
// the backward-Euler (s = (z - 1) / (Ts z)) image of Kp (1 + 1/(Ti s) + Td s / (mu Td s + 1)).
// Per sample, with e = r - y:
//   P[k] = Kp e[k]
//   I[k] = I[k-1] + Kp Ts / Ti e[k]
//   D[k] = (mu Td D[k-1] + Kp Td (d[k] - d[k-1])) / (mu Td + Ts),   d = e, or d = -y on measurement
//   v[k] = P + I + D,   u[k] = clamp(v, u_min, u_max)
//   I[k] += kb (u_applied - v)       back-calculation; kb = 1 substitutes the whole difference
//                                    at once, as Fig. 4.20 does
// u_applied is the block's own saturated u, unless the caller reports, after step(), what
// it really applied through track(): the speed loop feeds back f_turb(sat(u_wg)), the
// virtual signal of the position that was commanded. The integrator is also kept within
// [u_min, u_max]. Without integral action (Ti = +infinity) the integrator stays at zero.
// step_held() holds the integrator for a sample (conditional integration, as the cascade's
// outer loop does while its inner loop is in transient): I[k] = I[k-1], P and D act as usual.
//
// Ports:   input  { reference, measurement }   InputUnit
//          output { u, unsaturated }           OutputUnit; u within [u_min, u_max]
// Run time: the first sample primes the derivative (no kick at start-up). A non-finite
// input, or a sample whose arithmetic overflows, leaves the state alone and holds the
// last output.
#pragma once

#include <cmath>
#include <concepts>
#include <string>

#include "spool/block.hpp"
#include "spool/control/imc.hpp"
#include "spool/detail/limits.hpp"
#include "spool/expected.hpp"
#include "spool/units.hpp"

namespace spool {

struct PidOptions {
  units::Time<double> sample_time;
  double mu = 0.1;                          ///< derivative filter (4.45); 0 is a pure backward difference
  double output_min = -1.0;                 ///< in the output unit
  double output_max = 1.0;
  bool derivative_on_measurement = false;   ///< D acts on -y instead of e: no kick on set-point jumps
  double back_calculation_gain = 1.0;       ///< kb in (0, 1]
};

template <std::floating_point T, class InputUnit = units::si::dimensionless, class OutputUnit = InputUnit>
class Pid {
 public:
  using scalar = T;
  using input_signal = boost::units::quantity<InputUnit, T>;
  using output_signal = boost::units::quantity<OutputUnit, T>;
  struct input {
    input_signal reference;
    input_signal measurement;
  };
  struct output {
    output_signal u;            ///< saturated command
    output_signal unsaturated;  ///< P + I + D before the limits
  };

  struct Coefficients {
    T kp, ki, ad, bd, kb, u_min, u_max;
    T i_min, i_max;  ///< the integrator's range: [u_min, u_max], or [0, 0] without integral action
    bool derivative_on_measurement;
  };

  constexpr Pid() noexcept = default;
  constexpr explicit Pid(const Coefficients& c) noexcept : c_(c) { reset(); }

  [[nodiscard]] constexpr output step(const input& in) noexcept { return step_with<true>(in); }
  /// One sample with the integrator held (conditional integration): I[k] = I[k-1], P and D act.
  [[nodiscard]] constexpr output step_held(const input& in) noexcept { return step_with<false>(in); }

  /// Reports the output actually applied after the caller's own saturation (Fig. 4.20):
  /// the integrator takes the further difference from the block's own saturated output.
  constexpr void track(output_signal applied) noexcept {
    const T a = applied.value();
    if (!std::isfinite(a)) return;
    i_ = detail::clamp(i_ + c_.kb * (a - u_), c_.i_min, c_.i_max);
    u_ = detail::clamp(a, c_.u_min, c_.u_max);
  }

  /// Moves the integrator by `delta` (within its range): a feedforward that enters through the
  /// integrator, so that the next output computed carries it and the anti-windup acts on the
  /// sum (an output held for a non-finite input does not).
  constexpr void shift(output_signal delta) noexcept {
    const T d = delta.value();
    if (std::isfinite(d)) i_ = detail::clamp(i_ + d, c_.i_min, c_.i_max);
  }

  /// Ports for spool::cascade (spool/compose/ports.hpp).
  static constexpr auto& reference_of(input& in) noexcept { return in.reference; }
  static constexpr const auto& command_of(const output& out) noexcept { return out.u; }

  constexpr void reset() noexcept {
    i_ = detail::clamp(T(0), c_.i_min, c_.i_max);
    d_ = 0;
    d_prev_ = 0;
    v_ = u_ = i_;
    primed_ = false;
  }
  /// Bumpless start: the integrator takes `u0`, so that the first output is u0 at zero error
  /// (a controller without integral action only holds u0 until its first step).
  constexpr void reset(output_signal u0) noexcept {
    reset();
    if (!std::isfinite(u0.value())) return;
    v_ = u_ = detail::clamp(u0.value(), c_.u_min, c_.u_max);
    i_ = detail::clamp(u_, c_.i_min, c_.i_max);
  }

  [[nodiscard]] constexpr const Coefficients& coefficients() const noexcept { return c_; }
  [[nodiscard]] constexpr T integrator() const noexcept { return i_; }

 private:
  template <bool Integrate>
  [[nodiscard]] constexpr output step_with(const input& in) noexcept {
    const T r = in.reference.value(), y = in.measurement.value();
    if (!std::isfinite(r) || !std::isfinite(y)) return held();
    const T e = r - y;
    const T d_in = c_.derivative_on_measurement ? -y : e;
    const T d_prev = primed_ ? d_prev_ : d_in;
    const T p = c_.kp * e;
    const T i = Integrate ? i_ + c_.ki * e : i_;
    const T d = c_.ad * d_ + c_.bd * (d_in - d_prev);
    const T v = p + i + d;
    if (!std::isfinite(v) || !std::isfinite(i) || !std::isfinite(d)) {
      d_prev_ = d_in;  // the next derivative is taken against this sample, not a stale one
      d_ = T(0);
      primed_ = true;
      return held();
    }
    const T u = detail::clamp(v, c_.u_min, c_.u_max);
    i_ = Integrate ? detail::clamp(i + c_.kb * (u - v), c_.i_min, c_.i_max) : i;
    d_ = d;
    d_prev_ = d_in;
    primed_ = true;
    v_ = v;
    u_ = u;
    return {output_signal::from_value(u), output_signal::from_value(v)};
  }


  [[nodiscard]] constexpr output held() const noexcept {
    return {output_signal::from_value(u_), output_signal::from_value(v_)};
  }

  Coefficients c_{T(0), T(0), T(0), T(0), T(1), T(-1), T(1), T(0), T(0), false};
  T i_{0}, d_{0}, d_prev_{0}, v_{0}, u_{0};
  bool primed_{false};
};

/// The run-time PID of (4.46) for ideal parameters (4.43), e.g. from imc_pid().
template <std::floating_point T, class InputUnit = units::si::dimensionless, class OutputUnit = InputUnit>
[[nodiscard]] Expected<Pid<T, InputUnit, OutputUnit>> design_pid(const PidParameters& p, const PidOptions& o) {
  const double Ts = o.sample_time.value();
  for (auto [v, name] : {std::pair{p.Kp, "Kp"}, {p.Td, "Td"}, {Ts, "the sample time"}, {o.mu, "mu"},
                         {o.output_min, "output_min"}, {o.output_max, "output_max"},
                         {o.back_calculation_gain, "the back-calculation gain"}})
    if (!std::isfinite(v)) return make_error(Errc::not_finite, std::string("design_pid: ") + name + " is not finite");
  if (std::isnan(p.Ti)) return make_error(Errc::not_finite, "design_pid: Ti is NaN");
  if (!(Ts > 0.0)) return make_error(Errc::invalid_argument, "design_pid: the sample time must be positive");
  if (!(p.Ti > 0.0)) return make_error(Errc::invalid_argument, "design_pid: Ti must be positive (+infinity for no integral)");
  if (p.Td < 0.0) return make_error(Errc::invalid_argument, "design_pid: Td must not be negative");
  if (o.mu < 0.0) return make_error(Errc::invalid_argument, "design_pid: mu must not be negative");
  if (!(o.output_min < o.output_max)) return make_error(Errc::invalid_argument, "design_pid: output_min must be below output_max");
  if (!(o.back_calculation_gain > 0.0 && o.back_calculation_gain <= 1.0))
    return make_error(Errc::invalid_argument, "design_pid: the back-calculation gain must lie in (0, 1]");

  const double ki = std::isinf(p.Ti) ? 0.0 : p.Kp * Ts / p.Ti;
  const double den = o.mu * p.Td + Ts;
  const bool integrating = ki != 0.0;  // without integral action the integrator is held at zero
  typename Pid<T, InputUnit, OutputUnit>::Coefficients c{
      static_cast<T>(p.Kp),           static_cast<T>(ki),
      static_cast<T>(o.mu * p.Td / den), static_cast<T>(p.Kp * p.Td / den),
      static_cast<T>(o.back_calculation_gain), static_cast<T>(o.output_min),
      static_cast<T>(o.output_max),   static_cast<T>(integrating ? o.output_min : 0.0),
      static_cast<T>(integrating ? o.output_max : 0.0), o.derivative_on_measurement};
  for (T x : {c.kp, c.ki, c.ad, c.bd, c.u_min, c.u_max})
    if (!std::isfinite(x))
      return make_error(Errc::not_finite, "design_pid: a coefficient overflows the scalar type (gains or limits too large)");
  return Pid<T, InputUnit, OutputUnit>(c);
}

static_assert(assert_block<Pid<float>>());
static_assert(assert_block<Pid<double, units::si::angular_velocity>>());

}  // namespace spool

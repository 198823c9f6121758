// The outer loop of the cascade (Fig. 4.1): the turbo-speed reference from a boost-pressure
// request.
//
//   omega_ff   = f1(p_ref, m_ref, p_01, T_01)              (4.13), (4.14) or (4.16)
//   omega_comp = F_boost(p_ref - p_ic)                      (4.26) or (4.24)
//   omega_ref  = clamp(omega_ff + omega_comp, 0, omega_max) the turbo-overspeed ceiling
//
// f1 is any of the set-point methods (setpoint/), F_boost the conditional integrator
// (ConditionalIntegrator<T, pressure, angular_velocity>) or the IMC controller
// (Pid<T, pressure, angular_velocity> designed from imc_boost_controller()); both are type
// parameters. The conditional integrator is given the wastegate position the speed loop
// commanded last (u_wg of (4.26)). When a limit (0 or the ceiling) cuts the sum, a PID-type
// F_boost is told the correction that was applied (its anti-windup), so that it does not wind
// up against a limit it cannot pass; the conditional integrator has its own condition. (F_boost
// may be either in WithRisePhase, rise_phase.hpp, which withholds that in its phase.)
//
// With `feedforward_only` (a boost-pressure sensor that is not trusted) F_boost is held reset
// and omega_comp is zero: the set point's feed-forward with the speed loop.
//
// F_boost integrates only while the inner loop has settled. While the measured turbo speed is
// further than `inner_band` from the reference it is being given, the boost error is the speed
// loop's transient and not the static error F_boost is there to remove (section 4.3.2), so
// F_boost's integrator stands still (step_held() of ConditionalIntegrator and Pid; a PID's P
// and D act on; another F_boost holds its output). An infinite band (the default) never holds:
// (4.26) and (4.24) as published.
//
// Ports:   input  { request (SetpointInput), boost_pressure p_ic, wastegate_position u_wg,
//                   turbo_speed N_t }
//          output { turbo_speed_reference in [0, ceiling], feedforward, correction, at_ceiling }
//          reference port: request.boost_pressure_request; command port: turbo_speed_reference
// Run time: a non-finite input is handled by f1 and F_boost (each holds its last output); the
// sum is clamped, so the reference is always finite and within [0, ceiling].
#pragma once

#include <cmath>
#include <limits>
#include <type_traits>

#include "spool/block.hpp"
#include "spool/compose/ports.hpp"
#include "spool/detail/limits.hpp"
#include "spool/setpoint/setpoint_ports.hpp"
#include "spool/units.hpp"

namespace spool {

namespace detail {
template <class F>
concept turbo_speed_setpoint = Block<F> && std::is_same_v<typename F::input, SetpointInput<typename F::scalar>> &&
                               std::is_same_v<typename F::output, SetpointOutput<typename F::scalar>>;
template <class C>
concept boost_correction = Block<C> && names_command_port<C> && requires(typename C::input& in) {
  { in.reference } -> std::convertible_to<units::Pressure<typename C::scalar>>;
  { in.measurement } -> std::convertible_to<units::Pressure<typename C::scalar>>;
};
template <class C> concept takes_wastegate_position = requires(typename C::input& in) { in.wastegate_position; };
template <class C> concept can_hold = requires(C& c, const typename C::input& in) { c.step_held(in); };
template <class C> concept tracks_applied_output = requires(C& c, command_type<C> u) { c.track(u); };

template <class F, class C>
consteval bool check_boost_loop() {
  static_assert(turbo_speed_setpoint<F>,
                "spool::BoostLoop: f1 must be a set-point block with SetpointInput and SetpointOutput ports "
                "(PhysicalSetpoint, MapSetpoint or ZeroSlopeSetpoint).");
  static_assert(boost_correction<C>,
                "spool::BoostLoop: F_boost must be a block whose input has a boost-pressure `reference` and `measurement` "
                "and which names its command port (ConditionalIntegrator or Pid on pressure).");
  if constexpr (turbo_speed_setpoint<F> && boost_correction<C>) {
    static_assert(std::is_same_v<typename F::scalar, typename C::scalar>,
                  "spool::BoostLoop: f1 and F_boost use different scalar types: compose blocks of one scalar type.");
    static_assert(std::is_same_v<command_type<C>, units::AngularVelocity<typename C::scalar>>,
                  "spool::BoostLoop: F_boost's output must be a turbo speed (units::AngularVelocity): "
                  "it is added to the set point's turbo speed.");
  }
  return true;
}
}  // namespace detail

template <class Setpoint, class Correction>
  requires(detail::check_boost_loop<Setpoint, Correction>())
class BoostLoop {
 public:
  using scalar = typename Setpoint::scalar;
  using setpoint_type = Setpoint;
  using correction_type = Correction;
  struct input {
    SetpointInput<scalar> request;
    units::Pressure<scalar> boost_pressure;     ///< p_ic, measured
    units::Ratio<scalar> wastegate_position;    ///< u_wg last commanded by the speed loop, 0 closed
    units::AngularVelocity<scalar> turbo_speed; ///< N_t, measured
    bool feedforward_only = false;              ///< F_boost held reset: omega_comp = 0
  };
  struct output {
    units::AngularVelocity<scalar> turbo_speed_reference;  ///< omega_ref, within [0, ceiling]
    units::AngularVelocity<scalar> feedforward;            ///< omega_ff from f1
    units::AngularVelocity<scalar> correction;             ///< omega_comp from F_boost, as applied
    bool at_ceiling;                                       ///< the overspeed ceiling cut the sum
  };

  BoostLoop() noexcept = default;
  BoostLoop(const Setpoint& f1, const Correction& f_boost, units::AngularVelocity<double> ceiling,
            units::AngularVelocity<double> inner_band = units::AngularVelocity<double>::from_value(INFINITY)) noexcept
      : f1_(f1), f_boost_(f_boost) {
    const double w = ceiling.value(), b = inner_band.value();
    ceiling_ = std::isfinite(w) && w > 0 ? static_cast<scalar>(w) : scalar(0);
    band_ = b > 0 && b < static_cast<double>(std::numeric_limits<scalar>::max()) ? static_cast<scalar>(b)
                                                                              : std::numeric_limits<scalar>::infinity();
  }

  [[nodiscard]] output step(const input& in) noexcept {
    const scalar ff = f1_.step(in.request).turbo_speed.value();
    // the inner loop in transient: the speed far from the reference with the correction as it stands
    const bool transient = std::abs(detail::clamp(ff + comp_, scalar(0), ceiling_) - in.turbo_speed.value()) > band_;
    typename Correction::input ci{};
    ci.reference = in.request.boost_pressure_request;
    ci.measurement = in.boost_pressure;
    if constexpr (detail::takes_wastegate_position<Correction>) ci.wastegate_position = in.wastegate_position;
    if (in.feedforward_only) {
      reset_correction();
    } else {
      if constexpr (detail::can_hold<Correction>)
        comp_ = Correction::command_of(transient ? f_boost_.step_held(ci) : f_boost_.step(ci)).value();
      else if (!transient)
        comp_ = Correction::command_of(f_boost_.step(ci)).value();
    }
    const scalar comp = comp_;
    const scalar sum = ff + comp;
    const scalar ref =
        std::isfinite(sum) ? detail::clamp(sum, scalar(0), ceiling_) : detail::clamp(ff, scalar(0), ceiling_);
    const scalar applied = ref - ff;
    if constexpr (detail::tracks_applied_output<Correction>)
      if (applied != comp && !in.feedforward_only) f_boost_.track(command_type<Correction>::from_value(applied));
    if (std::isfinite(applied)) comp_ = applied;
    return {units::AngularVelocity<scalar>::from_value(ref), units::AngularVelocity<scalar>::from_value(ff),
            units::AngularVelocity<scalar>::from_value(applied), sum > ceiling_};
  }

  void reset() noexcept {
    f1_.reset();
    reset_correction();
  }
  /// Restarts F_boost from zero correction (the set point is memoryless but for its hold).
  void reset_correction() noexcept {
    f_boost_.reset();
    comp_ = scalar(0);
  }

  static constexpr auto& reference_of(input& in) noexcept { return in.request.boost_pressure_request; }
  static constexpr const auto& command_of(const output& out) noexcept { return out.turbo_speed_reference; }

  [[nodiscard]] const Setpoint& setpoint() const noexcept { return f1_; }
  [[nodiscard]] const Correction& correction() const noexcept { return f_boost_; }
  [[nodiscard]] scalar ceiling() const noexcept { return ceiling_; }
  /// The speed error beyond which F_boost stands still (+infinity: never).
  [[nodiscard]] scalar inner_band() const noexcept { return band_; }

 private:
  Setpoint f1_{};
  Correction f_boost_{};
  scalar ceiling_{0};
  scalar band_{std::numeric_limits<scalar>::infinity()};
  scalar comp_{0};  ///< the correction last applied
};

}  // namespace spool

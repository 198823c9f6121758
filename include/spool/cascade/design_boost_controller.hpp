// The whole boost controller designed in one call from identified plant models and a few
// tuning choices, by the IMC rules of the thesis. Design time.
//
//   F_speed:  the IMC PID (4.42) for the compensated speed path e^(-s L) / (T_t s + 1) (gain 1:
//             f_turb^-1 cancels the static nonlinearity, Fig. 4.11), closed-loop time constant
//             Tc_speed, sampled at the slow period N Ts. The identified model runs from the
//             valve's position; between the speed loop and the valve are the servo and the
//             sampling, so the delay the PID is designed for is
//                 L = L_t + T_servo + N Ts / 2
//             T_servo the servo's lag (its motor delay and the sum of the time constants of its
//             LQ loop's poles: the mean delay of a chain of lags), N Ts / 2 the hold's.
//   F_boost:  the IMC controller (4.24)-(4.25) for S_speed(s) = 1 / (Tc_speed s + 1) and the
//             boost path G_boost(s) = K_p / (T_p s + 1) (5.1), with Tc_boost, when F_boost is a
//             Pid; or the conditional integrator (4.26) with
//                 K_I = 1 / (K_p Tc_boost)
//             when it is a ConditionalIntegrator: the pure integrator that gives the static
//             loop K_p K_I / s the closed-loop time constant Tc_boost, the choice for an outer
//             loop that is to remove the static error only, slower than the inner loops.
//   rise:     for F_boost = WithRisePhase<Pid or ConditionalIntegrator> (rise_phase.hpp), the
//             rise phase around the F_boost above: K_p from the boost model, T_h and the
//             threshold the tuning's rise_horizon and rise_threshold, the samples at the slow
//             period N Ts.
//   servo:    design_wastegate_servo() (4.47)-(4.56) from the actuator's motor model (3.38).
//   f1, f_turb: taken as given, from their fitting tools (setpoint/, compensator/).
//
// Every derived gain is kept in BoostControllerDesign beside the controller.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <type_traits>

#include "spool/cascade/boost_controller.hpp"
#include "spool/cascade/rise_phase.hpp"
#include "spool/control/conditional_integrator.hpp"
#include "spool/control/imc.hpp"
#include "spool/control/pid.hpp"
#include "spool/expected.hpp"
#include "spool/ident/process_models.hpp"
#include "spool/units.hpp"

namespace spool {

/// The identified models the controller is designed from (ident/process_models.hpp).
struct BoostPlantModels {
  FirstOrderPlusDelay speed;  ///< (5.2): wastegate position -> turbo speed; T = T_t and L are used (the compensator makes K one)
  FirstOrderPlusDelay boost;  ///< (5.1): turbo speed -> boost pressure; K = K_p in Pa per rad/s and T = T_p are used
  ActuatorMotor actuator;     ///< (3.38): the electric wastegate's motor, for the servo
};

struct BoostTuning {
  units::Time<double> fast_period = units::ms(1.0);            ///< the servo's task; the loops run every N of them
  units::Time<double> speed_time_constant = units::ms(100.0);  ///< Tc of (4.42)
  units::Time<double> boost_time_constant = units::ms(600.0);  ///< Tc of (4.25), or of K_I for the conditional integrator
  units::AngularVelocity<double> speed_ceiling;                ///< the turbo-overspeed ceiling on omega_ref
  double derivative_filter = 0.1;                              ///< mu of (4.45)
  /// kb of the speed PID's anti-windup (pid.hpp). In the feedback structure it is the
  /// back-calculation through f_turb; small, so that while f_turb^-1 holds the wastegate shut the
  /// integrator keeps its value and the wastegate stays shut until the speed is close to its
  /// reference (with kb = 1 it reopens as soon as the proportional part falls). In the
  /// reference_feedforward structure only the PID's own limits use it.
  double speed_back_calculation = 0.05;
  bool speed_derivative = true;                                ///< the D of (4.42); false: the PI with the same Kp and Ti
  bool derivative_on_measurement = true;                       ///< no derivative kick on set-point jumps
  double correction_limit = 0.25;                              ///< |omega_comp| at most this fraction of the ceiling
  std::uint32_t hold_samples = 5;                              ///< of (4.26)
  /// F_boost stands still while |omega_ref - N_t| exceeds this (boost_loop.hpp); infinite: never
  units::AngularVelocity<double> inner_band = units::AngularVelocity<double>::from_value(200.0);
  double position_tolerance = 0.005;                           ///< of (4.26)
  /// T_h of F_boost's rise phase (rise_phase.hpp), with K_p from the boost model; used by a
  /// WithRisePhase F_boost only (55 ms: docs/cascade/boost_controller.md, "The rise phase")
  units::Time<double> rise_horizon = units::ms(55.0);
  units::Pressure<double> rise_threshold = units::kPa(10.0);   ///< a rising request this far above p_ic starts it
  WastegateServoOptions servo{};                               ///< its sample_time is set to fast_period
};

/// The tuning for an F_boost with the rise phase: Tc of (4.25) 450 ms, the rest BoostTuning's.
/// After the phase F_boost has only the set point's error left to remove, and a faster one
/// removes the overshoot just above the 2 % band that 600 ms left for over a second
/// (docs/cascade/boost_controller.md, "The rise phase").
[[nodiscard]] inline BoostTuning rise_phase_tuning() {
  BoostTuning t;
  t.boost_time_constant = units::ms(450.0);
  return t;
}

/// The controller and every gain derived for it.
template <class Controller>
struct BoostControllerDesign {
  Controller controller;
  PidParameters speed;                      ///< F_speed, (4.42)
  double servo_lag = 0;                     ///< T_servo, s
  double speed_delay = 0;                   ///< L the speed PID is designed for, s
  std::optional<PidParameters> boost_imc;   ///< F_boost of (4.24) when it is a Pid
  double boost_integral_gain = 0;           ///< K_I of (4.26), rad/s per Pa per s (Kp / Ti of the IMC PID otherwise)
  RisePhaseParameters rise{};               ///< a WithRisePhase F_boost's parameters (otherwise its horizon 0: none)
  WastegateServoDesign servo;
};

namespace detail {
template <class C> struct is_conditional_integrator : std::false_type {};
template <class T> struct is_conditional_integrator<ConditionalIntegrator<T, units::si::pressure, units::si::angular_velocity>> : std::true_type {};
template <class C> struct is_boost_pid : std::false_type {};
template <class T> struct is_boost_pid<Pid<T, units::si::pressure, units::si::angular_velocity>> : std::true_type {};
template <class C> struct is_rise_phase : std::false_type {};
template <class C> struct is_rise_phase<WithRisePhase<C>> : std::true_type {};
template <class C> struct without_rise_phase { using type = C; };
template <class C> struct without_rise_phase<WithRisePhase<C>> { using type = C; };
}  // namespace detail

/// Designs `Controller` (a BoostController) around the given set point f1 and compensator.
template <class Controller>
[[nodiscard]] Expected<BoostControllerDesign<Controller>> design_boost_controller(
    const typename Controller::boost_loop_type::setpoint_type& f1, const typename Controller::speed_loop_type::compensator_type& compensator,
    const BoostPlantModels& m, const BoostTuning& t) {
  using T = typename Controller::scalar;
  using Correction = typename Controller::boost_loop_type::correction_type;
  using FBoost = typename detail::without_rise_phase<Correction>::type;
  static_assert(detail::is_conditional_integrator<FBoost>::value || detail::is_boost_pid<FBoost>::value,
                "design_boost_controller designs F_boost as ConditionalIntegrator<T> or Pid<T, pressure, angular_velocity>, "
                "or either in WithRisePhase.");
  const std::string fn = "design_boost_controller: ";
  const double ts = t.fast_period.value(), slow = ts * Controller::slow_divider, ceiling = t.speed_ceiling.value();
  const double Kp_boost = m.boost.K, Tp = m.boost.T, Tt = m.speed.T, Lt = m.speed.L;
  for (auto [v, name] : {std::pair{ts, "the fast period"}, {ceiling, "the speed ceiling"}, {Kp_boost, "the boost gain K_p"},
                         {Tp, "the boost time constant T_p"}, {Tt, "the speed time constant T_t"}, {Lt, "the speed delay"},
                         {t.correction_limit, "the correction limit"}})
    if (!std::isfinite(v)) return make_error(Errc::not_finite, fn + name + " is not finite");
  if (!(ts > 0)) return make_error(Errc::invalid_argument, fn + "the fast period must be positive");
  if (!(ceiling > 0)) return make_error(Errc::invalid_argument, fn + "the speed ceiling must be positive");
  if (!(Kp_boost > 0)) return make_error(Errc::invalid_argument, fn + "the boost gain K_p (Pa per rad/s) must be positive");
  if (!(t.correction_limit > 0 && t.correction_limit <= 1))
    return make_error(Errc::invalid_argument, fn + "the correction limit must lie in (0, 1] of the ceiling");
  if constexpr (detail::is_rise_phase<Correction>::value) {
    const double horizon = t.rise_horizon.value(), threshold = t.rise_threshold.value();
    if (!std::isfinite(horizon) || !(horizon > 0))
      return make_error(Errc::invalid_argument, fn + "the rise horizon must be a positive time");
    if (!std::isfinite(threshold) || !(threshold > 0))
      return make_error(Errc::invalid_argument, fn + "the rise threshold must be a positive pressure");
  }

  BoostControllerDesign<Controller> d{};
  WastegateServoOptions so = t.servo;
  so.sample_time = t.fast_period;
  auto servo = design_wastegate_servo<T>(m.actuator, so, &d.servo);
  if (!servo) return make_error(servo.error().code, fn + servo.error().message);
  d.servo_lag = m.actuator.delay.value();
  for (Eigen::Index i = 0; i < d.servo.lq.closed_loop_poles.size(); ++i) d.servo_lag += 1.0 / std::abs(d.servo.lq.closed_loop_poles(i).real());
  d.speed_delay = Lt + d.servo_lag + 0.5 * slow;

  auto speed = imc_pid(units::seconds(Tt), units::seconds(d.speed_delay), t.speed_time_constant, 1.0);
  if (!speed) return make_error(speed.error().code, fn + "F_speed: " + speed.error().message);
  d.speed = *speed;
  if (!t.speed_derivative) d.speed.Td = 0.0;
  auto speed_loop = design_speed_controller<Controller::speed_loop_type::structure>(
      d.speed, PidOptions{units::seconds(slow), t.derivative_filter, 0.0, ceiling, t.derivative_on_measurement, t.speed_back_calculation},
      compensator);
  if (!speed_loop) return make_error(speed_loop.error().code, fn + speed_loop.error().message);

  const double limit = t.correction_limit * ceiling;
  FBoost f_boost{};
  if constexpr (detail::is_boost_pid<FBoost>::value) {
    auto p = imc_boost_controller(Kp_boost, units::seconds(Tp), t.speed_time_constant, t.boost_time_constant);
    if (!p) return make_error(p.error().code, fn + "F_boost: " + p.error().message);
    d.boost_imc = *p;
    d.boost_integral_gain = p->Kp / p->Ti;
    auto pid = design_pid<T, units::si::pressure, units::si::angular_velocity>(
        *p, PidOptions{units::seconds(slow), t.derivative_filter, -limit, limit, t.derivative_on_measurement, 1.0});
    if (!pid) return make_error(pid.error().code, fn + "F_boost: " + pid.error().message);
    f_boost = *pid;
  } else {
    const double Tc = t.boost_time_constant.value();
    if (!std::isfinite(Tc) || !(Tc > 0)) return make_error(Errc::invalid_argument, fn + "the boost-loop time constant must be positive");
    d.boost_integral_gain = 1.0 / (Kp_boost * Tc);
    auto ci = design_conditional_integrator<T>(ConditionalIntegratorOptions{
        units::seconds(slow), d.boost_integral_gain, t.hold_samples, t.position_tolerance, -limit, limit});
    if (!ci) return make_error(ci.error().code, fn + "F_boost: " + ci.error().message);
    f_boost = *ci;
  }

  Correction correction{};
  if constexpr (detail::is_rise_phase<Correction>::value) {
    d.rise = RisePhaseParameters{Kp_boost, t.rise_horizon, t.rise_threshold, units::seconds(slow)};
    correction = Correction(f_boost, d.rise);
  } else {
    correction = f_boost;
  }
  d.controller = Controller(typename Controller::boost_loop_type(f1, correction, t.speed_ceiling, t.inner_band), *speed_loop, *servo);
  return d;
}

}  // namespace spool

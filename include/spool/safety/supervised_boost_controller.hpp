// The boost controller of the thesis (cascade/boost_controller.hpp) with what keeps the engine
// safe whatever its sensors say: the monitors of sensor_monitors.hpp and actuator_monitor.hpp,
// the protections of protections.hpp, and the fallbacks they select. Every fast step:
//
//   1. the monitors and protections see the signals; their bits form the status word
//      (fault_status.hpp);
//   2. a sensor with a fault is out of use until it has been healthy for `recovery_samples`;
//      a reading that fails a monitor's check is replaced by the last good one for the loops
//      at once, before the fault is debounced (a substitute value);
//   3. the supervisor decides who drives the wastegate, first match:
//        safe state (wastegate open)  the servo in its fault state (its start-up search's own
//                                     faults, or tripped by the actuator monitor: latched until
//                                     reset()), overspeed, overboost, or both sensors out of use;
//        boost-pressure feedback      the turbo speed out of use: the boost loop without the
//                                     speed loop, u_wg = f_turb^-1(f1(p_ref) + PI(p_ref - p_ic)),
//                                     the PI in turbo speed (the compensator makes the path from
//                                     it to the boost about K_p / ((T_t s + 1)(T_p s + 1)) at any
//                                     opening: the IMC rule (4.24)-(4.25) for it, without its D);
//                                     the servo follows u_wg; it starts from the position the
//                                     cascade commanded last (bumpless), and the cascade's speed
//                                     loop is held at the fallback's position, so that it takes
//                                     over bumplessly when the sensor is back;
//        feed-forward and speed loop  the boost pressure out of use: omega_ref = f1 alone, the
//                                     correction dropped (it may have been built on the faulty
//                                     reading while the fault was being detected) and F_boost
//                                     not stepped;
//        the cascade                  otherwise;
//   4. the request the loops see is the driver's, limited to the surge margin (SurgeLimiter)
//      and to the overboost protection's release level (a request the latch would not let
//      go at is not served: it is the torque structure's error, not the engine's need); the
//      air-flow request f1 reads, the flow at the requested boost, is cut in proportion.
//
// The overspeed protection uses the turbo speed only while it is in use, the overboost
// protection the boost pressure only while it is in use; a protection that has tripped stays
// while its sensor is out of use. A boost reading beyond the top of the sensor's range counts
// as an overboost. In the boost-feedback fallback, which has no turbo speed, the speed asked of
// f_turb^-1 is kept under the cascade's ceiling. With both sensors out of use the wastegate is
// open anyway.
//
// Ports: the controller's input (EcuSignals or the project's own bundle); the output is the
// controller's with the status word and the supervisor's figures. Run time: noexcept, no heap,
// trivially copyable when the controller is; any input gives a duty within the servo's PWM
// limits and a position request in [0, 1].
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>

#include "spool/block.hpp"
#include "spool/cascade/design_boost_controller.hpp"
#include "spool/compensator/compensator.hpp"
#include "spool/control/imc.hpp"
#include "spool/control/pid.hpp"
#include "spool/detail/limits.hpp"
#include "spool/detect/cusum.hpp"
#include "spool/expected.hpp"
#include "spool/ident/process_models.hpp"
#include "spool/maps/map_data.hpp"
#include "spool/safety/actuator_monitor.hpp"
#include "spool/safety/debounce.hpp"
#include "spool/safety/fault_status.hpp"
#include "spool/safety/protections.hpp"
#include "spool/safety/sensor_monitors.hpp"
#include "spool/servo/wastegate_servo.hpp"

namespace spool {

template <class Controller, std::size_t NSurge = 16>
class SupervisedBoostController {
 public:
  using controller_type = Controller;
  using scalar = typename Controller::scalar;
  using T = scalar;
  using setpoint_type = typename Controller::boost_loop_type::setpoint_type;
  using fallback_type = Pid<T, units::si::pressure, units::si::angular_velocity>;
  using input = typename Controller::input;
  static constexpr std::uint32_t slow_divider = Controller::slow_divider;
  static constexpr std::size_t surge_breakpoints = NSurge;

  struct output : Controller::output {
    std::uint32_t status;                           ///< FaultStatus bits
    units::Pressure<T> limited_boost_request;       ///< what the loops were given
    T plausibility_residual;                        ///< e of the plausibility monitor, NaN where not evaluated
    T actuator_heat;                                ///< E of the actuator monitor, A^2 s
  };

  struct Coefficients {
    TurboSpeedMonitor<T> turbo_speed;
    BoostPressureMonitor<T> boost_pressure;
    PlausibilityMonitor<setpoint_type> plausibility;
    ActuatorMonitor<T> actuator;
    OverspeedProtection<T> overspeed;
    OverboostProtection<T> overboost;
    SurgeLimiter<T, NSurge> surge;
    setpoint_type fallback_setpoint;  ///< f1, the feed-forward of the boost-feedback fallback
    fallback_type fallback;           ///< a PI on p_ic giving a turbo-speed trim, through f_turb^-1
    std::uint32_t recovery_samples;
  };

  SupervisedBoostController() noexcept = default;
  SupervisedBoostController(const Controller& controller, const Coefficients& c) noexcept : controller_(controller), c_(c) { reset(); }

  [[nodiscard]] output step(const input& s) noexcept {
    constexpr T no_reading = std::numeric_limits<T>::quiet_NaN();
    const ServoMode mode = controller_.servo().mode();
    const auto boost = c_.boost_pressure.step({s.boost_pressure});
    // a reading that fails a check is not given to the loops (nor to the other sensor's checks)
    // while its fault is debounced: the last good one is
    input limited = s;
    if (boost.suspect) limited.boost_pressure = units::Pressure<T>::from_value(good_boost_);
    else good_boost_ = s.boost_pressure.value();
    const auto speed = c_.turbo_speed.step({s.turbo_speed, limited.boost_pressure});
    if (speed.suspect) limited.turbo_speed = units::AngularVelocity<T>::from_value(good_speed_);
    else good_speed_ = s.turbo_speed.value();
    std::uint32_t f = speed.faults | boost.faults;
    // the pair is only compared while each reading passes its own checks; otherwise the
    // plausibility statistics decay
    const bool pair = !speed.suspect && !boost.suspect && !(f & (FaultStatus::turbo_speed_faults | FaultStatus::boost_pressure_faults));
    const auto plausible = c_.plausibility.step({units::AngularVelocity<T>::from_value(pair ? s.turbo_speed.value() : no_reading),
                                                 s.boost_pressure, s.air_flow, s.ambient_pressure, s.ambient_temperature});
    if (pair) f |= plausible.faults;
    // a boost reading beyond the top of the sensor's range may be a real overboost: not a
    // sensor to do without, but the safe state
    if ((f & FaultStatus::boost_pressure_range) && boost.above) f |= FaultStatus::overboost;
    T heat = T(0);
    if (mode == ServoMode::running) {
      const auto a = c_.actuator.step({s.wastegate_raw_position, controller_.servo().raw_closed(), controller_.servo().raw_open(),
                                       units::Ratio<T>::from_value(last_position_), last_duty_});
      actuator_ |= a.faults;
      heat = a.heat;
      if (actuator_) controller_.servo().trip();
    } else if (mode == ServoMode::fault && !actuator_) {
      f |= FaultStatus::wastegate_servo_fault;
    }
    f |= actuator_;

    const bool speed_used = detail::debounce(speed_healthy_, !(f & FaultStatus::turbo_speed_faults), c_.recovery_samples);
    const bool boost_used = detail::debounce(boost_healthy_, !(f & FaultStatus::boost_pressure_faults), c_.recovery_samples);
    // a sensor out of use neither trips nor releases its protection: a latched one stays
    // (overspeed until the sensor is back, overboost until the request falls)
    const auto over_speed = c_.overspeed.step({units::AngularVelocity<T>::from_value(speed_used ? limited.turbo_speed.value() : no_reading)});
    const auto over_boost = c_.overboost.step({units::Pressure<T>::from_value(boost_used ? limited.boost_pressure.value() : no_reading),
                                               s.boost_pressure_request});
    if (over_speed.active) f |= FaultStatus::overspeed;
    if (over_boost.active) f |= FaultStatus::overboost;

    const auto surge = c_.surge.step({s.boost_pressure_request, s.air_flow, s.ambient_pressure, s.ambient_temperature});
    limited.boost_pressure_request = surge.boost_pressure_request;
    if (surge.limited) f |= FaultStatus::surge_limited;
    const T highest = c_.overboost.coefficients().release;
    if (limited.boost_pressure_request.value() > highest) {
      limited.boost_pressure_request = units::Pressure<T>::from_value(highest);
      f |= FaultStatus::request_limited;
    }
    limit_air_flow_request(limited, s.boost_pressure_request.value());

    typename Controller::authority a{};
    const bool safe = controller_.servo().mode() == ServoMode::fault || (f & (FaultStatus::overspeed | FaultStatus::overboost)) ||
                      (!speed_used && !boost_used);
    if (safe) {
      f |= FaultStatus::safe_state;
      a.hold_position = true;
      a.position = T(1);
      fallback_running_ = false;
    } else if (!speed_used) {
      f |= FaultStatus::fallback_boost_feedback;
      const CompensatorInput<T> op = Controller::compensator_input(limited);
      const auto& f_turb = controller_.speed_loop().compensator();
      const SetpointInput<T> request{limited.boost_pressure_request, limited.air_flow_request, s.ambient_pressure,
                                     s.ambient_temperature};
      const bool entering = !fallback_running_, slow = controller_.slow_loops_due();
      // f1 once per step it is needed: on entry and when the slow loops run
      const T ff = entering || slow ? c_.fallback_setpoint.step(request).turbo_speed.value() : T(0);
      if (entering) {  // bumpless: f1 + trim = f_turb(the position the cascade commanded last)
        c_.fallback.reset(units::AngularVelocity<T>::from_value(f_turb.speed(units::Ratio<T>::from_value(last_position_), op).value() - ff));
        fallback_position_ = last_position_;
        fallback_running_ = true;
      }
      if (slow) {
        const T trim = c_.fallback.step({limited.boost_pressure_request, limited.boost_pressure}).u.value();
        // without a turbo speed the overspeed protection is blind: the speed asked of f_turb^-1
        // is kept under the cascade's ceiling instead (the compensator's model of the speed)
        const T w = detail::clamp(ff + trim, T(0), controller_.boost_loop().ceiling());
        const auto u = f_turb.inverse(units::AngularVelocity<T>::from_value(std::isfinite(w) ? w : T(0)), op);
        fallback_position_ = u.position.value();
        // anti-windup: the PI is told the trim the limited position realises (Fig. 4.20)
        const T applied = u.speed.value() - ff;
        if (std::isfinite(applied) && applied != trim) c_.fallback.track(units::AngularVelocity<T>::from_value(applied));
      }
      a.hold_position = true;
      a.position = fallback_position_;
    } else {
      fallback_running_ = false;
      if (!boost_used) {
        f |= FaultStatus::fallback_feedforward;
        a.feedforward_only = true;
      }
    }

    output y{controller_.step(limited, a), f, limited.boost_pressure_request, plausible.residual, heat};
    last_position_ = y.wastegate_request.value();
    last_duty_ = y.duty;
    return y;
  }

  void reset() noexcept {
    controller_.reset();
    c_.turbo_speed.reset();
    c_.boost_pressure.reset();
    c_.plausibility.reset();
    c_.actuator.reset();
    c_.overspeed.reset();
    c_.overboost.reset();
    c_.surge.reset();
    c_.fallback_setpoint.reset();
    c_.fallback.reset();
    speed_healthy_ = boost_healthy_ = c_.recovery_samples;
    actuator_ = 0;
    fallback_running_ = false;
    fallback_position_ = last_position_ = T(1);
    last_duty_ = controller_.servo().coefficients().idle;
    good_speed_ = good_boost_ = std::numeric_limits<T>::quiet_NaN();  // no good reading yet: the blocks hold
  }

  static constexpr auto& reference_of(input& in) noexcept { return in.boost_pressure_request; }
  static constexpr const T& command_of(const output& out) noexcept { return out.duty; }

  [[nodiscard]] const Controller& controller() const noexcept { return controller_; }
  [[nodiscard]] const typename Controller::servo_type& servo() const noexcept { return controller_.servo(); }
  [[nodiscard]] const Coefficients& coefficients() const noexcept { return c_; }

 private:
  /// The air-flow request f1 reads (m_c,SP, the flow at the requested boost) follows a cut of a
  /// finite boost request: scaled by p_lim / p_req, the flow the cylinders take at the lower
  /// boost with a constant volumetric efficiency and charge temperature at wide-open throttle.
  /// Where the throttle holds a smaller charge the true flow stays the request and the scaled one
  /// is low; on the speed lines' choke side, where f1's speed rises with the flow, f1 then asks
  /// for less speed than the cut boost needs, not more. The achievable flow, what the engine
  /// breathes now, is left as it is: lowered, it would make f_turb^-1 close the wastegate
  /// further for the same speed. A controller whose f_turb reads the request
  /// (CompensatorAirFlow::requested) reads the cut one, the fallback's f_turb with it.
  static void limit_air_flow_request(input& limited, T requested) noexcept {
    const T cut = limited.boost_pressure_request.value();
    if (!(cut < requested) || !(cut > T(0)) || !std::isfinite(requested)) return;
    const T scaled = limited.air_flow_request.value() * (cut / requested);
    if (std::isfinite(scaled)) limited.air_flow_request = units::MassFlow<T>::from_value(scaled);
  }

  Controller controller_{};
  Coefficients c_{};
  std::uint32_t speed_healthy_ = 0, boost_healthy_ = 0;
  std::uint32_t actuator_ = 0;  ///< the actuator faults found, latched with the servo's trip
  bool fallback_running_ = false;
  T fallback_position_ = T(1), last_position_ = T(1), last_duty_ = T(0.5);
  T good_speed_ = std::numeric_limits<T>::quiet_NaN(), good_boost_ = std::numeric_limits<T>::quiet_NaN();  ///< the last readings that passed the checks
};

/// The calibration of the supervisor. Times are converted to fast steps (at least one).
struct SupervisorOptions {
  units::Time<double> fast_period = units::ms(1.0);
  units::Time<double> recovery_time = units::seconds(2.0);  ///< a sensor healthy this long is used again

  // turbo speed sensor
  units::AngularVelocity<double> dropout_speed = units::rad_per_s(300.0);
  units::Time<double> dropout_time = units::ms(20.0);  ///< the loops get the last good reading meanwhile
  units::AngularVelocity<double> stuck_band = units::rad_per_s(0.5);
  units::Time<double> stuck_time = units::ms(200.0);
  units::Pressure<double> stuck_pressure_change = units::kPa(5.0);
  units::AngularVelocity<double> burst_jump = units::rad_per_s(1500.0);  ///< per fast step
  double burst_jumps = 5;           ///< CUSUM threshold h
  double burst_drift = 0.05;        ///< CUSUM drift d

  // boost pressure sensor
  units::Pressure<double> boost_min = units::kPa(20.0), boost_max = units::kPa(330.0);
  units::Time<double> boost_range_time = units::ms(20.0);

  // the two against the compressor model, as fractions of the speed ceiling
  double implausible_offset = 0.0;  ///< e_0: the residual of a healthy pair on the engine
  double implausible_low = 0.1;     ///< tol_low: N_t this far below f1(p_ic, m_a) (from e_0) is not yet a fault
  double implausible_high = 0.1;    ///< tol_high: this far above
  units::Time<double> implausible_time = units::ms(300.0);  ///< to the alarm at twice the tolerance
  double min_pressure_ratio = 1.25;
  units::MassFlow<double> min_air_flow = units::kg_per_s(0.02);

  // actuator and position sensor
  double stop_margin = 0.15;        ///< of the learned travel
  units::Time<double> outside_time = units::ms(20.0);
  double tracking_band = 0.15;      ///< travel
  double push_duty = 0.15;          ///< from idle
  units::Time<double> no_movement_time = units::ms(400.0);
  double stall_current = 10.0;      ///< A, at full duty through the stalled motor
  double continuous_current = 5.0;  ///< A
  double heat_budget = 200.0;       ///< A^2 s above the continuous current: 2.7 s stalled at full duty

  // protections
  units::AngularVelocity<double> overspeed_limit = units::rad_per_s(0.0);  ///< the hard limit; required
  units::AngularVelocity<double> overspeed_hysteresis = units::rad_per_s(500.0);
  units::Time<double> overspeed_time = units::ms(5.0);
  units::Pressure<double> overboost_limit = units::kPa(0.0);  ///< required
  units::Pressure<double> overboost_release = units::kPa(0.0);  ///< the request at or below which the latch opens; required
  units::Time<double> overboost_time = units::ms(200.0);
  double surge_margin = 0.05;       ///< of Pi_zs - 1
  bool surge_limit = true;

  // the boost-pressure feedback that replaces the cascade without a turbo speed
  units::Time<double> fallback_time_constant = units::ms(500.0);  ///< Tc of its IMC rule
  double fallback_derivative_filter = 0.1;
};

namespace detail {
inline Expected<std::uint32_t> samples_of(units::Time<double> t, units::Time<double> ts, const char* name) {
  const double v = t.value() / ts.value();
  if (!std::isfinite(v)) return make_error(Errc::not_finite, std::string("design_supervised_boost_controller: ") + name + " is not finite");
  if (!(t.value() > 0)) return make_error(Errc::invalid_argument, std::string("design_supervised_boost_controller: ") + name + " must be positive");
  if (v > 4e9) return make_error(Errc::invalid_argument, std::string("design_supervised_boost_controller: ") + name + " is too long");
  return static_cast<std::uint32_t>(detail::max(1LL, std::llround(v)));
}
}  // namespace detail

/// The supervised controller around a designed `controller`: its monitors from `o`, the surge
/// limiter from the compressor `map`, the boost-feedback fallback from the identified models the
/// controller was designed from (design_boost_controller.hpp): K_p and T_p of the boost, T_t and
/// L of the turbo speed.
template <class Supervised>
[[nodiscard]] Expected<Supervised> design_supervised_boost_controller(const typename Supervised::controller_type& controller,
                                                                      const CompressorMap& map, const BoostPlantModels& models,
                                                                      const SupervisorOptions& o) {
  using T = typename Supervised::scalar;
  const std::string fn = "design_supervised_boost_controller: ";
  auto err = [&](Errc e, const std::string& m) -> Expected<Supervised> { return make_error(e, fn + m); };
  const auto ts = o.fast_period;
  if (!(ts.value() > 0) || !std::isfinite(ts.value())) return err(Errc::invalid_argument, "the fast period must be positive and finite");
  const std::pair<double, const char*> values[] = {
      {o.dropout_speed.value(), "dropout_speed"},       {o.stuck_band.value(), "stuck_band"},
      {o.stuck_pressure_change.value(), "stuck_pressure_change"}, {o.burst_jump.value(), "burst_jump"},
      {o.burst_jumps, "burst_jumps"},                   {o.burst_drift, "burst_drift"},
      {o.boost_min.value(), "boost_min"},               {o.boost_max.value(), "boost_max"},
      {o.implausible_low, "implausible_low"},           {o.implausible_high, "implausible_high"},
      {std::abs(o.implausible_offset), "implausible_offset"},
      {o.min_pressure_ratio, "min_pressure_ratio"},     {o.min_air_flow.value(), "min_air_flow"},
      {o.stop_margin, "stop_margin"},                   {o.tracking_band, "tracking_band"},
      {o.push_duty, "push_duty"},                       {o.stall_current, "stall_current"},
      {o.continuous_current, "continuous_current"},     {o.heat_budget, "heat_budget"},
      {o.overspeed_limit.value(), "overspeed_limit"},   {o.overspeed_hysteresis.value(), "overspeed_hysteresis"},
      {o.overboost_limit.value(), "overboost_limit"},   {o.overboost_release.value(), "overboost_release"},
      {o.surge_margin, "surge_margin"},                 {o.fallback_derivative_filter, "fallback_derivative_filter"}};
  for (const auto& [v, name] : values) {
    if (!std::isfinite(v)) return err(Errc::not_finite, std::string(name) + " is not finite");
    if (v < 0) return err(Errc::invalid_argument, std::string(name) + " must not be negative");
  }
  if (!(o.dropout_speed.value() > 0)) return err(Errc::invalid_argument, "dropout_speed must be positive");
  if (!(o.burst_jump.value() > 0) || !(o.burst_jumps > 0)) return err(Errc::invalid_argument, "burst_jump and burst_jumps must be positive");
  if (!(o.burst_drift > 0 && o.burst_drift < 1)) return err(Errc::invalid_argument, "burst_drift must lie in (0, 1): the burst must clear, and single jumps add up");
  if (!(o.boost_min.value() < o.boost_max.value())) return err(Errc::invalid_argument, "boost_min must be below boost_max");
  if (!(o.implausible_low > 0) || !(o.implausible_high > 0)) return err(Errc::invalid_argument, "the implausibility tolerances must be positive");
  if (!(o.min_pressure_ratio >= 1)) return err(Errc::invalid_argument, "min_pressure_ratio must be at least 1");
  if (!(o.tracking_band > 0) || !(o.push_duty > 0)) return err(Errc::invalid_argument, "tracking_band and push_duty must be positive");
  if (!(o.stall_current > o.continuous_current)) return err(Errc::invalid_argument, "the stall current must exceed the continuous current");
  if (!(o.heat_budget > 0)) return err(Errc::invalid_argument, "heat_budget must be positive");
  if (!(o.overspeed_limit.value() > 0)) return err(Errc::invalid_argument, "overspeed_limit (the turbo's hard speed limit) must be set, positive");
  if (!(o.overspeed_hysteresis.value() < o.overspeed_limit.value())) return err(Errc::invalid_argument, "overspeed_hysteresis must be below the limit");
  if (!(o.overboost_limit.value() > 0)) return err(Errc::invalid_argument, "overboost_limit must be set, positive");
  if (!(o.overboost_release.value() > 0 && o.overboost_release.value() < o.overboost_limit.value()))
    return err(Errc::invalid_argument, "overboost_release must be set, positive and below overboost_limit");
  if (!(o.surge_margin < 1)) return err(Errc::invalid_argument, "surge_margin must lie in [0, 1)");
  if (!(o.boost_max.value() > o.overboost_limit.value()))
    return err(Errc::invalid_argument, "boost_max must be above overboost_limit: the sensor must read the overboost it is to see");

  std::uint32_t n_dropout = 0, n_stuck = 0, n_boost = 0, n_implausible = 0, n_outside = 0, n_stall = 0, n_overspeed = 0, n_overboost = 0, n_recovery = 0;
  for (auto [t, out, name] : {std::tuple{o.dropout_time, &n_dropout, "dropout_time"}, {o.stuck_time, &n_stuck, "stuck_time"},
                              {o.boost_range_time, &n_boost, "boost_range_time"}, {o.implausible_time, &n_implausible, "implausible_time"},
                              {o.outside_time, &n_outside, "outside_time"}, {o.no_movement_time, &n_stall, "no_movement_time"},
                              {o.overspeed_time, &n_overspeed, "overspeed_time"}, {o.overboost_time, &n_overboost, "overboost_time"},
                              {o.recovery_time, &n_recovery, "recovery_time"}}) {
    auto n = detail::samples_of(t, ts, name);
    if (!n) return n.error();
    *out = *n;
  }

  using S = Supervised;
  typename S::Coefficients c{};
  auto burst = design_cusum<T>({o.burst_jumps, o.burst_drift, CusumResidual::direct, 0.0, false});
  if (!burst) return err(burst.error().code, burst.error().message);
  c.turbo_speed = TurboSpeedMonitor<T>({static_cast<T>(o.dropout_speed.value()), n_dropout, static_cast<T>(o.stuck_band.value()), n_stuck,
                                        static_cast<T>(o.stuck_pressure_change.value()), static_cast<T>(o.burst_jump.value()), *burst});
  c.boost_pressure = BoostPressureMonitor<T>({static_cast<T>(o.boost_min.value()), static_cast<T>(o.boost_max.value()), n_boost});

  // at an error of twice the tolerance the statistic grows by the tolerance per sample
  const double scale = controller.boost_loop().ceiling();
  if (!(scale > 0)) return err(Errc::invalid_argument, "the controller has no speed ceiling to scale the plausibility residual with");
  auto low = design_cusum<T>({o.implausible_low * n_implausible, o.implausible_low, CusumResidual::direct, 0.0, false});
  auto high = design_cusum<T>({o.implausible_high * n_implausible, o.implausible_high, CusumResidual::direct, 0.0, false});
  if (!low) return err(low.error().code, low.error().message);
  if (!high) return err(high.error().code, high.error().message);
  c.plausibility = PlausibilityMonitor<typename S::setpoint_type>(
      {controller.boost_loop().setpoint(), static_cast<T>(1.0 / scale), static_cast<T>(o.implausible_offset), static_cast<T>(o.min_pressure_ratio),
       static_cast<T>(o.min_air_flow.value()), *low, *high});

  const auto& servo = controller.servo().coefficients();
  const double idle = servo.idle, drive = detail::max(static_cast<double>(servo.pwm_max) - idle,
                                                      idle - static_cast<double>(servo.pwm_min));
  if (!(drive > 0)) return err(Errc::invalid_argument, "the servo's PWM range leaves no drive from idle");
  c.actuator = ActuatorMonitor<T>({static_cast<T>(o.stop_margin), n_outside, static_cast<T>(o.tracking_band), static_cast<T>(o.push_duty), n_stall,
                                   static_cast<T>(idle), static_cast<T>(1.0 / drive), static_cast<T>(o.stall_current),
                                   static_cast<T>(o.continuous_current * o.continuous_current), static_cast<T>(o.heat_budget),
                                   static_cast<T>(ts.value())});

  c.overspeed = OverspeedProtection<T>({static_cast<T>(o.overspeed_limit.value()),
                                        static_cast<T>(o.overspeed_limit.value() - o.overspeed_hysteresis.value()), n_overspeed});
  c.overboost = OverboostProtection<T>({static_cast<T>(o.overboost_limit.value()), static_cast<T>(o.overboost_release.value()), n_overboost});
  if (o.surge_limit) {
    auto surge = design_surge_limiter<T, S::surge_breakpoints>(map, o.surge_margin);
    if (!surge) return err(surge.error().code, surge.error().message);
    c.surge = *surge;
  }

  const double lag = models.speed.T + models.speed.L;  // the speed's delay taken as lag
  if (!std::isfinite(models.boost.K + models.boost.T + lag)) return err(Errc::not_finite, "the boost and speed models are not finite");
  auto imc = imc_boost_controller(models.boost.K, units::seconds(models.boost.T), units::seconds(lag), o.fallback_time_constant);
  if (!imc) return err(imc.error().code, "the boost-feedback fallback: " + imc.error().message);
  // a PI: the D of the IMC rule would amplify the one sensor left, and a derivative kick
  // that saturates the output is taken up by the back-calculation into the integrator
  imc->Td = 0.0;
  auto pid = design_pid<T, units::si::pressure, units::si::angular_velocity>(
      *imc, PidOptions{units::seconds(ts.value() * S::slow_divider), o.fallback_derivative_filter, -scale, scale, true, 1.0});
  if (!pid) return err(pid.error().code, "the boost-feedback fallback: " + pid.error().message);
  c.fallback_setpoint = controller.boost_loop().setpoint();
  c.fallback = *pid;
  c.recovery_samples = n_recovery;
  return S(controller, c);
}

}  // namespace spool

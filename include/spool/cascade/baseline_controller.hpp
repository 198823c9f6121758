// The baseline the cascade is compared with: what open-source ECUs run today for boost
// control. An open-loop wastegate table over engine speed and boost request, plus a PID on
// boost pressure whose integrator is clamped, summed into a wastegate position that the same
// electric-wastegate servo follows:
//
//   u_ff  = table(omega_e, p_ref)                    open loop, from steady-state calibration
//   u_pid = PID(p_ref - p_ic),  I clamped to [-a, a]  (4.46); negative gain: closing raises boost
//   u_wg  = clamp(u_ff + u_pid, 0, 1)                every N fast steps
//   duty  = servo(u_wg, position sensor)             every fast step
//
// The PID's output limits are the trim authority [-a, a]; its integrator is clamped to the same
// range (the "I-term limits" of those ECUs) and it has no other anti-windup: when u_ff + u_pid
// leaves [0, 1] the integrator keeps integrating inside its clamp, as theirs do. The comparison
// is fair in what it is given: the same sensors, the same servo, the same sample times, a
// table calibrated on the same engine model and a PID tuned on it (design_baseline_controller()).
//
// Ports as BoostController: the signals of ecu_signals.hpp (it reads boost_pressure_request,
// boost_pressure, engine_speed and wastegate_raw_position). Run time: noexcept, no heap; a
// non-finite input holds the PID (pid.hpp) and the table clamps its inputs (table.hpp).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "spool/block.hpp"
#include "spool/cascade/ecu_signals.hpp"
#include "spool/compose/cascade.hpp"
#include "spool/compose/every.hpp"
#include "spool/control/imc.hpp"
#include "spool/control/pid.hpp"
#include "spool/detail/limits.hpp"
#include "spool/ident/process_models.hpp"
#include "spool/maps/table.hpp"
#include "spool/servo/wastegate_servo.hpp"

namespace spool {

/// The slow part of the baseline: table plus PID, giving the wastegate position.
template <std::floating_point T, std::size_t NX, std::size_t NY>
class BaselineBoostLoop {
 public:
  using scalar = T;
  using table_type = Table2D<T, NX, NY>;  ///< x: engine speed [rad/s], y: boost request [Pa]
  using pid_type = Pid<T, units::si::pressure, units::si::dimensionless>;
  struct input {
    units::Pressure<T> boost_pressure_request;
    units::Pressure<T> boost_pressure;
    units::AngularVelocity<T> engine_speed;
  };
  struct output {
    units::Ratio<T> position;     ///< u_wg in [0, 1], 0 closed
    units::Ratio<T> feedforward;  ///< from the table
    units::Ratio<T> trim;         ///< from the PID
  };

  BaselineBoostLoop() noexcept = default;
  BaselineBoostLoop(const table_type& table, const pid_type& pid) noexcept : table_(table), pid_(pid) {}

  [[nodiscard]] output step(const input& in) noexcept {
    const T ff = table_(in.engine_speed.value(), in.boost_pressure_request.value());
    const T trim = pid_.step({in.boost_pressure_request, in.boost_pressure}).u.value();
    const T sum = ff + trim;
    const T u = std::isfinite(sum) ? detail::clamp(sum, T(0), T(1)) : T(1);
    return {units::Ratio<T>::from_value(u), units::Ratio<T>::from_value(ff), units::Ratio<T>::from_value(trim)};
  }
  void reset() noexcept { pid_.reset(); }

  static constexpr auto& reference_of(input& in) noexcept { return in.boost_pressure_request; }
  static constexpr const auto& command_of(const output& out) noexcept { return out.position; }

  [[nodiscard]] const table_type& table() const noexcept { return table_; }
  [[nodiscard]] const pid_type& pid() const noexcept { return pid_; }

 private:
  table_type table_{};
  pid_type pid_{};
};

namespace detail {
template <class S, class T>
consteval bool check_baseline_signals() {
  static_assert(has_signal<S, get_boost_pressure_request>, "The baseline's signals have no `boost_pressure_request`.");
  static_assert(signal_is<S, get_boost_pressure_request, units::Pressure<T>>(), "The signal `boost_pressure_request` must be a units::Pressure of the controller's scalar type.");
  static_assert(has_signal<S, get_boost_pressure>, "The baseline's signals have no `boost_pressure`: its PID feeds back on it.");
  static_assert(signal_is<S, get_boost_pressure, units::Pressure<T>>(), "The signal `boost_pressure` must be a units::Pressure of the controller's scalar type.");
  static_assert(has_signal<S, get_engine_speed>, "The baseline's signals have no `engine_speed`: its wastegate table is over engine speed.");
  static_assert(signal_is<S, get_engine_speed, units::AngularVelocity<T>>(), "The signal `engine_speed` must be a units::AngularVelocity of the controller's scalar type.");
  static_assert(has_signal<S, get_wastegate_raw_position>, "The baseline's signals have no `wastegate_raw_position`: the wastegate servo feeds back on it.");
  static_assert(signal_is<S, get_wastegate_raw_position, T>(), "The signal `wastegate_raw_position` must be the controller's scalar type (sensor units).");
  return true;
}
}  // namespace detail

/// The baseline with its servo: the table and PID every N fast steps, the servo every step.
template <std::floating_point T, std::size_t NX, std::size_t NY, class Servo = WastegateServo<T>, std::uint32_t N = 10,
          class Signals = EcuSignals<T>>
  requires(detail::check_baseline_signals<Signals, T>())
class BaselineController {
 public:
  using scalar = T;
  using loop_type = BaselineBoostLoop<T, NX, NY>;
  using chain_type = Cascade<Every<N, loop_type>, Servo>;
  using input = Signals;
  static constexpr std::uint32_t slow_divider = N;
  struct output {
    T duty;
    units::Ratio<T> wastegate_request;
    units::Ratio<T> feedforward;
    units::Ratio<T> trim;
    ServoMode servo_mode;
    std::uint16_t servo_status;
  };

  BaselineController() noexcept = default;
  BaselineController(const loop_type& loop, const Servo& servo) noexcept : chain_(Every<N, loop_type>(loop), servo) {}

  [[nodiscard]] output step(const input& s) noexcept {
    if (chain_.inner().mode() != ServoMode::running) chain_.outer().block().reset();
    typename chain_type::input in{};
    in.outer = {s.boost_pressure_request, s.boost_pressure, s.engine_speed};
    in.inner.raw_position = s.wastegate_raw_position;
    const auto y = chain_.step(in);
    return {y.inner.duty, y.outer.position, y.outer.feedforward, y.outer.trim, y.inner.mode, y.inner.status};
  }
  void reset() noexcept { chain_.reset(); }

  static constexpr auto& reference_of(input& in) noexcept { return in.boost_pressure_request; }
  static constexpr const T& command_of(const output& out) noexcept { return out.duty; }

  [[nodiscard]] const loop_type& loop() const noexcept { return chain_.outer().block(); }
  [[nodiscard]] const Servo& servo() const noexcept { return chain_.inner(); }

 private:
  chain_type chain_{};
};

struct BaselineTuning {
  units::Time<double> fast_period = units::ms(1.0);
  units::Time<double> closed_loop_time_constant = units::ms(300.0);  ///< Tc of the PID's IMC rule
  double trim_limit = 0.2;          ///< a: the PID's output and integrator range, travel
  double derivative_filter = 0.1;   ///< mu of (4.45)
  WastegateServoOptions servo{};    ///< its sample_time is set to fast_period
};

template <class Controller>
struct BaselineDesign {
  Controller controller;
  PidParameters pid;  ///< on boost pressure, travel per Pa
  WastegateServoDesign servo;
};

/// The baseline with its PID tuned by the IMC rule of (4.24)-(4.25) for the identified path from
/// wastegate position to boost pressure (5.3), K / ((T1 s + 1)(T2 s + 1)) (K < 0: opening lowers
/// the boost), as an engineer would tune it on the same engine.
template <class Controller>
[[nodiscard]] Expected<BaselineDesign<Controller>> design_baseline_controller(const typename Controller::loop_type::table_type& table,
                                                                            const TwoTimeConstants& path, const ActuatorMotor& actuator,
                                                                            const BaselineTuning& t) {
  using T = typename Controller::scalar;
  const std::string fn = "design_baseline_controller: ";
  if (!(t.trim_limit > 0 && t.trim_limit <= 1)) return make_error(Errc::invalid_argument, fn + "the trim limit must lie in (0, 1]");
  const double slow = t.fast_period.value() * Controller::slow_divider;
  auto p = imc_boost_controller(path.K, units::seconds(path.T1), units::seconds(path.T2), t.closed_loop_time_constant);
  if (!p) return make_error(p.error().code, fn + p.error().message);
  auto pid = design_pid<T, units::si::pressure, units::si::dimensionless>(
      *p, PidOptions{units::seconds(slow), t.derivative_filter, -t.trim_limit, t.trim_limit, true, 1.0});
  if (!pid) return make_error(pid.error().code, fn + pid.error().message);
  BaselineDesign<Controller> d{};
  d.pid = *p;
  WastegateServoOptions so = t.servo;
  so.sample_time = t.fast_period;
  auto servo = design_wastegate_servo<T>(actuator, so, &d.servo);
  if (!servo) return make_error(servo.error().code, fn + servo.error().message);
  d.controller = Controller(typename Controller::loop_type(table, *pid), *servo);
  return d;
}

}  // namespace spool

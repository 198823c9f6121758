// The boost controller of the thesis (Fig. 4.1), composed at compile time:
//
//   every N fast steps (the boost and speed loops, e.g. 10 ms):
//     omega_ref = clamp(f1(p_ref, m_ref) + F_boost(p_ref - p_ic), 0, omega_max)   boost_loop.hpp
//     u_wg      = f_turb^-1(omega_ref + F_speed(omega_ref - N_t), m_c,ach, m_f)    speed_controller.hpp
//                 (without the first omega_ref in the thesis' feedback structure)
//   every fast step (e.g. 1 ms):
//     duty      = servo(u_wg, wastegate position sensor)                           wastegate_servo.hpp
//
// It is `Cascade<Every<N, Cascade<BoostLoop<F1, FBoost>, SpeedController<Comp, S>>>, Servo>` with
// the signals routed from one bundle (ecu_signals.hpp), and two couplings the plain chain does
// not have:
//   - F_boost's conditional integrator (4.26) sees the position the speed loop commanded last;
//   - until the servo has found its end stops (and in its fault state), the speed loop is held
//     at the open wastegate and F_boost at zero correction, so that the loops start bumplessly
//     when the servo starts to follow.
//
// The speed loop's structure S is reference_feedforward by default (N_ref fed forward through
// f_turb^-1, conditional integration at the stops; speed_controller.hpp); `feedback`, with the
// air flow A `measured`, is the thesis' loop of Fig. 4.20 as published.
//
// The compensator's air flow A is by default the achievable request m_c,ach (ecu_signals.hpp):
// the request while the throttle's loop holds it, the flow the engine breathes at wide-open
// throttle. f_turb^-1 then gives the position that holds omega_ref at the air flow the engine
// is held at. The thesis' f_turb reads the air-mass meter (`measured`); while the boost rises
// at part load the throttle's loop lets the measured flow surge, and f_turb^-1 follows the
// surge. f1 reads m_c,SP, the flow at the requested boost; at wide-open throttle it is above
// the achievable one, and f_turb^-1 at it (`requested`) opens the wastegate for a flow that is
// not there yet (docs/cascade/boost_controller.md, the fourth and fifth of the choices beyond
// the thesis).
//
// Swapping a method is a change of one type:
//   BoostController<PhysicalSetpoint<float>, ConditionalIntegrator<float>, EmpiricalCompensator<float>>
//   BoostController<ZeroSlopeSetpoint<float>, Pid<float, units::si::pressure, units::si::angular_velocity>,
//                   PhysicalCompensator<float, SquareRootTurbine<float>>>
// Run time: a plain value (trivially copyable when its blocks are), noexcept step, no heap, no
// virtual call. Any input gives a duty within the servo's PWM limits and a position request in
// [0, 1] (each block holds or limits on a non-finite input).
#pragma once

#include <cmath>
#include <cstdint>

#include "spool/block.hpp"
#include "spool/cascade/boost_loop.hpp"
#include "spool/cascade/ecu_signals.hpp"
#include "spool/compose/cascade.hpp"
#include "spool/compose/every.hpp"
#include "spool/control/speed_controller.hpp"
#include "spool/detail/flatten.hpp"
#include "spool/detail/limits.hpp"
#include "spool/servo/wastegate_servo.hpp"

namespace spool {

/// Which air flow the compensator f_turb (and its inverse) is evaluated at.
enum class CompensatorAirFlow {
  achievable,  ///< the achievable request: the request the throttle holds, wide open the flow there is
  requested,   ///< the air-flow request m_c,SP, as f1: the flow at the requested boost
  measured,    ///< the air-mass meter's m_a, as in the thesis
};

template <class Setpoint, class Correction, Compensator Comp, class Servo = WastegateServo<typename Setpoint::scalar>,
          std::uint32_t N = 10, class Signals = EcuSignals<typename Setpoint::scalar>,
          SpeedLoopStructure SpeedLoop = SpeedLoopStructure::reference_feedforward,
          CompensatorAirFlow AirFlow = CompensatorAirFlow::achievable>
  requires(detail::check_ecu_signals<Signals, typename Setpoint::scalar, AirFlow == CompensatorAirFlow::achievable>())
class BoostController {
 public:
  using scalar = typename Setpoint::scalar;
  using boost_loop_type = BoostLoop<Setpoint, Correction>;
  using speed_loop_type = SpeedController<Comp, SpeedLoop>;
  using slow_loops_type = Every<N, Cascade<boost_loop_type, speed_loop_type>>;
  using chain_type = Cascade<slow_loops_type, Servo>;
  using servo_type = Servo;
  using input = Signals;
  static constexpr std::uint32_t slow_divider = N;
  static constexpr CompensatorAirFlow compensator_air_flow = AirFlow;

  struct output {
    scalar duty;                                              ///< to the wastegate motor's PWM
    units::Ratio<scalar> wastegate_request;                   ///< u_wg from f_turb^-1, 0 closed
    units::AngularVelocity<scalar> turbo_speed_reference;     ///< omega_ref
    units::AngularVelocity<scalar> turbo_speed_feedforward;   ///< omega_ff = f1(...)
    units::AngularVelocity<scalar> turbo_speed_correction;    ///< omega_comp = F_boost(...)
    units::AngularVelocity<scalar> virtual_speed;             ///< f_turb(u_wg): F_speed's output as realised
    CompensatorSaturation saturation;                         ///< where f_turb^-1 limited u_wg
    bool at_ceiling;                                          ///< the overspeed ceiling cut omega_ref
    ServoMode servo_mode;
    std::uint16_t servo_status;
  };

  BoostController() noexcept = default;
  BoostController(const boost_loop_type& boost_loop, const speed_loop_type& speed_loop, const Servo& servo) noexcept
      : chain_(slow_loops_type(cascade(boost_loop, speed_loop)), servo) {}

  /// What a supervisor may impose on a step (safety/supervised_boost_controller.hpp).
  struct authority {
    bool feedforward_only = false;     ///< omega_ref = f1 alone, F_boost reset: the boost sensor is not trusted
    bool hold_position = false;        ///< the loops are held at `position`, which the servo follows
    scalar position = scalar(1);       ///< u_wg while held, 0 closed
  };

  [[nodiscard]] output step(const input& s) noexcept { return step_with<false>(s, authority{}); }
  [[nodiscard]] output step(const input& s, const authority& a) noexcept { return step_with<true>(s, a); }

  void reset() noexcept {
    chain_.reset();
    last_position_ = scalar(1);
  }

  /// Where f_turb and f_turb^-1 are evaluated for the signals `s`: the air flow chosen by
  /// AirFlow, the fuel flow and the ambient conditions.
  [[nodiscard]] static constexpr const units::MassFlow<scalar>& compensator_air_flow_of(const input& s) noexcept {
    if constexpr (AirFlow == CompensatorAirFlow::achievable) return s.air_flow_achievable;
    else if constexpr (AirFlow == CompensatorAirFlow::requested) return s.air_flow_request;
    else return s.air_flow;
  }
  [[nodiscard]] static constexpr CompensatorInput<scalar> compensator_input(const input& s) noexcept {
    return {compensator_air_flow_of(s), s.fuel_flow, s.ambient_pressure, s.ambient_temperature};
  }

  static constexpr auto& reference_of(input& in) noexcept { return in.boost_pressure_request; }
  static constexpr const scalar& command_of(const output& out) noexcept { return out.duty; }

  /// Whether the last step ran the slow loops (the boost and speed loops).
  [[nodiscard]] bool slow_loops_ran() const noexcept { return chain_.outer().ran(); }
  /// Whether the next step runs the slow loops.
  [[nodiscard]] bool slow_loops_due() const noexcept { return chain_.outer().steps_to_next() == 0; }
  [[nodiscard]] const boost_loop_type& boost_loop() const noexcept { return chain_.outer().block().outer(); }
  [[nodiscard]] const speed_loop_type& speed_loop() const noexcept { return chain_.outer().block().inner(); }
  [[nodiscard]] const Servo& servo() const noexcept { return chain_.inner(); }
  [[nodiscard]] Servo& servo() noexcept { return chain_.inner(); }

 private:
  // step(s) is compiled without the supervisor's paths (its counts: docs/performance.md)
  template <bool Supervised>
  [[nodiscard]] SPOOL_FLATTEN output step_with(const input& s, const authority& a) noexcept {
    auto& slow = chain_.outer().block();
    // held by the servo (its search or fault: at the open wastegate) or by the supervisor (at a.position)
    const bool running = chain_.inner().mode() == ServoMode::running;
    const bool imposed = Supervised && running && a.hold_position;
    const scalar held_at =
        imposed && std::isfinite(a.position) ? detail::clamp(a.position, scalar(0), scalar(1)) : scalar(1);
    // what the supervisor holds is what is reported, in any mode of the servo (open unless running)
    const bool reported = Supervised && a.hold_position;
    if (!running || imposed) {
      slow.inner().reset(units::Ratio<scalar>::from_value(held_at), compensator_input(s));
      slow.outer().reset_correction();
      last_position_ = held_at;
    }
    // the slow loops' input is gathered only on the steps that run them
    const auto loops = chain_.outer().step_lazily([&]() noexcept {
      typename slow_loops_type::input in;
      in.outer.request = {s.boost_pressure_request, s.air_flow_request, s.ambient_pressure, s.ambient_temperature};
      in.outer.boost_pressure = s.boost_pressure;
      in.outer.feedforward_only = Supervised && a.feedforward_only;
      in.outer.wastegate_position = units::Ratio<scalar>::from_value(last_position_);
      in.outer.turbo_speed = s.turbo_speed;
      in.inner.measurement = s.turbo_speed;
      in.inner.operating_point = compensator_input(s);
      return in;
    });
    // the chain's routing, with the held position in place of the speed loop's; the servo's
    // input may be a project's own: value-initialised
    const units::Ratio<scalar> position = reported ? units::Ratio<scalar>::from_value(held_at) : loops.inner.position;
    typename Servo::input servo_in{};
    servo_in.raw_position = s.wastegate_raw_position;
    Servo::reference_of(servo_in) = position;
    const auto servo = chain_.inner().step(servo_in);
    last_position_ = position.value();
    return {servo.duty,
            position,
            loops.outer.turbo_speed_reference,
            loops.outer.feedforward,
            loops.outer.correction,
            loops.inner.virtual_speed,
            loops.inner.saturation,
            loops.outer.at_ceiling,
            servo.mode,
            servo.status};
  }

  chain_type chain_{};
  scalar last_position_{1};
};

}  // namespace spool

// Fault-injection experiments on the engine plant: the boost step of boost_step.hpp with the
// supervised controller (safety/supervised_boost_controller.hpp) in the loop, and at a chosen
// instant one fault injected between the plant and the controller (a sensor's reading) or
// between the controller and the plant (the wastegate motor's drive):
//
//   turbo_speed_dropout      N_t reads 0                          (the sensor's supply or wire)
//   turbo_speed_stuck        N_t holds the reading at the fault   (no edges, last value kept)
//   turbo_speed_noise        a third of the readings off by up to +-8000 rad/s (a loose connector)
//   turbo_speed_low          N_t reads 70 % of the truth          (missed edges: a real overspeed risk)
//   boost_open_circuit       p_ic reads 0
//   boost_low                p_ic reads 40 kPa low                (a drifted sensor: a real overboost risk)
//   position_open_circuit    the wastegate position reads 0 (below the closed stop)
//   motor_open_circuit       the motor gets no drive (the plant sees the idle duty)
//   wastegate_seized         the valve seizes where it is (a jammed shaft: the motor stalls)
//   wastegate_sticking       the valve's friction rises to 0.8 of the motor's force (a fouled
//                            shaft: it still moves, under a high duty)
//   request_above_limit      no fault: the request steps above the overboost limit (the protection)
//
// Half a second after the fault the request steps back down, a second later up again, so that
// the fallbacks are seen following requests and not only holding a steady state.
//
// The figures: when the supervisor's status first shows a fault bit (detection) and first a
// fallback or the safe state (reaction), from the injection; the largest boost pressure and
// turbo speed after it, and the largest excursion of the true boost above its request. Design
// time (simulation).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "spool/expected.hpp"
#include "spool/safety/fault_status.hpp"
#include "spool/sim/boost_step.hpp"

namespace spool::sim {

enum class InjectedFault {
  none,
  turbo_speed_dropout,
  turbo_speed_stuck,
  turbo_speed_noise,
  turbo_speed_low,
  boost_open_circuit,
  boost_low,
  position_open_circuit,
  motor_open_circuit,
  wastegate_seized,
  wastegate_sticking,
  request_above_limit,
};

[[nodiscard]] inline const char* name_of(InjectedFault f) noexcept {
  switch (f) {
    case InjectedFault::none: return "none";
    case InjectedFault::turbo_speed_dropout: return "turbo_speed_dropout";
    case InjectedFault::turbo_speed_stuck: return "turbo_speed_stuck";
    case InjectedFault::turbo_speed_noise: return "turbo_speed_noise";
    case InjectedFault::turbo_speed_low: return "turbo_speed_low";
    case InjectedFault::boost_open_circuit: return "boost_open_circuit";
    case InjectedFault::boost_low: return "boost_low";
    case InjectedFault::position_open_circuit: return "position_open_circuit";
    case InjectedFault::motor_open_circuit: return "motor_open_circuit";
    case InjectedFault::wastegate_seized: return "wastegate_seized";
    case InjectedFault::wastegate_sticking: return "wastegate_sticking";
    case InjectedFault::request_above_limit: return "request_above_limit";
  }
  return "?";
}

struct FaultExperimentOptions {
  BoostStepOptions step{};
  InjectedFault fault = InjectedFault::none;
  double fault_at = 1.5;             ///< s after the request's step
  double step_down_after = 0.5;      ///< s after the fault, the request back to boost_before...
  double step_up_after = 1.5;        ///< ...and up to boost_after again
  double request_above_limit = 0;    ///< Pa, the request of request_above_limit (after fault_at)
  unsigned seed = 7;                 ///< of the noise burst
};

struct FaultExperimentResult {
  Trace trace;                       ///< boost_step's columns, then status, turbo_speed_read, boost_read, plausibility_residual
  double fault_time = 0;             ///< s, on the trace's clock
  double step_time = 0;              ///< s, on the trace's clock: the request's first step
  double detection_time = NAN;       ///< s from the injection to the first fault or protection bit
  double reaction_time = NAN;        ///< s from the injection to the first fallback or safe-state bit
  double boost_peak = 0;             ///< Pa, true p_ic after the injection
  double turbo_speed_peak = 0;       ///< rad/s, true, after the injection
  std::uint32_t status_seen = 0;     ///< every bit the status showed after the injection
  std::uint32_t status_before = 0;   ///< every bit before it, from the end of the servo's search on: false alarms
};

namespace detail {
constexpr std::uint32_t detection_bits = FaultStatus::turbo_speed_faults | FaultStatus::boost_pressure_faults |
                                         FaultStatus::actuator_faults | FaultStatus::overspeed | FaultStatus::overboost;
constexpr std::uint32_t reaction_bits = FaultStatus::fallback_boost_feedback | FaultStatus::fallback_feedforward | FaultStatus::safe_state;
}  // namespace detail

/// Runs the experiment on a copy of `controller`, a SupervisedBoostController.
template <class Supervised>
[[nodiscard]] Expected<FaultExperimentResult> run_fault_experiment(const plant::MeanValueEngine& engine, Supervised controller,
                                                                   const FaultExperimentOptions& f) {
  using T = typename Supervised::scalar;
  const auto& o = f.step;
  const std::string fn = std::string("run_fault_experiment (") + name_of(f.fault) + "): ";
  // without a fault the run may end before the fault's instant: the plain boost step
  if (!(f.fault_at >= 0) || !(f.fault_at < o.after || (f.fault == InjectedFault::none && std::isfinite(f.fault_at))))
    return make_error(Errc::invalid_argument, fn + "the fault must come within the run after the step");
  if (f.fault == InjectedFault::request_above_limit && !(f.request_above_limit > 0))
    return make_error(Errc::invalid_argument, fn + "request_above_limit needs the request");
  auto rig = detail::make_rig(engine, o);
  if (!rig) return make_error(rig.error().code, fn + rig.error().message);
  auto& p = rig->plant;
  auto& throttle = rig->throttle;
  const double afr = engine.parameters().stoichiometric_afr;
  std::mt19937 gen(f.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);

  const long n_settle = std::lround(o.settle / 1e-3), n = n_settle + std::lround(o.after / 1e-3);
  const long n_fault = n_settle + std::lround(f.fault_at / 1e-3);
  const long n_down = std::lround(f.step_down_after / 1e-3), n_up = std::lround(f.step_up_after / 1e-3);
  if (!(n_down >= 0 && n_up > n_down)) return make_error(Errc::invalid_argument, fn + "the request must step down before it steps up");
  FaultExperimentResult res;
  res.fault_time = static_cast<double>(n_fault) * 1e-3;
  res.step_time = static_cast<double>(n_settle) * 1e-3;
  res.trace.names = detail::trace_names();
  res.trace.names.insert(res.trace.names.end(), {"status", "turbo_speed_read", "boost_read", "plausibility_residual"});
  res.trace.values.reserve(static_cast<std::size_t>(n + 1) * res.trace.names.size());
  double stuck = NAN;
  bool searched = false;  ///< the servo has run: the status from then on counts
  for (long k = 0; k < n; ++k) {
    const bool faulty = k >= n_fault;
    // after the fault the request steps down and up again: each fallback is seen at work
    const bool down = k >= n_fault + n_down && k < n_fault + n_up;
    double request = k < n_settle || down ? o.boost_before : o.boost_after;
    if (faulty && !down && f.fault == InjectedFault::request_above_limit) request = f.request_above_limit;
    plant::EngineMeasurements m = p.measurements();
    if (k + 1 == n_fault) stuck = m.turbo_speed;
    if (k == n_fault && f.fault == InjectedFault::wastegate_seized) {
      const double x = p.actuator().position();
      p.restrict_wastegate_travel(x, x);
    }
    if (k == n_fault && f.fault == InjectedFault::wastegate_sticking) {
      const auto& a = p.actuator().parameters();
      p.set_wastegate_friction(0.8 * a.gain / (2.0 * a.time_constant));
    }
    if (faulty) {
      switch (f.fault) {
        case InjectedFault::turbo_speed_dropout: m.turbo_speed = 0; break;
        case InjectedFault::turbo_speed_stuck: m.turbo_speed = stuck; break;
        case InjectedFault::turbo_speed_noise:
          if (unit(gen) < 1.0 / 3.0) m.turbo_speed += 8000.0 * (2.0 * unit(gen) - 1.0);
          break;
        case InjectedFault::turbo_speed_low: m.turbo_speed *= 0.7; break;
        case InjectedFault::boost_open_circuit: m.boost_pressure = 0; break;
        case InjectedFault::boost_low: m.boost_pressure -= 40e3; break;
        case InjectedFault::position_open_circuit: m.wastegate_position = 0; break;
        default: break;
      }
    }
    const auto y = controller.step(detail::ecu_signals<T>(m, request, o, afr));
    const double duty = faulty && f.fault == InjectedFault::motor_open_circuit ? 0.5 : static_cast<double>(y.duty);
    const plant::PlantInput u = throttle.input(p.measurements(), duty, y.servo_mode == ServoMode::searching);
    p.advance(u, 1e-3);
    detail::record(res.trace, p, request, detail::turbo_speed_reference_of(y), static_cast<double>(y.wastegate_request.value()), u);
    res.trace.values.insert(res.trace.values.end(),
                            {static_cast<double>(y.status), m.turbo_speed, m.boost_pressure, static_cast<double>(y.plausibility_residual)});
    if (k + 1 == n_settle && controller.servo().mode() != ServoMode::running)
      return make_error(Errc::not_converged, fn + "the servo is not running when the request steps (" +
                                                 (controller.servo().mode() == ServoMode::fault ? "fault" : "still searching") +
                                                 ", servo status " + std::to_string(y.servo_status) + ", supervisor status " +
                                                 std::to_string(y.status) + ")");
    const double t = static_cast<double>(k - n_fault) * 1e-3;
    if (!faulty) {
      searched = searched || controller.servo().mode() == ServoMode::running;
      if (searched) res.status_before |= y.status;
      continue;
    }
    res.status_seen |= y.status;
    if (std::isnan(res.detection_time) && (y.status & detail::detection_bits)) res.detection_time = t;
    if (std::isnan(res.reaction_time) && (y.status & detail::reaction_bits)) res.reaction_time = t;
    const double boost = p.engine_state()[plant::p_ic];
    res.boost_peak = std::max(res.boost_peak, boost);
    res.turbo_speed_peak = std::max(res.turbo_speed_peak, p.engine_state()[plant::w_tc]);
  }
  return res;
}

}  // namespace spool::sim

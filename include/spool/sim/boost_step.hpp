// The boost-step experiment of section 5.13 on the engine plant: the throttle holds a constant
// air mass per revolution (a PI on the air-mass sensor, as in the test cell), and after a
// settling phase the boost-pressure request steps. The boost controller under test runs at the
// plant's 1 ms; everything it reads comes through the plant's sensors (noise, lags, sampling),
// and the exhaust pulsations act on the wastegate.
//
//   settle:  the servo's start-up search, then the controller holding the first request
//   step:    the request jumps from boost_before to boost_after
//   figures: from the true p_ic (not its sensor), see BoostStepMetrics
//
// The physical limit is the same step, from the same boost, with the wastegate shut at the step
// instant and held shut (the servo's set point 0) until the target is reached: the 90 % time no
// controller driving this wastegate through this servo can beat. Design time (simulation).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "spool/cascade/ecu_signals.hpp"
#include "spool/control/pid.hpp"
#include "spool/expected.hpp"
#include "spool/plant/engine/steady_state.hpp"
#include "spool/plant/engine/turbocharged_engine.hpp"
#include "spool/servo/wastegate_servo.hpp"
#include "spool/sim/closed_loop.hpp"

namespace spool::sim {

struct BoostStepOptions {
  double engine_speed_rpm = 3000.0;
  double air_per_rev = 1.2e-3;   ///< kg of air per engine revolution held by the throttle; 0: wide open
  double boost_before = 130e3;   ///< Pa, p_ic request before the step
  double boost_after = 180e3;    ///< Pa, after
  double settle = 5.0;           ///< s before the step (the servo's search takes about 1.5 s of it)
  double after = 3.0;            ///< s after the step
  double lambda = 1.0;
  plant::TurbochargedEngineOptions plant{};
  /// throttle % per kg/s of air-flow error, as the validation bench's (IMC for the manifold lag)
  PidParameters throttle{110.0, 0.05, 0.0};
  units::Time<double> throttle_period = units::ms(10.0);
};

/// The figures of one step; times from the step instant, in s. NaN where it never happened.
struct BoostStepMetrics {
  double rise_time_90 = NAN;        ///< p_ic first reaches 90 % of the step
  double overshoot = 0;             ///< max(p_ic - target) / step, >= 0
  double settling_time = NAN;       ///< from then on within 2 % of the step of the target
  double steady_state_error = NAN;  ///< |mean(p_ic) - target| over the last 0.5 s, Pa
  double oscillation = 0;           ///< half the peak-to-peak p_ic over the last 1 s, as a fraction of the step
  double wastegate_travel = 0;      ///< sum |dx| of the valve after the step, travel
  double turbo_speed_peak = 0;      ///< rad/s, after the step
  double boost_peak = 0;            ///< Pa, after the step

  /// A sustained oscillation: one that stays wider than the 2 % band to the end.
  [[nodiscard]] bool oscillating() const noexcept { return oscillation > 0.02; }
};

struct BoostStepResult {
  Trace trace;  ///< t, boost, boost_request, turbo_speed, turbo_speed_reference, wastegate, wastegate_request, throttle, duty, air_per_rev
  BoostStepMetrics metrics;
  double step_time = 0;  ///< s, on the trace's clock
  /// kg of air per engine revolution at the step instant (the engine's, not its sensor's): where
  /// the throttle holds a load, what its loop holds when the request steps
  double air_per_rev_at_step = NAN;
};

/// Whether the throttle's loop held the requested air mass at the step instant, within
/// `tolerance` of it (always true wide open). The settling phase may be too short for the loop,
/// or the first request outside the boost range the air mass allows (plant::load_line): a run
/// that steps before the air mass is held measures the throttle's loop as much as the boost
/// controller.
[[nodiscard]] inline bool air_mass_held(const BoostStepResult& r, const BoostStepOptions& o,
                                        double tolerance = 0.05) noexcept {
  if (!(o.air_per_rev > 0)) return true;
  return std::abs(r.air_per_rev_at_step - o.air_per_rev) <= tolerance * o.air_per_rev;  // false for NaN
}

namespace detail {

/// The engine speed in rad/s, the air-flow request in kg/s.
inline double engine_speed_of(const BoostStepOptions& o) { return o.engine_speed_rpm * std::numbers::pi / 30.0; }
inline double air_flow_request_of(const BoostStepOptions& o) { return o.air_per_rev * engine_speed_of(o) / (2.0 * std::numbers::pi); }

/// The signals of ecu_signals.hpp from the plant's sensors.
template <class T>
EcuSignals<T> ecu_signals(const plant::EngineMeasurements& m, double boost_request, const BoostStepOptions& o,
                          double stoichiometric_afr) {
  EcuSignals<T> s;
  s.boost_pressure_request = units::Pressure<T>::from_value(static_cast<T>(boost_request));
  if (o.air_per_rev > 0) {  // the throttle's loop holds the request
    const auto request = units::MassFlow<T>::from_value(static_cast<T>(air_flow_request_of(o)));
    s.air_flow_request = s.air_flow_achievable = request;
  } else {
    // wide open, the engine breathes the flow there is; at the requested boost it will breathe
    // that flow scaled to it, as W_ac = eta_vol V_d w_e p_im / (4 pi R T_im) is at a constant
    // eta_vol and charge temperature (docs/plant/engine.md). A boost reading below ambient (a
    // sensor fault) counts as ambient, a non-finite one as the request.
    const double boost =
        std::isfinite(m.boost_pressure) ? std::max(m.boost_pressure, m.ambient_pressure) : boost_request;
    const double filling = boost > 0 && std::isfinite(boost_request) ? boost_request / boost : 1.0;
    s.air_flow_request = units::MassFlow<T>::from_value(static_cast<T>(m.air_flow * filling));
    s.air_flow_achievable = units::MassFlow<T>::from_value(static_cast<T>(m.air_flow));
  }
  s.boost_pressure = units::Pressure<T>::from_value(static_cast<T>(m.boost_pressure));
  s.turbo_speed = units::AngularVelocity<T>::from_value(static_cast<T>(m.turbo_speed));
  s.air_flow = units::MassFlow<T>::from_value(static_cast<T>(m.air_flow));
  s.fuel_flow = units::MassFlow<T>::from_value(static_cast<T>(m.air_flow / (stoichiometric_afr * o.lambda)));
  s.ambient_pressure = units::Pressure<T>::from_value(static_cast<T>(m.ambient_pressure));
  s.ambient_temperature = units::Temperature<T>::from_value(static_cast<T>(m.ambient_temperature));
  s.wastegate_raw_position = static_cast<T>(m.wastegate_position);
  s.engine_speed = units::AngularVelocity<T>::from_value(static_cast<T>(engine_speed_of(o)));
  return s;
}

template <class Out>
double turbo_speed_reference_of(const Out& y) {
  if constexpr (requires { y.turbo_speed_reference; }) return static_cast<double>(y.turbo_speed_reference.value());
  else return NAN;
}

/// The throttle loop and the plant input around it.
class ThrottleLoop {
 public:
  ThrottleLoop(const Pid<double>& pid, const BoostStepOptions& o, long divider) : pid_(pid), o_(o), divider_(divider) {}
  void start(double throttle) { pid_.reset(units::Ratio<double>::from_value(throttle)); throttle_ = throttle; k_ = 0; }
  /// The plant's input; the throttle is held at its start value while `hold` (the servo's
  /// start-up search, which an ECU runs at key-on, not against a loaded exhaust).
  plant::PlantInput input(const plant::EngineMeasurements& m, double duty, bool hold = false) {
    if (hold) {
      pid_.reset(units::Ratio<double>::from_value(throttle_));
      k_ = 0;
    } else if (o_.air_per_rev <= 0) {
      throttle_ = 100.0;
    } else if (k_++ % divider_ == 0)
      throttle_ = pid_.step({units::Ratio<double>::from_value(air_flow_request_of(o_)), units::Ratio<double>::from_value(m.air_flow)}).u.value();
    plant::PlantInput u;
    u.throttle = throttle_;
    u.wastegate_duty = duty;
    u.engine_speed = engine_speed_of(o_);
    u.lambda = o_.lambda;
    return u;
  }
  [[nodiscard]] double throttle() const noexcept { return throttle_; }

 private:
  Pid<double> pid_;
  BoostStepOptions o_;
  long divider_;
  double throttle_ = 100.0;
  long k_ = 0;
};

/// The plant and the throttle loop, started from the steady state with the wastegate open and
/// the throttle at 15 % (about idle at these speeds, where the servo's start-up search runs).
struct Rig {
  plant::TurbochargedEngine plant;
  ThrottleLoop throttle;
};

inline Expected<Rig> make_rig(const plant::MeanValueEngine& engine, const BoostStepOptions& o) {
  const long divider = std::lround(o.throttle_period.value() / 1e-3);
  if (divider < 1) return make_error(Errc::invalid_argument, "the throttle period must be at least 1 ms");
  auto pid = design_pid<double>(o.throttle, PidOptions{o.throttle_period, 0.1, 0.0, 100.0, false, 1.0});
  if (!pid) return make_error(pid.error().code, "throttle loop: " + pid.error().message);
  plant::EngineInput u0;
  u0.engine_speed = engine_speed_of(o);
  u0.lambda = o.lambda;
  u0.throttle = 15.0;
  u0.wastegate = 1.0;
  auto start = plant::steady_state(engine, u0);
  if (!start) return make_error(start.error().code, "no steady state to start from: " + start.error().message);
  Rig rig{plant::TurbochargedEngine(engine, o.plant), ThrottleLoop(*pid, o, divider)};
  plant::PlantInput first;
  first.throttle = u0.throttle;
  first.engine_speed = u0.engine_speed;
  first.lambda = o.lambda;
  rig.plant.set_state(start->state, 1.0, first);
  rig.throttle.start(u0.throttle);
  return rig;
}

inline std::vector<std::string> trace_names() {
  return {"t", "boost", "boost_request", "turbo_speed", "turbo_speed_reference", "wastegate", "wastegate_request",
          "throttle", "duty", "air_per_rev"};
}

inline void record(Trace& tr, const plant::TurbochargedEngine& p, double request, double speed_reference, double position_request,
                   const plant::PlantInput& u) {
  const auto& x = p.engine_state();
  tr.values.insert(tr.values.end(), {p.time(), x[plant::p_ic], request, x[plant::w_tc], speed_reference, p.actuator().position(),
                                     position_request, u.throttle, u.wastegate_duty, p.signals().air_per_rev});
}

}  // namespace detail

/// The figures of a boost trace (columns "t" and "boost", and "turbo_speed" and "wastegate"
/// if present) for a step at `step_time` from `before` to `after`.
[[nodiscard]] inline BoostStepMetrics boost_step_metrics(const Trace& tr, double step_time, double before, double after) {
  BoostStepMetrics r;
  const auto t = tr.column("t"), p = tr.column("boost"), w = tr.column("turbo_speed"), x = tr.column("wastegate");
  const double step = after - before, band = 0.02 * std::abs(step);
  if (t.empty() || p.size() != t.size() || step == 0) return r;
  const double t_end = t.back();
  double sum = 0, lo = INFINITY, hi = -INFINITY;
  long n = 0;
  double last_out = NAN;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < step_time) continue;
    const double rel = (p[i] - before) / step;
    if (std::isnan(r.rise_time_90) && rel >= 0.9) r.rise_time_90 = t[i] - step_time;
    r.overshoot = std::max(r.overshoot, (p[i] - after) / step);
    r.boost_peak = std::max(r.boost_peak, p[i]);
    if (std::abs(p[i] - after) > band) last_out = t[i];
    if (i < w.size()) r.turbo_speed_peak = std::max(r.turbo_speed_peak, w[i]);
    if (i < x.size() && i > 0 && t[i - 1] >= step_time) r.wastegate_travel += std::abs(x[i] - x[i - 1]);
    if (t[i] >= t_end - 0.5) {
      sum += p[i];
      ++n;
    }
    if (t[i] >= t_end - 1.0) {
      lo = std::min(lo, p[i]);
      hi = std::max(hi, p[i]);
    }
  }
  if (n > 0) r.steady_state_error = std::abs(sum / static_cast<double>(n) - after);
  if (hi >= lo) r.oscillation = 0.5 * (hi - lo) / std::abs(step);
  // settled: within the band from some sample on, and that sample is before the last 0.5 s
  if (!std::isnan(r.rise_time_90)) {
    const double settled_at = std::isnan(last_out) ? step_time : last_out;
    if (settled_at < t_end - 0.5) r.settling_time = settled_at - step_time;
  }
  return r;
}

/// The boost-step experiment on a copy of `controller` (anything with step(EcuSignals<T>) whose
/// output has `duty` and `wastegate_request`, and a `servo()`).
template <class Controller>
[[nodiscard]] Expected<BoostStepResult> run_boost_step(const plant::MeanValueEngine& engine, Controller controller,
                                                       const BoostStepOptions& o) {
  using T = typename Controller::scalar;
  const std::string fn = "run_boost_step: ";
  if (!(o.engine_speed_rpm > 0) || !(o.air_per_rev >= 0) || !(o.boost_before > 0) || !(o.boost_after > 0) ||
      !(o.settle > 0) || !(o.after > 1.0) || !std::isfinite(o.engine_speed_rpm + o.air_per_rev + o.boost_before + o.boost_after + o.settle + o.after))
    return make_error(Errc::invalid_argument, fn + "the speed, load, boost requests and times must be positive and finite (after > 1 s)");
  if (o.boost_before == o.boost_after) return make_error(Errc::invalid_argument, fn + "the step is zero");
  auto rig = detail::make_rig(engine, o);
  if (!rig) return make_error(rig.error().code, fn + rig.error().message);
  auto& p = rig->plant;
  auto& throttle = rig->throttle;
  const double afr = engine.parameters().stoichiometric_afr;

  const long n_settle = std::lround(o.settle / 1e-3), n = n_settle + std::lround(o.after / 1e-3);
  BoostStepResult res;
  res.step_time = static_cast<double>(n_settle) * 1e-3;
  res.trace.names = detail::trace_names();
  res.trace.values.reserve(static_cast<std::size_t>(n + 1) * res.trace.names.size());
  for (long k = 0; k < n; ++k) {
    const double request = k < n_settle ? o.boost_before : o.boost_after;
    const auto y = controller.step(detail::ecu_signals<T>(p.measurements(), request, o, afr));
    const plant::PlantInput u = throttle.input(p.measurements(), static_cast<double>(y.duty), y.servo_mode == ServoMode::searching);
    p.advance(u, 1e-3);
    detail::record(res.trace, p, request, detail::turbo_speed_reference_of(y), static_cast<double>(y.wastegate_request.value()), u);
    if (k + 1 == n_settle) {
      if (controller.servo().mode() != ServoMode::running)
        return make_error(Errc::not_converged,
                          fn + "the servo has not finished its start-up search when the request steps");
      res.air_per_rev_at_step = p.signals().air_per_rev;
    }
  }
  res.metrics = boost_step_metrics(res.trace, res.step_time, o.boost_before, o.boost_after);
  return res;
}

namespace detail {
/// One run of the limit's experiment: the servo holds `position` through the settling phase,
/// then the set point 0 until p_ic reaches the target (or `settle_only`: the run ends at the
/// step instant). Its trace, and p_ic at the step instant in `boost_at_step`.
template <class Servo>
Expected<BoostStepResult> limit_run(const plant::MeanValueEngine& engine, Servo servo, double position, const BoostStepOptions& o,
                                    bool settle_only, double& boost_at_step) {
  auto rig = make_rig(engine, o);
  if (!rig) return make_error(rig.error().code, rig.error().message);
  auto& p = rig->plant;
  auto& throttle = rig->throttle;
  const long n_settle = std::lround(o.settle / 1e-3), n_max = n_settle + std::lround(std::max(o.after, 5.0) / 1e-3);
  BoostStepResult res;
  res.step_time = static_cast<double>(n_settle) * 1e-3;
  res.trace.names = trace_names();
  for (long k = 0; k < n_max; ++k) {
    const bool after = k >= n_settle;
    const double x = after ? 0.0 : position;
    const auto& m = p.measurements();
    const auto y = servo.step({units::Ratio<typename Servo::scalar>::from_value(static_cast<typename Servo::scalar>(x)),
                               static_cast<typename Servo::scalar>(m.wastegate_position)});
    const plant::PlantInput u = throttle.input(m, static_cast<double>(y.duty), y.mode == ServoMode::searching);
    p.advance(u, 1e-3);
    record(res.trace, p, after ? o.boost_after : o.boost_before, NAN, x, u);
    if (k + 1 == n_settle) {
      if (servo.mode() != ServoMode::running)
        return make_error(Errc::not_converged, "the servo has not finished its start-up search when the request steps");
      boost_at_step = p.engine_state()[plant::p_ic];
      if (settle_only) return res;
    }
    if (after && p.engine_state()[plant::p_ic] >= o.boost_after) break;
  }
  return res;
}
}  // namespace detail

/// The physical limit: the servo holds the wastegate still through the settling phase, at the
/// position that gives p_ic = boost_before at the step instant; at the step it is given the set
/// point 0 (shut) and holds it until p_ic reaches the target. The result's trace ends there; its
/// rise_time_90 is the limit. It depends on the plant, the servo and the operating point only,
/// not on a boost controller.
///
/// `position_guess` is where the search for that position starts (the steady position for
/// boost_before at this load, e.g. wastegate_for_boost()). The guess alone, held by the servo on
/// this plant (its exhaust force, its throttle loop), can miss the request by several kPa, and a
/// limit that starts off its request is a different step. The search brackets the position and
/// then runs the Illinois regula falsi on the settling run until the boost at the step instant is
/// within 0.2 % of the step of the request.
template <class Servo>
[[nodiscard]] Expected<BoostStepResult> run_physical_limit(const plant::MeanValueEngine& engine, const Servo& servo, double position_guess,
                                                           const BoostStepOptions& o) {
  const std::string fn = "run_physical_limit: ";
  const auto kpa = [](double pa) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f", pa / 1e3);
    return std::string(text);
  };
  if (!(o.boost_after > o.boost_before)) return make_error(Errc::invalid_argument, fn + "the physical limit is for a rising step");
  if (!(o.settle >= 1e-3) || !std::isfinite(o.settle))
    return make_error(Errc::invalid_argument, fn + "the settling time must be finite and at least one 1 ms step");
  if (!(position_guess >= 0 && position_guess <= 1))
    return make_error(Errc::invalid_argument, fn + "the starting position must be in [0, 1] (0 shut, 1 open)");
  const double tolerance = 2e-3 * (o.boost_after - o.boost_before);
  Error failure{Errc::not_converged, "the settling run's boost is not finite"};
  // the boost at the step instant with the wastegate held at x, minus the first request; NaN if
  // the run fails (its error in `failure`)
  auto miss = [&](double x) {
    double b = NAN;
    auto r = detail::limit_run(engine, servo, x, o, true, b);
    if (!r) failure = r.error();
    return r ? b - o.boost_before : NAN;
  };
  auto failed = [&] { return make_error(failure.code, fn + failure.message); };
  double best = position_guess, d_best = miss(best);
  if (!std::isfinite(d_best)) return failed();
  // more open (x larger) gives less boost: the bracket [lo, hi] has d(lo) > 0 > d(hi)
  double lo = best, d_lo = d_best, hi = best, d_hi = d_best;
  for (double step = 0.05; std::abs(d_best) > tolerance && !(d_lo > 0 && d_hi < 0); step *= 2) {
    const bool open_more = d_best > 0;
    const double from = open_more ? hi : lo, x = std::clamp(from + (open_more ? step : -step), 0.0, 1.0);
    if (x == from)
      return make_error(Errc::not_converged, fn + "no held wastegate position gives " + kpa(o.boost_before) +
                                                 " kPa at the step (" + (open_more ? "open: " : "shut: ") +
                                                 kpa(o.boost_before + (open_more ? d_hi : d_lo)) + " kPa)");
    const double d = miss(x);
    if (!std::isfinite(d)) return failed();
    if (open_more ? d > 0 : d < 0) {  // not across yet: both ends move, and the search goes on from x
      lo = hi = best = x;
      d_lo = d_hi = d_best = d;
    } else {
      (open_more ? hi : lo) = x;
      (open_more ? d_hi : d_lo) = d;
      if (std::abs(d) < std::abs(d_best)) {
        best = x;
        d_best = d;
      }
    }
  }
  int side = 0;
  for (int i = 0; i < 40 && std::abs(d_best) > tolerance && hi - lo > 1e-9; ++i) {
    double x = hi - d_hi * (hi - lo) / (d_hi - d_lo);
    if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
    const double d = miss(x);
    if (!std::isfinite(d)) return failed();
    if (std::abs(d) < std::abs(d_best)) {
      best = x;
      d_best = d;
    }
    if (d > 0) {  // still too much boost: open more
      lo = x;
      d_lo = d;
      if (side > 0) d_hi *= 0.5;  // the same end twice: the Illinois halving of the other
      side = 1;
    } else {
      hi = x;
      d_hi = d;
      if (side < 0) d_lo *= 0.5;
      side = -1;
    }
  }
  if (!(std::abs(d_best) <= tolerance))
    return make_error(Errc::not_converged, fn + "the held position for " + kpa(o.boost_before) +
                                               " kPa was not found to 0.2 % of the step (closest: " +
                                               kpa(o.boost_before + d_best) + " kPa)");
  double b = NAN;
  auto res = detail::limit_run(engine, servo, best, o, false, b);
  if (!res) return make_error(res.error().code, fn + res.error().message);
  if (res->trace.column("boost").back() < o.boost_after)
    return make_error(Errc::invalid_argument, fn + "the target " + kpa(o.boost_after) +
                                                  " kPa is out of reach with the wastegate shut at this speed and load");
  res->metrics = boost_step_metrics(res->trace, res->step_time, o.boost_before, o.boost_after);
  return res;
}

}  // namespace spool::sim

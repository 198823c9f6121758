// The model-validation test bench of section 3.3 (after Andersson 2005): two PI loops hold a
// requested intake air flow (by the throttle) and turbo speed (by the wastegate) on the mean
// value engine model, as measured in the test cell. If the throttle or the wastegate the bench
// needs differs from the measured one, the models along the intake or the exhaust side are
// wrong. Design time (simulation).
#pragma once

#include <cmath>
#include <string>

#include "spool/control/pid.hpp"
#include "spool/expected.hpp"
#include "spool/plant/engine/engine_experiments.hpp"
#include "spool/plant/engine/engine_simulator.hpp"
#include "spool/units.hpp"

namespace spool::plant {

struct ValidationBenchOptions {
  units::Time<double> sample_time = units::ms(10.0);
  /// throttle % per kg/s of air-flow error; IMC for the manifold lag (about 0.05 s), lambda 0.3 s
  PidParameters throttle{110.0, 0.05, 0.0};
  /// wastegate travel per rad/s of turbo-speed error (negative: closing raises the speed);
  /// IMC for T_t of about 0.5 s, lambda 1 s
  PidParameters wastegate{-1.25e-5, 0.5, 0.0};
};

struct ValidationBenchResult {
  EngineRecord record;
  double throttle, wastegate;  ///< the inputs the bench holds at the end
  double air_flow, turbo_speed;  ///< what it holds, kg/s and rad/s
};

/// Holds `air_flow` (kg/s, at the compressor, where the air-mass sensor is) and `turbo_speed`
/// (rad/s) for `duration`, from the engine at `u` with the wastegate open.
template <MeanValueEngineModel Engine>
[[nodiscard]] Expected<ValidationBenchResult> run_validation_bench(const Engine& engine, EngineInput u, double air_flow,
                                                                   double turbo_speed, double duration,
                                                                   const ValidationBenchOptions& o = {}) {
  const std::string fn = "run_validation_bench: ";
  if (!(air_flow > 0) || !(turbo_speed > 0) || !(duration > 0) || !std::isfinite(air_flow + turbo_speed + duration))
    return make_error(Errc::invalid_argument, fn + "the air flow, turbo speed and duration must be positive");
  PidOptions throttle_options{o.sample_time, 0.1, 0.0, 100.0, false, 1.0};
  PidOptions wastegate_options{o.sample_time, 0.1, 0.0, 1.0, false, 1.0};
  auto throttle = design_pid<double>(o.throttle, throttle_options);
  if (!throttle) return make_error(throttle.error().code, fn + "throttle loop: " + throttle.error().message);
  auto wastegate = design_pid<double>(o.wastegate, wastegate_options);
  if (!wastegate) return make_error(wastegate.error().code, fn + "wastegate loop: " + wastegate.error().message);
  u.wastegate = 1.0;
  auto start = steady_state(engine, u);
  if (!start) return make_error(start.error().code, fn + start.error().message);
  throttle->reset(units::Ratio<double>::from_value(u.throttle));
  wastegate->reset(units::Ratio<double>::from_value(u.wastegate));
  BasicEngineSimulator<Engine> sim(engine);
  sim.set_state(start->state);
  ValidationBenchResult res{};
  const double ts = o.sample_time.value();
  const auto n = static_cast<long>(std::lround(duration / ts));
  for (long k = 0; k < n; ++k) {
    const auto s = sim.signals();
    const double w = sim.state()[w_tc];
    // the loops act on scaled signals (kg/s and rad/s as plain ratios of the PID's unit)
    u.throttle = throttle->step({units::Ratio<double>::from_value(air_flow), units::Ratio<double>::from_value(s.w_compressor)}).u.value();
    u.wastegate = wastegate->step({units::Ratio<double>::from_value(turbo_speed), units::Ratio<double>::from_value(w)}).u.value();
    sim.advance(u, ts);
    res.record.append(sim, u);
  }
  res.throttle = u.throttle;
  res.wastegate = u.wastegate;
  res.air_flow = res.record.air_flow.back();
  res.turbo_speed = res.record.turbo_speed.back();
  return res;
}

}  // namespace spool::plant

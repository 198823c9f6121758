// Shared by fault_injection and monte_carlo: the operating point of the experiments (boost_step's
// 3000 rpm, 1.59 g/rev, 170 -> 210 kPa), the cascade designed from models identified on the
// nominal engine model, and its supervisor with the calibration those programs use.
#pragma once

#include <spool/safety/supervised_boost_controller.hpp>
#include <spool/sim/boost_design.hpp>
#include <spool/sim/fault_injection.hpp>

#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>

namespace spool::examples {

using SupervisedThesis = BoostController<PhysicalSetpoint<double>, Pid<double, units::si::pressure, units::si::angular_velocity>,
                                         EmpiricalCompensator<double>>;
using Supervised = SupervisedBoostController<SupervisedThesis>;

inline sim::BoostStepOptions experiment_step() {
  sim::BoostStepOptions o;
  o.engine_speed_rpm = 3000;
  o.air_per_rev = 1.59e-3;
  o.boost_before = 170e3;
  o.boost_after = 210e3;
  return o;
}

/// The supervisor's calibration on the engine model (docs/reliability.md).
inline SupervisorOptions experiment_supervisor(const plant::MeanValueEngine& engine) {
  SupervisorOptions so;
  so.overspeed_limit = units::rad_per_s(0.98 * engine.parameters().turbo_speed_limit);
  so.overboost_limit = units::kPa(230.0);
  so.overboost_release = units::kPa(220.0);
  // f1 (the physical set point, a fit) reads e = 0.02 to 0.08 on the healthy engine at this load
  // (fault_injection's fault-free plausibility_residual): e_0 in the middle, tolerances beyond its spread
  so.implausible_offset = 0.05;
  so.implausible_low = 0.06;
  so.implausible_high = 0.06;
  // the engine model's compressor (the basic ellipse, (3.4)-(3.10)) has its highest pressure
  // ratio at zero flow on every speed line: no surge side to limit against
  so.surge_limit = false;
  // the servo follows within 2 % of travel 80 ms after a step (docs/servo/servo.md): a valve
  // 5 % behind its request under a pushing duty for 400 ms is stuck or sticking; the default band
  // (0.15) let a sticking valve stand 8 % off for good (fault_injection's wastegate_sticking)
  so.tracking_band = 0.05;
  return so;
}

/// The status word's bits by name, joined with '+'; "-" for none.
inline std::string status_names(std::uint32_t s) {
  static const std::pair<std::uint32_t, const char*> bits[] = {
      {FaultStatus::turbo_speed_dropout, "speed-dropout"}, {FaultStatus::turbo_speed_stuck, "speed-stuck"},
      {FaultStatus::turbo_speed_noise, "speed-noise"},     {FaultStatus::turbo_speed_implausible, "speed-implausible"},
      {FaultStatus::boost_pressure_range, "boost-range"},   {FaultStatus::boost_pressure_implausible, "boost-implausible"},
      {FaultStatus::wastegate_servo_fault, "servo"},        {FaultStatus::wastegate_outside_stops, "outside-stops"},
      {FaultStatus::wastegate_no_movement, "no-movement"},  {FaultStatus::wastegate_overload, "overload"},
      {FaultStatus::overspeed, "overspeed"},                {FaultStatus::overboost, "overboost"},
      {FaultStatus::surge_limited, "surge-limited"},        {FaultStatus::request_limited, "request-limited"},
      {FaultStatus::fallback_boost_feedback, "boost-feedback"},
      {FaultStatus::fallback_feedforward, "feedforward"},   {FaultStatus::safe_state, "safe"}};
  std::string r;
  for (const auto& [bit, name] : bits)
    if (s & bit) {
      if (!r.empty()) r.push_back('+');
      r.append(name);
    }
  return r.empty() ? "-" : r;
}

/// The cascade designed on the engine, with the calibration its supervisor is designed from.
struct ExperimentCascade {
  sim::BoostCalibration calibration;
  SupervisedThesis controller;
};

/// Calibrates on `engine` at the operating point of `o` and designs the cascade; nullopt (with
/// the reason on stderr) if any step fails.
inline std::optional<ExperimentCascade> design_experiment_cascade(const plant::MeanValueEngine& engine, const sim::BoostStepOptions& o,
                                                                 const char* program) {
  sim::BoostCalibrationOptions co;
  co.identification_rpm = o.engine_speed_rpm;
  co.identification_load = o.air_per_rev;
  co.identification_from = o.boost_before;
  co.identification_to = 0.5 * (o.boost_before + o.boost_after);
  auto cal = sim::calibrate_boost_controller(engine, o.plant.actuator, co);
  if (!cal) {
    std::fprintf(stderr, "%s: %s\n", program, cal.error().message.c_str());
    return std::nullopt;
  }
  auto cascade = sim::make_cascade<SupervisedThesis>(*cal, BoostTuning{});
  if (!cascade) {
    std::fprintf(stderr, "%s: %s\n", program, cascade.error().message.c_str());
    return std::nullopt;
  }
  return ExperimentCascade{std::move(*cal), cascade->controller};
}

/// The supervisor with calibration `so` around the designed cascade; nullopt (with the reason
/// on stderr) if the calibration is refused.
inline std::optional<Supervised> supervise(const ExperimentCascade& c, const SupervisorOptions& so, const char* program) {
  auto supervised = design_supervised_boost_controller<Supervised>(c.controller, c.calibration.map, c.calibration.models(), so);
  if (!supervised) {
    std::fprintf(stderr, "%s: %s\n", program, supervised.error().message.c_str());
    return std::nullopt;
  }
  return *supervised;
}

/// Both, with the experiments' supervisor calibration (experiment_supervisor).
inline std::optional<Supervised> design_experiment_controller(const plant::MeanValueEngine& engine, const sim::BoostStepOptions& o,
                                                             const char* program) {
  const auto cascade = design_experiment_cascade(engine, o, program);
  if (!cascade) return std::nullopt;
  return supervise(*cascade, experiment_supervisor(engine), program);
}

}  // namespace spool::examples

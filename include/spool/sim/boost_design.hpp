// The boost controllers of the thesis and the baseline, calibrated on the engine model and
// designed from what was identified on it, as an engineer would with a test cell. Design time.
//
//   1. the compressor's map (compressor_map_of): the set points' data. Zero slope (4.16) from
//      its zero-slope points, the physical set point (4.13) by least squares on it (or on the
//      steady states of 2., PhysicalSetpointData), the look-up set point (4.14) from the
//      compressor model on a grid;
//   2. steady states at constant loads and engine speeds (load_line): the empirical
//      compensator (4.33)-(4.36) and the physical one (4.28)-(4.32) fitted on them (the
//      physical one with the engine's turbine-flow model, the fit of its turbine map), and
//      the baseline's wastegate table;
//   3. a wastegate step at the experiment's operating point (wastegate_step_at_load), from
//      which (5.1), (5.2) and (5.3) are identified;
//   4. design_boost_controller() and design_baseline_controller() from those models.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "spool/cascade/baseline_controller.hpp"
#include "spool/cascade/design_boost_controller.hpp"
#include "spool/compensator/fit_empirical_compensator.hpp"
#include "spool/compensator/fit_physical_compensator.hpp"
#include "spool/ident/process_models.hpp"
#include "spool/plant/engine/boost_calibration.hpp"
#include "spool/plant/engine/turbocharged_engine.hpp"
#include "spool/setpoint/map_setpoint.hpp"
#include "spool/setpoint/physical_setpoint.hpp"
#include "spool/setpoint/zero_slope_setpoint.hpp"

namespace spool::sim {

/// What the physical set point (4.13) is fitted to (what each gives on the engine model:
/// docs/cascade/boost_controller.md, "A faster tuning").
enum class PhysicalSetpointData {
  /// the compressor's map at its reference conditions (p_c / p_af), as section 4.1.2 fits it
  compressor_map,
  /// the engine's steady states (the compensator's load lines, and wide open), with p_ic / p_amb
  /// as the pressure ratio and the ambient conditions as the inlet's: what (4.13) is given at run
  /// time, so the air filter's and the intercooler's pressure drops are in c1, c2, c3
  engine_steady_states,
};

/// Where the controller is calibrated and its models identified.
struct BoostCalibrationOptions {
  std::vector<double> engine_speeds_rpm{1500, 2000, 3000, 4000, 5000};  ///< of the steady states
  std::vector<double> loads{0.9e-3, 1.1e-3, 1.3e-3, 1.5e-3, 1.7e-3};    ///< kg/rev, of the compensator's steady states
  std::vector<double> positions{0.0, 0.03, 0.06, 0.1, 0.15, 0.2, 0.3, 0.45, 0.6};
  double identification_rpm = 3000;       ///< the operating point of the identification step
  double identification_load = 1.59e-3;   ///< kg/rev; 0: the throttle wide open
  double identification_from = 170e3;     ///< Pa: the step from the wastegate for this boost...
  double identification_to = 190e3;       ///< ...to the one for this
  double baseline_load = 1.59e-3;         ///< kg/rev, the load the baseline's table is calibrated at; 0: wide open
  double speed_ceiling_fraction = 0.95;   ///< of the turbo's speed limit
  PhysicalSetpointData physical_setpoint_data = PhysicalSetpointData::compressor_map;
  /// steady states with p_ic / p_amb at or below this are left out of the set point's fit: near 1,
  /// (4.12)'s left side vanishes, and its weight 1 / left side would let the model's mismatch
  /// there decide the fit
  double physical_setpoint_min_ratio = 1.05;
};

inline constexpr std::size_t baseline_speeds = 8, baseline_boosts = 10;
using BaselineTable = Table2D<double, baseline_speeds, baseline_boosts>;
using MapTable = MapSetpoint<double, 12, 12>;

struct BoostCalibration {
  plant::ElectricActuatorParameters actuator;
  units::AngularVelocity<double> ceiling;
  CompressorMap map;
  ZeroSlopeEstimate zero_slope;
  PhysicalSetpointFit physical;
  std::size_t physical_samples = 0;  ///< the steady states it was fitted to; 0: the compressor map
  MapTable map_setpoint;
  EmpiricalCompensatorFit compensator_fit;
  std::size_t compensator_samples = 0;  ///< the steady states both compensators were fitted to
  /// the physical compensator's fit, or why it failed: an error here fails only the cascades that
  /// use PhysicalCompensator (make_compensator), not the calibration
  Expected<PhysicalCompensatorFit<SquareRootTurbine<double>>> physical_compensator_fit =
      make_error(Errc::invalid_argument, "the physical compensator was not fitted");
  BoostDynamics dynamics;
  BaselineTable baseline_table;

  [[nodiscard]] BoostPlantModels models() const {
    return {dynamics.speed.model, dynamics.boost.model,
            ActuatorMotor{actuator.gain, units::seconds(actuator.time_constant), units::seconds(actuator.delay)}};
  }
};

/// The physical compensator's sample (4.28)-(4.32) of a steady state at load, in the ambient
/// conditions it was taken in.
[[nodiscard]] inline PhysicalCompensatorSample physical_compensator_sample(const plant::LoadPoint& p,
                                                                           const plant::EngineInput& ambient) {
  return {p.wastegate,
          units::kg_per_s(p.air_flow),
          units::kg_per_s(p.fuel_flow),
          units::rad_per_s(p.turbo_speed),
          units::Pa(ambient.ambient_pressure),
          units::kelvin(ambient.ambient_temperature),
          units::kelvin(p.exhaust_manifold_temperature),
          units::Pa(p.turbine_outlet_pressure),
          units::Pa(p.exhaust_manifold_pressure)};
}

[[nodiscard]] inline Expected<BoostCalibration> calibrate_boost_controller(const plant::MeanValueEngine& engine,
                                                                           const plant::ElectricActuatorParameters& actuator,
                                                                           const BoostCalibrationOptions& o = {}) {
  const std::string fn = "calibrate_boost_controller: ";
  const double limit = engine.parameters().turbo_speed_limit;
  BoostCalibration c;
  c.actuator = actuator;
  c.ceiling = units::rad_per_s(o.speed_ceiling_fraction * limit);
  c.map = plant::compressor_map_of(engine, limit);
  auto zs = estimate_zero_slope_exponent(c.map);
  if (!zs) return make_error(zs.error().code, fn + zs.error().message);
  c.zero_slope = *zs;
  const auto& comp = engine.compressor();
  const ReferenceConditions ref;
  auto corrected_flow = [&](double n, double pi) {
    return comp.mass_flow(ref.pressure, ref.temperature, units::rad_per_s(n * limit), pi).value();
  };
  auto table = make_map_setpoint<double, 12, 12>(corrected_flow, units::rad_per_s(limit), ref.pressure, ref.temperature,
                                                 MapSetpointGrid{1.0, 3.2, 0.0, 0.24, 1.3}, c.ceiling);
  if (!table) return make_error(table.error().code, fn + table.error().message);
  c.map_setpoint = *table;

  const bool engine_fit = o.physical_setpoint_data == PhysicalSetpointData::engine_steady_states;
  if (engine_fit && !(o.physical_setpoint_min_ratio >= 1 && std::isfinite(o.physical_setpoint_min_ratio)))
    return make_error(Errc::invalid_argument, fn + "physical_setpoint_min_ratio must be finite and at least 1");
  std::vector<EmpiricalCompensatorSample> samples;
  std::vector<PhysicalCompensatorSample> physical_samples;
  std::vector<PhysicalSetpointSample> setpoint_points;
  // the ambient conditions of the steady states (load_line's EngineInput keeps its defaults)
  const plant::EngineInput ambient;
  auto setpoint_point = [&](const plant::LoadPoint& p) {
    const double pi = p.boost_pressure / ambient.ambient_pressure;
    if (engine_fit && pi > o.physical_setpoint_min_ratio)
      setpoint_points.push_back({pi, units::kg_per_s(p.air_flow), units::rad_per_s(p.turbo_speed), units::Pa(ambient.ambient_pressure),
                                 units::kelvin(ambient.ambient_temperature)});
  };
  for (double rpm : o.engine_speeds_rpm) {
    const double w = rpm * std::numbers::pi / 30.0;
    for (double load : o.loads)
      for (const auto& p : plant::load_line(engine, w, load, o.positions)) {
        samples.push_back({p.wastegate, units::kg_per_s(p.air_flow), units::rad_per_s(p.turbo_speed)});
        physical_samples.push_back(physical_compensator_sample(p, ambient));
        setpoint_point(p);
      }
    if (engine_fit && std::find(o.loads.begin(), o.loads.end(), 0.0) == o.loads.end())
      for (const auto& p : plant::load_line(engine, w, 0.0, o.positions)) setpoint_point(p);
  }
  c.compensator_samples = samples.size();
  auto ph = engine_fit ? fit_physical_setpoint(setpoint_points, air<double>(), "the engine's steady states") : fit_physical_setpoint(c.map);
  if (!ph) return make_error(ph.error().code, fn + ph.error().message);
  c.physical = *ph;
  c.physical_samples = engine_fit ? setpoint_points.size() : 0;
  auto fit = fit_empirical_compensator(samples);
  if (!fit) return make_error(fit.error().code, fn + fit.error().message);
  c.compensator_fit = *fit;
  auto physical_fit = fit_physical_compensator(physical_samples, engine.turbine(), units::rad_per_s(limit));
  if (physical_fit)
    c.physical_compensator_fit = std::move(*physical_fit);
  else
    c.physical_compensator_fit = make_error(physical_fit.error().code, fn + physical_fit.error().message);

  const double w_id = o.identification_rpm * std::numbers::pi / 30.0;
  const auto id_line = plant::load_line(engine, w_id, o.identification_load, o.positions);
  if (id_line.size() < 2) return make_error(Errc::invalid_argument, fn + "the identification load is out of reach at its engine speed");
  const double x0 = plant::wastegate_for_boost(id_line, o.identification_from), x1 = plant::wastegate_for_boost(id_line, o.identification_to);
  // the record: 1 s before the step, 4 s after, every 10 ms
  constexpr double before = 1.0, after = 4.0, dt = 0.01;
  auto rec = plant::wastegate_step_at_load(engine, w_id, o.identification_load, x0, x1, before, after, dt);
  if (!rec) return make_error(rec.error().code, fn + rec.error().message);
  // from 0.1 s before the step: the identified models start at rest
  const auto from = static_cast<std::ptrdiff_t>(std::lround((before - 0.1) / dt));
  auto tail = [&](const std::vector<double>& v) { return plant::deviation(std::vector<double>(v.begin() + from, v.end())); };
  auto dyn = identify_boost_dynamics(tail(rec->wastegate), tail(rec->turbo_speed), tail(rec->boost_pressure), units::seconds(dt));
  if (!dyn) return make_error(dyn.error().code, fn + dyn.error().message);
  c.dynamics = *dyn;

  // the baseline's table: the steady wastegate position for each engine speed and boost request
  std::array<double, baseline_speeds> rpms{};
  std::array<double, baseline_boosts> boosts{};
  std::array<std::array<double, baseline_boosts>, baseline_speeds> z{};
  for (std::size_t i = 0; i < baseline_speeds; ++i) rpms[i] = (1500.0 + 500.0 * static_cast<double>(i)) * std::numbers::pi / 30.0;
  for (std::size_t j = 0; j < baseline_boosts; ++j) boosts[j] = 100e3 + 20e3 * static_cast<double>(j);
  for (std::size_t i = 0; i < baseline_speeds; ++i) {
    const auto line = plant::load_line(engine, rpms[i], o.baseline_load, o.positions);
    for (std::size_t j = 0; j < baseline_boosts; ++j) z[i][j] = line.empty() ? 1.0 : plant::wastegate_for_boost(line, boosts[j]);
  }
  auto bt = make_table2d<double, baseline_speeds, baseline_boosts>(rpms, boosts, z, Extrapolation::clamp);
  if (!bt) return make_error(bt.error().code, fn + bt.error().message);
  c.baseline_table = *bt;
  return c;
}

/// The set point f1 of type F from the calibration.
template <class F>
[[nodiscard]] Expected<F> make_setpoint(const BoostCalibration& c) {
  if constexpr (std::is_same_v<F, ZeroSlopeSetpoint<double>>) return design_zero_slope_setpoint<double>(c.zero_slope.parameters, c.ceiling);
  else if constexpr (std::is_same_v<F, PhysicalSetpoint<double>>) return design_physical_setpoint<double>(c.physical.parameters, c.ceiling);
  else {
    static_assert(std::is_same_v<F, MapTable>, "make_setpoint: ZeroSlopeSetpoint, PhysicalSetpoint or the calibration's MapTable");
    return c.map_setpoint;
  }
}

/// The compensator f_turb of type C from the calibration.
template <class C>
[[nodiscard]] Expected<C> make_compensator(const BoostCalibration& c) {
  if constexpr (std::is_same_v<C, PhysicalCompensator<double>>) {
    if (!c.physical_compensator_fit) return c.physical_compensator_fit.error();
    return design_physical_compensator<double>(c.physical_compensator_fit->parameters);
  } else {
    static_assert(std::is_same_v<C, EmpiricalCompensator<double>>,
                  "make_compensator: EmpiricalCompensator<double> or PhysicalCompensator<double>");
    return design_empirical_compensator<double>(c.compensator_fit.parameters);
  }
}

/// A cascade of the given types, designed from the calibration.
template <class Controller>
[[nodiscard]] Expected<BoostControllerDesign<Controller>> make_cascade(const BoostCalibration& c, BoostTuning t) {
  auto f1 = make_setpoint<typename Controller::boost_loop_type::setpoint_type>(c);
  if (!f1) return f1.error();
  auto comp = make_compensator<typename Controller::speed_loop_type::compensator_type>(c);
  if (!comp) return comp.error();
  t.speed_ceiling = c.ceiling;
  return design_boost_controller<Controller>(*f1, *comp, c.models(), t);
}

using Baseline = BaselineController<double, baseline_speeds, baseline_boosts>;

[[nodiscard]] inline Expected<BaselineDesign<Baseline>> make_baseline(const BoostCalibration& c, const BaselineTuning& t) {
  return design_baseline_controller<Baseline>(c.baseline_table, c.dynamics.total.model, c.models().actuator, t);
}

}  // namespace spool::sim

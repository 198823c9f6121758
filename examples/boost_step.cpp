// A step in the boost-pressure request on the engine model (section 5.13, Figs. 5.41-5.46):
// the cascade of the thesis, designed from models identified on the engine, against the
// baseline of open-source ECUs (a wastegate table and a PID on boost pressure) and against the
// physical limit (the wastegate shut from the step on). The throttle holds a constant air mass
// per revolution, as in the thesis' test cell; sensor noise, lags and exhaust pulsations are on.
//
//   boost_step [--rpm 3000] [--load 1.59] [--from 170] [--to 210] [--setpoint physical|map|zero-slope]
//              [--boost imc|integrator] [--all] [--sweep] [--json] [--out DIR]
//              [--tc-speed S] [--tc-boost S] [--kb K] [--band RAD_S] [--pi 0|1] [--tc-baseline S]
//              [--throttle-kp KP] [--throttle-ti S] [--setpoint-data engine|map] [--held-range]
//              [--compensator-error] [--compensator empirical|physical] [--rise-phase|--no-rise-phase]
//              [--rise-horizon S] [--rise-threshold KPA] [--calibration-loads G,G,...]
//
// --load in g per revolution (0: wide-open throttle), --from/--to in kPa. --all runs every set
// point with each F_boost, then the default cascade with f_turb at the air flow at the requested
// boost and at the measured air flow, and the thesis' feedback speed loop (Fig. 4.20, f_turb at
// the measured air flow). The tuning options override BoostTuning's (design_boost_controller.hpp) and
// BaselineTuning's defaults.
// Every cascade's F_boost has the rise phase (WithRisePhase, cascade/rise_phase.hpp), with the
// horizon --rise-horizon (BoostTuning::rise_horizon, 55 ms) and --rise-threshold, and F_boost's
// time constant of rise_phase_tuning() (450 ms) unless --tc-boost gives another. --no-rise-phase
// leaves the phase out (the names say "(no rise phase)"), with BoostTuning's 600 ms; --rise-phase,
// the default, puts it back.
// --setpoint-data chooses what the physical set point (4.13) is fitted to (PhysicalSetpointData,
// sim/boost_design.hpp): the engine's steady states (the default here) or the compressor map.
// --calibration-loads sets the loads (g/rev) of the steady states the compensators and that set
// point are fitted on: 0.9 to 2.1 in steps of 0.2 by default, BoostCalibrationOptions' 0.9 to 1.7
// and on to the air charges the wide-open steps reach.
// Prints a table (or, with --json, one JSON object), writes boost_step.csv (the first cascade),
// boost_step_baseline.csv, boost_step_limit.csv and boost_step.png.
// --sweep runs the steps of the sweep (wide-open throttle, steps of 40, 60 and 80 kPa at 2000 and
// 3000 rpm, and the thesis' 170 -> 210 kPa at 3000 rpm and 1.59 g/rev), each with the
// three set points (IMC F_boost) and the baseline, and writes one row per step and controller to
// boost_sweep.csv (and prints them). The tuning, throttle, rise-phase, calibration, set-point data and
// compensator options apply to the sweep; the step and controller options (--rpm ... --boost,
// --all, --json) do not.
// --all's rows "requested m_c,SP", "measured m_a" and "Fig. 4.20 loop" are always the physical set point with the
// IMC F_boost, with the chosen f_turb.
// A run that steps before the throttle's loop holds its air mass (air_mass_held()) gets a warning on stderr.
// --held-range prints, at --rpm, the boost range each held air mass allows (0.8 to 1.8 g/rev, and
// --load's): a held-air-mass step must start and end within it. --compensator-error prints the
// empirical compensator's speed and inverse against the engine's steady states at --rpm, wide
// open and at --load. --compensator physical puts the physical compensator (4.28)-(4.32), fitted
// on the same steady states, in the empirical one's place as f_turb, for every cascade and for
// --compensator-error.
#include <spool/cascade/rise_phase.hpp>
#include <spool/sim/boost_design.hpp>
#include <spool/sim/boost_step.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <numbers>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "report.hpp"

namespace {
using namespace spool;
using namespace spool::sim;

/// The loads of the steady states the compensators and the engine-fitted set point are fitted on,
/// kg/rev: BoostCalibrationOptions' 0.9-1.7 g/rev and on to 2.1, because at wide-open throttle the
/// steps reach more than 1.7 (2.2 g/rev at 220 kPa and 3000 rpm); without those air charges in the
/// fit, 140 -> 220 kPa there crept for 1.1 s after the rise phase (docs/cascade/boost_controller.md,
/// "The rise phase")
std::vector<double> experiment_loads() {
  auto loads = BoostCalibrationOptions{}.loads;
  loads.insert(loads.end(), {1.9e-3, 2.1e-3});
  return loads;
}

using Integrator = ConditionalIntegrator<double>;
using Imc = Pid<double, units::si::pressure, units::si::angular_velocity>;
template <class F1, class FBoost, class Comp>
using ThesisCascade = BoostController<F1, FBoost, Comp>;
/// the default cascade with f_turb at the air flow at the requested boost, as f1
template <class Comp, class FBoost = Imc>
using RequestedFlowCascade =
    BoostController<PhysicalSetpoint<double>, FBoost, Comp, WastegateServo<double>, 10, EcuSignals<double>,
                    SpeedLoopStructure::reference_feedforward, CompensatorAirFlow::requested>;
/// the default cascade with f_turb at the measured air flow, as in the thesis
template <class Comp, class FBoost = Imc>
using MeasuredFlowCascade =
    BoostController<PhysicalSetpoint<double>, FBoost, Comp, WastegateServo<double>, 10, EcuSignals<double>,
                    SpeedLoopStructure::reference_feedforward, CompensatorAirFlow::measured>;
/// the thesis' speed loop of Fig. 4.20 as published (feedback only, back-calculation through
/// f_turb, f_turb at the measured air flow)
template <class Comp, class FBoost = Imc>
using FeedbackCascade = BoostController<PhysicalSetpoint<double>, FBoost, Comp, WastegateServo<double>, 10,
                                        EcuSignals<double>, SpeedLoopStructure::feedback, CompensatorAirFlow::measured>;

struct Row {
  std::string name;
  BoostStepResult result;
};

void print_table(const std::vector<Row>& rows, double limit) {
  int width = 32;  // the controller's column: at least 32, wider for a longer name
  for (const auto& r : rows) width = std::max(width, static_cast<int>(r.name.size()));
  std::printf("%-*s %8s %8s %9s %9s %9s %9s %7s %9s\n", width, "controller", "t90 [s]", "t90/lim", "overshoot",
              "settle[s]", "ss [kPa]", "osc", "travel", "N_pk[k/s]");
  for (const auto& r : rows) {
    const auto& m = r.result.metrics;
    std::printf("%-*s %8.3f %8.2f %8.1f%% %9.3f %9.2f %8.1f%% %7.2f %9.2f\n", width, r.name.c_str(), m.rise_time_90,
                m.rise_time_90 / limit, 100 * m.overshoot, m.settling_time - m.rise_time_90, m.steady_state_error / 1e3,
                100 * m.oscillation, m.wastegate_travel, m.turbo_speed_peak / 1e3);
  }
}

/// The boost range a held air mass allows at the experiment's engine speed: per load, the
/// steady states from the shut wastegate to the most open position at which the throttle still
/// reaches the load (plant::load_line on a grid of 0.005, the open end then bisected to 1e-4).
/// A held-air-mass step must lie within one load's range.
int print_held_range(const plant::MeanValueEngine& engine, const BoostStepOptions& o) {
  constexpr int grid = 200;
  std::vector<double> positions;
  for (int i = 0; i <= grid; ++i) positions.push_back(i / static_cast<double>(grid));
  const double w = sim::detail::engine_speed_of(o);
  std::printf("held air mass at %.0f rpm: the boost from the most shut to the most open position that holds it\n",
              o.engine_speed_rpm);
  std::printf("%10s %14s %14s %11s %16s %14s\n", "load [g]", "highest [kPa]", "lowest [kPa]", "width [kPa]",
              "positions", "throttle [%]");
  std::vector<double> loads;  // 0.8 to 1.8 g/rev, and the experiment's own
  for (int k = 8; k <= 18; ++k) loads.push_back(k * 0.1e-3);
  const auto listed = [&](double l) { return std::abs(l - o.air_per_rev) < 1e-9; };
  if (o.air_per_rev > 0 && std::none_of(loads.begin(), loads.end(), listed)) loads.push_back(o.air_per_rev);
  std::sort(loads.begin(), loads.end());
  for (const double load : loads) {
    const auto line = plant::load_line(engine, w, load, positions);
    if (line.empty()) {
      std::printf("%10.2f %14s\n", load * 1e3, "out of reach");
      continue;
    }
    // the open end between the last position that reaches the load and the next
    plant::LoadPoint open = line.back();
    double beyond = open.wastegate + 1.0 / grid;
    for (int k = 0; k < 6 && open.wastegate < 1.0; ++k) {
      const double x = 0.5 * (open.wastegate + beyond);
      if (auto p = plant::steady_state_at_load(engine, w, load, x))
        open = *p;
      else
        beyond = x;
    }
    const auto [lowest, highest] = std::minmax_element(
        line.begin(), line.end(), [](const auto& a, const auto& b) { return a.boost_pressure < b.boost_pressure; });
    const double low = std::min(lowest->boost_pressure, open.boost_pressure), high = highest->boost_pressure;
    // a position inside the range that did not reach the load (or a solve that failed) is a gap
    const bool gaps = line.front().wastegate > 0 ||
                      line.size() != static_cast<std::size_t>(std::lround(line.back().wastegate * grid)) + 1;
    std::printf("%10.2f %14.1f %14.1f %11.1f %7.3f - %6.3f %14.1f%s\n", load * 1e3, high / 1e3, low / 1e3,
                (high - low) / 1e3, line.front().wastegate, open.wastegate, open.throttle,
                gaps ? "  (not every position between reaches it)" : "");
  }
  return 0;
}

/// The compensator f_turb (the physical one if `physical`, else the empirical one) as the experiment calibrates
/// it (over every engine speed and load of `co`), against the engine's steady states at the experiment's
/// engine speed: wide open and at --load, at the calibration's wastegate positions. Its error there is the speed loop's
/// to remove, and where f_turb^-1 at each steady state's own air flow returns nearly the same position for every speed,
/// the path from the virtual speed to the wastegate has almost no gain.
int print_compensator_error(const plant::MeanValueEngine& engine, const BoostStepOptions& o,
                            const BoostCalibrationOptions& co, bool physical) {
  auto cal = calibrate_boost_controller(engine, o.plant.actuator, co);
  if (!cal) {
    std::fprintf(stderr, "boost_step: %s\n", cal.error().message.c_str());
    return 1;
  }
  auto print = [&](const auto& comp, const PositionError& error) {
    std::printf(
        "%s compensator %s, fitted on %zu steady states at %zu engine speeds\n"
        "(position error mean %.3f, max %.3f), against the steady states at %.0f rpm\n",
        physical ? "physical" : "empirical", physical ? "(4.28)-(4.32)" : "(4.33)-(4.35)", cal->compensator_samples,
        co.engine_speeds_rpm.size(), error.mean, error.max, o.engine_speed_rpm);
    std::printf("%10s %9s %10s %10s %11s %14s %10s %16s\n", "load [g]", "position", "p_ic [kPa]", "m [kg/s]",
                "N [rad/s]", "f_turb [rad/s]", "error", "f_turb^-1(N)");
    const plant::EngineInput ambient;
    std::vector<double> loads{0.0};
    if (o.air_per_rev > 0) loads.push_back(o.air_per_rev);
    for (const double load : loads)
      for (const auto& p : plant::load_line(engine, sim::detail::engine_speed_of(o), load, co.positions)) {
        const auto op = compensator_input(physical_compensator_sample(p, ambient));
        const double model = comp.speed(units::Ratio<double>::from_value(p.wastegate), op).value();
        const double back = comp.inverse(units::rad_per_s(p.turbo_speed), op).position.value();
        if (load > 0)
          std::printf("%10.2f", load * 1e3);
        else
          std::printf("%10s", "wide open");
        std::printf(" %9.2f %10.1f %10.4f %11.0f %14.0f %+10.0f %16.3f\n", p.wastegate, p.boost_pressure / 1e3,
                    p.air_flow, p.turbo_speed, model, model - p.turbo_speed, back);
      }
  };
  auto fail = [](const Error& e) {
    std::fprintf(stderr, "boost_step: %s\n", e.message.c_str());
    return 1;
  };
  if (physical) {
    // a compensator here means its fit succeeded (make_compensator returns the fit's error otherwise)
    const auto comp = make_compensator<PhysicalCompensator<double>>(*cal);
    if (!comp) return fail(comp.error());
    print(*comp, cal->physical_compensator_fit->error);
  } else {
    const auto comp = make_compensator<EmpiricalCompensator<double>>(*cal);
    if (!comp) return fail(comp.error());
    print(*comp, cal->compensator_fit.error);
  }
  return 0;
}

/// On stderr, the first run that stepped before the throttle's loop held its air mass.
void warn_unheld_air_mass(const std::vector<Row>& rows, const BoostStepOptions& o) {
  for (const auto& r : rows)
    if (!air_mass_held(r.result, o)) {
      std::fprintf(stderr,
                   "boost_step: warning: %.0f rpm, %.0f -> %.0f kPa, %s: the throttle's loop holds %.2f g/rev at the "
                   "step, not the requested %.2f; the figures measure the throttle's loop as much as the boost "
                   "controller (the first request may be outside the boost range this air mass allows, "
                   "--held-range, or the settling phase too short for the throttle's loop)\n",
                   o.engine_speed_rpm, o.boost_before / 1e3, o.boost_after / 1e3, r.name.c_str(),
                   r.result.air_per_rev_at_step * 1e3, o.air_per_rev * 1e3);
      return;
    }
}

void print_json(const BoostStepOptions& o, double limit, const std::vector<Row>& rows) {
  using examples::json_number;
  std::printf(
      "{\"engine_speed_rpm\": %s, \"air_per_rev_g\": %s, \"boost_from_kpa\": %s, \"boost_to_kpa\": %s, "
      "\"physical_limit_t90_s\": %s, \"controllers\": {",
      json_number(o.engine_speed_rpm).c_str(), json_number(o.air_per_rev * 1e3).c_str(),
      json_number(o.boost_before / 1e3).c_str(), json_number(o.boost_after / 1e3).c_str(), json_number(limit).c_str());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& m = rows[i].result.metrics;
    std::printf(
        "%s\"%s\": {\"t90_s\": %s, \"t90_over_limit\": %s, \"overshoot\": %s, \"settling_after_t90_s\": %s, "
        "\"steady_state_error_kpa\": %s, \"oscillation\": %s, \"wastegate_travel\": %s, "
        "\"turbo_speed_peak_rad_s\": %s}",
        i ? ", " : "", rows[i].name.c_str(), json_number(m.rise_time_90).c_str(),
        json_number(m.rise_time_90 / limit).c_str(), json_number(m.overshoot).c_str(),
        json_number(m.settling_time - m.rise_time_90).c_str(), json_number(m.steady_state_error / 1e3).c_str(),
        json_number(m.oscillation).c_str(), json_number(m.wastegate_travel).c_str(),
        json_number(m.turbo_speed_peak).c_str());
  }
  std::printf("}}\n");
}
struct Experiment {
  std::vector<Row> rows;  ///< the cascades, then the baseline
  BoostStepResult limit;  ///< the physical limit
};

/// Calibrates on the engine model at the experiment's operating point, runs the physical limit,
/// the named cascades (set point, F_boost), optionally the feedback speed loop, and the baseline.
std::optional<Experiment> run_experiment(const plant::MeanValueEngine& engine, const BoostStepOptions& o,
                                         const BoostTuning& tuning, const BaselineTuning& baseline_tuning,
                                         const BoostCalibrationOptions& calibration, bool physical_f_turb,
                                         bool rise_phase,
                                         const std::vector<std::pair<std::string, std::string>>& cascades,
                                         bool feedback_row, bool verbose) {
  BoostCalibrationOptions co = calibration;
  co.identification_rpm = o.engine_speed_rpm;
  co.identification_load = o.air_per_rev;  // 0: wide open, as the experiment
  co.identification_from = o.boost_before;
  co.identification_to = 0.5 * (o.boost_before + o.boost_after);
  co.baseline_load = co.identification_load;
  auto cal = calibrate_boost_controller(engine, o.plant.actuator, co);
  if (!cal) {
    std::fprintf(stderr, "boost_step: %s\n", cal.error().message.c_str());
    return std::nullopt;
  }
  Experiment x;
  const auto& d = cal->dynamics;
  if (verbose) {
    std::printf("calibration on the engine model:\n");
    std::printf("  zero slope (4.16): N_max %.0f rad/s, Pi_max %.3f, exponent %.3f\n",
                cal->zero_slope.parameters.max_map_speed.value(), cal->zero_slope.parameters.max_pressure_ratio,
                cal->zero_slope.parameters.exponent);
    std::printf("  physical set point (4.13): c1 %.4g c2 %.4g c3 %.4g, speed error mean %.1f %% over %s\n",
                cal->physical.parameters.c1, cal->physical.parameters.c2, cal->physical.parameters.c3,
                100 * cal->physical.speed_error.mean,
                cal->physical_samples ? (std::to_string(cal->physical_samples) + " steady states").c_str()
                                      : "the compressor map");
    std::printf("  empirical compensator: %zu steady states, position error mean %.3f, max %.3f\n",
                cal->compensator_samples, cal->compensator_fit.error.mean, cal->compensator_fit.error.max);
    if (physical_f_turb && cal->physical_compensator_fit)
      std::printf("  physical compensator: the same steady states, position error mean %.3f, max %.3f\n",
                  cal->physical_compensator_fit->error.mean, cal->physical_compensator_fit->error.max);
    std::printf(
        "  identified at %.0f rpm, %.2f g/rev: T_t %.3f s (L %.3f s, fit %.1f %%), K_p %.2f Pa/(rad/s), "
        "T_p %.3f s (fit %.1f %%)\n",
        co.identification_rpm, co.identification_load * 1e3, d.speed.model.T, d.speed.model.L, d.speed.fit_percent,
        d.boost.model.K, d.boost.model.T, d.boost.fit_percent);
  }

  // the physical limit, through the same servo; the load line's steady position for the first
  // request is where the search for the position that holds it starts
  const auto line = plant::load_line(engine, sim::detail::engine_speed_of(o), o.air_per_rev, co.positions);
  const double x_before = plant::wastegate_for_boost(line, o.boost_before);
  auto servo = design_wastegate_servo<double>(cal->models().actuator, tuning.servo);
  if (!servo) {
    std::fprintf(stderr, "boost_step: %s\n", servo.error().message.c_str());
    return std::nullopt;
  }
  auto limit = run_physical_limit(engine, *servo, x_before, o);
  if (!limit) {
    std::fprintf(stderr, "boost_step: %s\n", limit.error().message.c_str());
    return std::nullopt;
  }
  x.limit = std::move(*limit);

  auto run_cascade = [&](const std::string& name, auto tag) -> bool {
    using C = typename decltype(tag)::type;
    auto design = make_cascade<C>(*cal, tuning);
    if (!design) {
      std::fprintf(stderr, "boost_step: %s: %s\n", name.c_str(), design.error().message.c_str());
      return false;
    }
    if (verbose && x.rows.empty())
      std::printf("  F_speed (4.42): Kp %.4g, Ti %.3g s, Td %.3g s for L %.3f s; F_boost K_I %.4g rad/s per Pa s\n",
                  design->speed.Kp, design->speed.Ti, design->speed.Td, design->speed_delay,
                  design->boost_integral_gain);
    auto r = run_boost_step(engine, design->controller, o);
    if (!r) {
      std::fprintf(stderr, "boost_step: %s: %s\n", name.c_str(), r.error().message.c_str());
      return false;
    }
    x.rows.push_back({name, std::move(*r)});
    return true;
  };
  // f(std::type_identity<the chosen f_turb>)
  auto with_f_turb = [&](auto f) -> bool {
    return physical_f_turb ? f(std::type_identity<PhysicalCompensator<double>>{})
                           : f(std::type_identity<EmpiricalCompensator<double>>{});
  };
  // f(std::type_identity<F_boost>) for F_boost with the rise phase, or alone (--no-rise-phase)
  auto with_rise = [&](auto f_boost, auto f) -> bool {
    using FB = typename decltype(f_boost)::type;
    return rise_phase ? f(std::type_identity<WithRisePhase<FB>>{}) : f(f_boost);
  };
  // what the cascades' names say of the chosen f_turb and F_boost
  const std::string variant_name =
      std::string(physical_f_turb ? " (physical f_turb)" : "") + (rise_phase ? "" : " (no rise phase)");
  // the named set point and F_boost, with the chosen f_turb
  auto run_named = [&](const std::string& sp, const std::string& fb) -> bool {
    const std::string name = "cascade " + sp + " + " + fb + variant_name;
    if (fb != "integrator" && fb != "imc") {
      std::fprintf(stderr, "boost_step: --boost is integrator or imc\n");
      return false;
    }
    if (sp != "physical" && sp != "map" && sp != "zero-slope") {
      std::fprintf(stderr, "boost_step: --setpoint is physical, map or zero-slope\n");
      return false;
    }
    auto named = [&](auto comp, auto f_boost) {
      using Comp = typename decltype(comp)::type;
      using FB = typename decltype(f_boost)::type;
      if (sp == "physical")
        return run_cascade(name, std::type_identity<ThesisCascade<PhysicalSetpoint<double>, FB, Comp>>{});
      if (sp == "map") return run_cascade(name, std::type_identity<ThesisCascade<MapTable, FB, Comp>>{});
      return run_cascade(name, std::type_identity<ThesisCascade<ZeroSlopeSetpoint<double>, FB, Comp>>{});
    };
    return with_f_turb([&](auto comp) {
      auto with_comp = [&](auto f_boost) { return named(comp, f_boost); };
      return fb == "integrator" ? with_rise(std::type_identity<Integrator>{}, with_comp)
                                : with_rise(std::type_identity<Imc>{}, with_comp);
    });
  };
  for (const auto& [sp, fb] : cascades)
    if (!run_named(sp, fb)) return std::nullopt;
  // the default cascade's variants of --all, with the chosen f_turb
  if (feedback_row && !with_f_turb([&](auto comp) {
        return with_rise(std::type_identity<Imc>{}, [&](auto f_boost) {
          using Comp = typename decltype(comp)::type;
          using FB = typename decltype(f_boost)::type;
          return run_cascade("physical + imc, requested m_c,SP" + variant_name,
                             std::type_identity<RequestedFlowCascade<Comp, FB>>{}) &&
                 run_cascade("physical + imc, measured m_a" + variant_name,
                             std::type_identity<MeasuredFlowCascade<Comp, FB>>{}) &&
                 run_cascade("physical + imc, Fig. 4.20 loop" + variant_name,
                             std::type_identity<FeedbackCascade<Comp, FB>>{});
        });
      }))
    return std::nullopt;

  auto baseline = make_baseline(*cal, baseline_tuning);
  if (!baseline) {
    std::fprintf(stderr, "boost_step: baseline: %s\n", baseline.error().message.c_str());
    return std::nullopt;
  }
  if (verbose) {
    const double w = sim::detail::engine_speed_of(o);
    std::printf(
        "  baseline: table %.3f at %.0f kPa, %.3f at %.0f kPa; path K %.4g Pa, T1 %.3g s, T2 %.3g s (fit %.1f %%); "
        "PID Kp %.4g per kPa, Ti %.3g s, Td %.3g s\n",
        cal->baseline_table(w, o.boost_before), o.boost_before / 1e3, cal->baseline_table(w, o.boost_after),
        o.boost_after / 1e3, d.total.model.K, d.total.model.T1, d.total.model.T2, d.total.fit_percent,
        baseline->pid.Kp * 1e3, baseline->pid.Ti, baseline->pid.Td);
  }
  auto b = run_boost_step(engine, baseline->controller, o);
  if (!b) {
    std::fprintf(stderr, "boost_step: baseline: %s\n", b.error().message.c_str());
    return std::nullopt;
  }
  x.rows.push_back({"baseline (table + PID)", std::move(*b)});
  return x;
}

/// The sweep: one row per experiment and controller, to `path` and to stdout.
int run_sweep(const plant::MeanValueEngine& engine, const BoostStepOptions& base, const BoostTuning& tuning,
              const BaselineTuning& baseline_tuning, const BoostCalibrationOptions& calibration, bool physical_f_turb,
              bool rise_phase, const std::string& path) {
  struct Step {
    double rpm, load, from, to;
  };
  std::vector<Step> steps;
  // 40, 60 and 80 kPa inside what the engine reaches wide open: at 2000 rpm the shut wastegate
  // gives 213 kPa, so the 80 kPa step starts at 110 kPa and ends short of the seat
  for (const auto& [from, to] : {std::pair{120e3, 160e3}, {120e3, 180e3}, {110e3, 190e3}})
    steps.push_back({2000.0, 0.0, from, to});
  for (double dp : {40e3, 60e3, 80e3}) steps.push_back({3000.0, 0.0, 120e3, 120e3 + dp});
  steps.push_back({3000.0, 1.59e-3, 170e3, 210e3});
  const std::vector<std::pair<std::string, std::string>> cascades{
      {"physical", "imc"}, {"map", "imc"}, {"zero-slope", "imc"}};
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "boost_step: cannot write %s\n", path.c_str());
    return 1;
  }
  const char* header =
      "engine_speed_rpm,air_per_rev_g,boost_from_kpa,boost_to_kpa,controller,limit_t90_s,t90_s,t90_over_limit,"
      "overshoot,settling_after_t90_s,steady_state_error_kpa,oscillation,wastegate_travel,turbo_speed_peak_rad_s\n";
  std::fputs(header, f);
  std::fputs(header, stdout);
  for (const auto& s : steps) {
    BoostStepOptions o = base;
    o.engine_speed_rpm = s.rpm;
    o.air_per_rev = s.load;
    o.boost_before = s.from;
    o.boost_after = s.to;
    auto x = run_experiment(engine, o, tuning, baseline_tuning, calibration, physical_f_turb, rise_phase, cascades,
                            false, false);
    if (!x) {
      std::fclose(f);
      return 1;
    }
    const double limit_t90 = x->limit.metrics.rise_time_90;
    warn_unheld_air_mass(x->rows, o);
    for (const auto& r : x->rows) {
      const auto& m = r.result.metrics;
      char line[512];
      // the fractions and the settling time with more digits than a table shows, so that a table
      // printed from this file (scripts/sweep_table.py) rounds once
      std::snprintf(line, sizeof line, "%.0f,%.2f,%.0f,%.0f,%s,%.3f,%.3f,%.2f,%.6f,%.6f,%.2f,%.6f,%.2f,%.0f\n", s.rpm,
                    s.load * 1e3, s.from / 1e3, s.to / 1e3, r.name.c_str(), limit_t90, m.rise_time_90,
                    m.rise_time_90 / limit_t90, m.overshoot, m.settling_time - m.rise_time_90,
                    m.steady_state_error / 1e3, m.oscillation, m.wastegate_travel, m.turbo_speed_peak);
      std::fputs(line, f);
      std::fputs(line, stdout);
    }
  }
  std::fclose(f);
  std::printf("\nwrote %s\n", path.c_str());
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  BoostStepOptions o;
  o.engine_speed_rpm = 3000;
  o.air_per_rev = 1.59e-3;
  o.boost_before = 170e3;
  o.boost_after = 210e3;
  std::string out = ".", setpoint = "physical", boost = "imc";
  bool json = false, all = false, sweep = false, held_range = false, compensator_error = false, physical_f_turb = false;
  bool rise_phase = true;
  BoostTuning tuning;
  std::optional<double> tc_boost;  // --tc-boost; else the tuning's of the chosen F_boost
  BaselineTuning baseline_tuning;
  BoostCalibrationOptions calibration;  // the set point's data and the steady states' loads; the rest per step
  calibration.physical_setpoint_data = PhysicalSetpointData::engine_steady_states;
  calibration.loads = experiment_loads();
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has = i + 1 < argc;
    if (a == "--json")
      json = true;
    else if (a == "--all")
      all = true;
    else if (a == "--held-range")
      held_range = true;
    else if (a == "--compensator-error")
      compensator_error = true;
    else if (a == "--sweep")
      sweep = true;
    else if (a == "--rpm" && has)
      o.engine_speed_rpm = std::atof(argv[++i]);
    else if (a == "--load" && has)
      o.air_per_rev = std::atof(argv[++i]) * 1e-3;
    else if (a == "--from" && has)
      o.boost_before = std::atof(argv[++i]) * 1e3;
    else if (a == "--to" && has)
      o.boost_after = std::atof(argv[++i]) * 1e3;
    else if (a == "--setpoint" && has)
      setpoint = argv[++i];
    else if (a == "--boost" && has)
      boost = argv[++i];
    else if (a == "--out" && has)
      out = argv[++i];
    else if (a == "--tc-speed" && has)
      tuning.speed_time_constant = units::seconds(std::atof(argv[++i]));
    else if (a == "--tc-boost" && has)
      tc_boost = std::atof(argv[++i]);
    else if (a == "--kb" && has)
      tuning.speed_back_calculation = std::atof(argv[++i]);
    else if (a == "--throttle-kp" && has)
      o.throttle.Kp = std::atof(argv[++i]);
    else if (a == "--throttle-ti" && has)
      o.throttle.Ti = std::atof(argv[++i]);
    else if (a == "--band" && has)
      tuning.inner_band = units::rad_per_s(std::atof(argv[++i]));
    else if (a == "--rise-phase" || a == "--no-rise-phase")
      rise_phase = a == "--rise-phase";
    else if (a == "--rise-horizon" && has)
      tuning.rise_horizon = units::seconds(std::atof(argv[++i]));
    else if (a == "--rise-threshold" && has)
      tuning.rise_threshold = units::kPa(std::atof(argv[++i]));
    else if (a == "--pi" && has)
      tuning.speed_derivative = std::atoi(argv[++i]) == 0;
    else if (a == "--setpoint-data" && has) {
      const std::string v = argv[++i];
      if (v != "engine" && v != "map") {
        std::fprintf(stderr, "boost_step: --setpoint-data is engine or map\n");
        return 2;
      }
      calibration.physical_setpoint_data =
          v == "map" ? PhysicalSetpointData::compressor_map : PhysicalSetpointData::engine_steady_states;
    } else if (a == "--compensator" && has) {
      const std::string v = argv[++i];
      if (v != "empirical" && v != "physical") {
        std::fprintf(stderr, "boost_step: --compensator is empirical or physical\n");
        return 2;
      }
      physical_f_turb = v == "physical";
    } else if (a == "--calibration-loads" && has) {
      calibration.loads.clear();
      std::string list = argv[++i];
      for (std::size_t at = 0; at <= list.size();) {
        const std::size_t comma = std::min(list.find(',', at), list.size());
        // the load in g/rev read as kg/rev ("1.7" as "1.7e-3"), so that it is the same double as the
        // literal 1.7e-3 of BoostCalibrationOptions
        const std::string kg = list.substr(at, comma - at) + "e-3";
        char* end = nullptr;
        const double load = std::strtod(kg.c_str(), &end);
        if (comma == at || end != kg.c_str() + kg.size() || !(load > 0) || !std::isfinite(load)) {
          std::fprintf(stderr,
                       "boost_step: --calibration-loads is a comma-separated list of positive loads in g/rev\n");
          return 2;
        }
        calibration.loads.push_back(load);
        at = comma + 1;
      }
    } else if (a == "--tc-baseline" && has)
      baseline_tuning.closed_loop_time_constant = units::seconds(std::atof(argv[++i]));
    else {
      std::fprintf(stderr, "boost_step: unknown or incomplete option %s\n", a.c_str());
      return 2;
    }
  }
  tuning.boost_time_constant =
      tc_boost ? units::seconds(*tc_boost) : (rise_phase ? rise_phase_tuning() : BoostTuning{}).boost_time_constant;
  if (sweep && (json || all)) {
    std::fprintf(stderr, "boost_step: --sweep writes its own rows as CSV; --json and --all do not apply to it\n");
    return 2;
  }
  if ((held_range || compensator_error) && (sweep || json || all || (held_range && compensator_error))) {
    std::fprintf(stderr,
                 "boost_step: --held-range and --compensator-error print their own tables; --sweep, --json, --all and "
                 "each other do not apply to them\n");
    return 2;
  }
  if ((held_range || compensator_error) && !(o.engine_speed_rpm > 0 && std::isfinite(o.engine_speed_rpm))) {
    std::fprintf(stderr, "boost_step: --held-range and --compensator-error need a positive --rpm\n");
    return 2;
  }
  const plant::MeanValueEngine engine;
  if (held_range) return print_held_range(engine, o);
  if (compensator_error) return print_compensator_error(engine, o, calibration, physical_f_turb);
  if (sweep)
    return run_sweep(engine, o, tuning, baseline_tuning, calibration, physical_f_turb, rise_phase,
                     out + "/boost_sweep.csv");
  std::vector<std::pair<std::string, std::string>> cascades{{setpoint, boost}};
  if (all)
    for (const char* sp : {"physical", "map", "zero-slope"})
      for (const char* fb : {"integrator", "imc"})
        if (sp != setpoint || fb != boost) cascades.emplace_back(sp, fb);
  auto x = run_experiment(engine, o, tuning, baseline_tuning, calibration, physical_f_turb, rise_phase, cascades, all,
                          !json);
  if (!x) return 1;
  const auto& rows = x->rows;
  const auto& limit = x->limit;
  const double t_limit = limit.metrics.rise_time_90;

  if (json) {
    print_json(o, t_limit, rows);
  } else {
    std::printf("\nboost step %.0f -> %.0f kPa at %.0f rpm, %.2f g/rev; physical limit (wastegate shut): t90 %.3f s\n",
                o.boost_before / 1e3, o.boost_after / 1e3, o.engine_speed_rpm, o.air_per_rev * 1e3, t_limit);
    print_table(rows, t_limit);
  }
  warn_unheld_air_mass(rows, o);

  const std::string stem = out + "/boost_step";
  if (!rows.front().result.trace.write_csv(stem + ".csv") ||
      !rows.back().result.trace.write_csv(stem + "_baseline.csv") || !limit.trace.write_csv(stem + "_limit.csv")) {
    std::fprintf(stderr, "boost_step: cannot write %s.csv\n", stem.c_str());
    return 1;
  }
  const double t0 = rows.front().result.step_time - 0.5;
  const std::string xr = "set xrange [" + std::to_string(t0) + ":" + std::to_string(t0 + o.after + 0.5) + "]\n";
  const bool png = examples::plot(
      stem + ".gp",
      "set terminal pngcairo size 1000,900\nset output '" + stem + ".png'\nset datafile separator ','\nset grid\n" +
          xr +
          "set multiplot layout 3,1\nset xlabel 't [s]'\n"
          "plot '" +
          stem + ".csv' using 1:($2/1000) with lines title 'boost, cascade [kPa]', '" + stem +
          "_baseline.csv' using 1:($2/1000) with lines title 'boost, baseline', '" + stem +
          "_limit.csv' using 1:($2/1000) with lines dt 2 title 'wastegate shut', '" + stem +
          ".csv' using 1:($3/1000) with lines title 'request'\n"
          "plot '" +
          stem +
          ".csv' using 1:4 with lines title 'turbo speed, cascade [rad/s]', '' using 1:5 with lines title 'its "
          "reference', '" +
          stem +
          "_baseline.csv' using 1:4 with lines title 'turbo speed, baseline'\n"
          "plot '" +
          stem +
          ".csv' using 1:6 with lines title 'wastegate, cascade', '' using 1:7 with lines title 'its request', '" +
          stem + "_baseline.csv' using 1:6 with lines title 'wastegate, baseline'\nunset multiplot\n");
  if (!json)
    std::printf("\nwrote %s.csv, %s_baseline.csv, %s_limit.csv%s\n", stem.c_str(), stem.c_str(), stem.c_str(),
                png ? (" and " + stem + ".png").c_str() : "");
  return 0;
}

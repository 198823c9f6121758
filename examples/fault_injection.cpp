// Fault injection on the engine model: the boost step of boost_step (3000 rpm, 1.59 g/rev,
// 170 -> 210 kPa, sensor noise and pulsations on) with the supervised cascade
// (safety/supervised_boost_controller.hpp) and, 1.5 s after the step, one fault per experiment
// (sim/fault_injection.hpp). Prints one row per experiment: what the supervisor reported, the
// time to detect and to react, the largest boost pressure, its largest excess over and shortfall
// under the fault-free run (the excursion the fault causes) and the largest turbo speed, against the
// configured overboost limit and the turbo's speed limit. Exits 1 if any experiment overspeeds
// the turbo or overboosts beyond the limit, or raises a status bit before its injection (a false
// alarm). Two experiments with another calibration follow the table's faults, to show a
// protection at work: overspeed_limit_15000, no fault but the hard overspeed limit calibrated at
// 15 000 rad/s, below the speed the request needs; wastegate_sticking_default_band, the sticking
// valve with the default tracking band, where the motor's I2t budget finds it.
// Writes fault_<name>.csv and fault_<name>.png for each and fault_injection.csv (the table).
//
//   fault_injection [--only NAME] [--json] [--out DIR]

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "report.hpp"
#include "supervised_setup.hpp"

namespace {
using namespace spool;
using namespace spool::sim;

bool plot(const std::string& stem, const FaultExperimentResult& r, const char* title, double after) {
  const std::string xr = "set xrange [" + std::to_string(r.fault_time - 1.0) + ":" + std::to_string(r.fault_time + after) + "]\n";
  return examples::plot(
      stem + ".gp",
      "set terminal pngcairo size 1000,1000 noenhanced\nset output '" + stem + ".png'\nset datafile separator ','\nset grid\n" + xr +
          "set multiplot layout 4,1 title '" + title + "'\nset xlabel 't [s]'\n"
          "set arrow 1 from " + std::to_string(r.fault_time) + ", graph 0 to " + std::to_string(r.fault_time) + ", graph 1 nohead dt 3\n"
          "plot '" + stem + ".csv' using 1:($2/1000) with lines title 'boost [kPa]', '' using 1:($13/1000) with lines title 'as read', "
          "'' using 1:($3/1000) with lines title 'request'\n"
          "plot '" + stem + ".csv' using 1:4 with lines title 'turbo speed [rad/s]', '' using 1:12 with lines title 'as read', "
          "'' using 1:5 with lines title 'reference'\n"
          "plot '" + stem + ".csv' using 1:6 with lines title 'wastegate', '' using 1:7 with lines title 'its request'\n"
          "set yrange [-0.5:3.5]\nset ytics ('cascade' 0, 'boost feedback' 1, 'feed-forward' 2, 'safe' 3)\n"
          "plot '" + stem + ".csv' using 1:(int($11) & 262144 ? 3 : int($11) & 131072 ? 2 : int($11) & 65536 ? 1 : 0) with steps title 'who drives'\n"
          "unset multiplot\n");
}
}  // namespace

int main(int argc, char** argv) {
  std::string out = ".", only;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--json") json = true;
    else if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--only" && i + 1 < argc) only = argv[++i];
    else {
      std::fprintf(stderr, "usage: fault_injection [--only NAME] [--json] [--out DIR]\n");
      return 2;
    }
  }
  const plant::MeanValueEngine engine;
  FaultExperimentOptions x;
  x.step = examples::experiment_step();
  x.step.after = 4.5;
  x.fault_at = 1.5;
  x.request_above_limit = 245e3;
  // calibrated once: the experiments with another supervisor calibration share the cascade
  const auto cascade = examples::design_experiment_cascade(engine, x.step, "fault_injection");
  if (!cascade) return 1;
  const SupervisorOptions so = examples::experiment_supervisor(engine);
  const auto supervised = examples::supervise(*cascade, so, "fault_injection");
  if (!supervised) return 1;
  const double speed_limit = engine.parameters().turbo_speed_limit;

  const InjectedFault faults[] = {InjectedFault::none,          InjectedFault::turbo_speed_dropout, InjectedFault::turbo_speed_stuck,
                                  InjectedFault::turbo_speed_noise, InjectedFault::turbo_speed_low, InjectedFault::boost_open_circuit,
                                  InjectedFault::boost_low,     InjectedFault::position_open_circuit, InjectedFault::motor_open_circuit,
                                  InjectedFault::wastegate_seized, InjectedFault::wastegate_sticking, InjectedFault::request_above_limit};
  struct Row {
    std::string name;
    FaultExperimentResult r;
  };
  std::vector<Row> rows;
  auto run = [&](const std::string& name, const examples::Supervised& controller, const FaultExperimentOptions& options,
                 double plotted_after = 3.0) {
    auto r = run_fault_experiment(engine, controller, options);
    if (!r) {
      std::fprintf(stderr, "fault_injection: %s\n", r.error().message.c_str());
      return false;
    }
    const std::string stem = out + "/fault_" + name;
    if (!r->trace.write_csv(stem + ".csv")) {
      std::fprintf(stderr, "fault_injection: cannot write %s.csv\n", stem.c_str());
      return false;
    }
    plot(stem, *r, name.c_str(), plotted_after);
    rows.push_back({name, std::move(*r)});
    return true;
  };
  for (auto f : faults) {
    if (!only.empty() && only != name_of(f)) continue;
    x.fault = f;
    if (!run(name_of(f), *supervised, x)) return 1;
  }
  // the hard overspeed limit at work: no fault, the limit calibrated below the speed the 210 kPa
  // request needs (about 15 300 rad/s), the cascade's ceiling as designed; from the step on
  if (only.empty() || only == "overspeed_limit_15000") {
    SupervisorOptions low = so;
    low.overspeed_limit = units::rad_per_s(15000.0);
    const auto limited = examples::supervise(*cascade, low, "fault_injection");
    if (!limited) return 1;
    FaultExperimentOptions lx = x;
    lx.fault = InjectedFault::none;
    lx.fault_at = 0.0;
    if (!run("overspeed_limit_15000", *limited, lx)) return 1;
  }
  // the I2t budget at work: the sticking valve with the supervisor's default tracking band
  // (0.15), which the valve's standing error (0.08) stays inside, for 16 s after the step
  if (only.empty() || only == "wastegate_sticking_default_band") {
    SupervisorOptions wide = so;
    wide.tracking_band = SupervisorOptions{}.tracking_band;
    const auto controller = examples::supervise(*cascade, wide, "fault_injection");
    if (!controller) return 1;
    FaultExperimentOptions lx = x;
    lx.fault = InjectedFault::wastegate_sticking;
    lx.step.after = 16.0;
    if (!run("wastegate_sticking_default_band", *controller, lx, 14.0)) return 1;
  }
  if (rows.empty()) {
    std::fprintf(stderr, "fault_injection: no experiment is called %s\n", only.c_str());
    return 2;
  }

  // the boost excursion a fault causes, against the fault-free run after it: the largest excess
  // (towards overboost) and the largest shortfall (torque lost)
  std::vector<double> excess(rows.size(), NAN), shortfall(rows.size(), NAN);
  if (rows.front().name == name_of(InjectedFault::none)) {
    const auto ref = rows.front().r.trace.column("boost");
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto& r = rows[i].r;
      const auto t = r.trace.column("t"), p = r.trace.column("boost");
      excess[i] = shortfall[i] = 0;
      for (std::size_t k = 0; k < p.size() && k < ref.size(); ++k)
        if (t[k] >= r.fault_time) {
          excess[i] = std::max(excess[i], p[k] - ref[k]);
          shortfall[i] = std::max(shortfall[i], ref[k] - p[k]);
        }
    }
  }
  const double overboost = so.overboost_limit.value();
  bool safe = true;
  bool quiet = true;  // no status bit before any injection: no false alarm
  for (const auto& row : rows) {
    safe = safe && row.r.turbo_speed_peak <= speed_limit && row.r.boost_peak <= overboost;
    quiet = quiet && row.r.status_before == 0;
  }
  std::FILE* csv = std::fopen((out + "/fault_injection.csv").c_str(), "w");
  if (!csv) {
    std::fprintf(stderr, "fault_injection: cannot write %s/fault_injection.csv\n", out.c_str());
    return 1;
  }
  std::fprintf(csv, "fault,status,false_alarms_before,detect_s,react_s,boost_peak_kpa,boost_excess_kpa,boost_shortfall_kpa,turbo_speed_peak_rad_s\n");
  if (json) std::printf("{\"turbo_speed_limit_rad_s\": %s, \"overboost_limit_kpa\": %s, \"experiments\": {",
                        examples::json_number(speed_limit).c_str(), examples::json_number(overboost / 1e3).c_str());
  else {
    std::printf("boost step %.0f -> %.0f kPa at %.0f rpm, %.2f g/rev; fault %.1f s after the step; turbo limit %.0f rad/s, overboost limit %.0f kPa\n",
                x.step.boost_before / 1e3, x.step.boost_after / 1e3, x.step.engine_speed_rpm, x.step.air_per_rev * 1e3, x.fault_at, speed_limit,
                overboost / 1e3);
    std::printf("%-22s %-44s %8s %8s %9s %9s %9s %8s %s\n", "fault", "status after it", "detect", "react", "p_pk", "excess",
                "shortfall", "N_pk", "false alarms before");
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i].r;
    const char* name = rows[i].name.c_str();
    std::fprintf(csv, "%s,%s,%s,%.4f,%.4f,%.2f,%.2f,%.2f,%.1f\n", name, examples::status_names(r.status_seen).c_str(), examples::status_names(r.status_before).c_str(),
                 r.detection_time, r.reaction_time, r.boost_peak / 1e3, excess[i] / 1e3, shortfall[i] / 1e3, r.turbo_speed_peak);
    if (json)
      std::printf("%s\"%s\": {\"status\": \"%s\", \"false_alarms_before\": \"%s\", \"detect_s\": %s, \"react_s\": %s, \"boost_peak_kpa\": %s, "
                  "\"boost_excess_kpa\": %s, \"boost_shortfall_kpa\": %s, \"turbo_speed_peak_rad_s\": %s}",
                  i ? ", " : "", name, examples::status_names(r.status_seen).c_str(), examples::status_names(r.status_before).c_str(),
                  examples::json_number(r.detection_time).c_str(), examples::json_number(r.reaction_time).c_str(),
                  examples::json_number(r.boost_peak / 1e3).c_str(), examples::json_number(excess[i] / 1e3).c_str(),
                  examples::json_number(shortfall[i] / 1e3).c_str(),
                  examples::json_number(r.turbo_speed_peak).c_str());
    else
      std::printf("%-22s %-44s %7.3fs %7.3fs %6.1fkPa %6.1fkPa %6.1fkPa %8.0f %s\n", name, examples::status_names(r.status_seen).c_str(),
                  r.detection_time, r.reaction_time, r.boost_peak / 1e3, excess[i] / 1e3, shortfall[i] / 1e3, r.turbo_speed_peak,
                  examples::status_names(r.status_before).c_str());
  }
  std::fclose(csv);
  if (json) std::printf("}, \"safe\": %s, \"false_alarms\": %s}\n", safe ? "true" : "false", quiet ? "false" : "true");
  else std::printf("%s\n%s\nwrote %s/fault_injection.csv and fault_<name>.csv/.png\n",
                   safe ? "no turbo overspeed, no overboost beyond the limit" : "UNSAFE: an overspeed or an overboost beyond the limit",
                   quiet ? "no false alarm before any injection" : "FALSE ALARM: a status bit before an injection", out.c_str());
  return safe && quiet ? 0 : 1;
}

// Monte Carlo robustness study on the engine model: the supervised cascade, designed once on the
// nominal engine (supervised_setup.hpp), runs boost_step's step (3000 rpm, 1.59 g/rev, 170 ->
// 210 kPa) on plants whose turbine flow (k0), shaft inertia, actuator gain, intake-side and
// exhaust-side volumes are each scaled by an independent factor drawn uniformly from
// [0.8, 1.2], with three times the default noise on every sensor. Per run: rise time, overshoot,
// settling time, steady-state error, the swing over the last second, whether the target is out
// of the plant's reach (the wastegate shut below it), and every status bit the supervisor raised
// after the servo's search (false alarms); a plant on which the servo's start-up search does
// not finish is reported and counted as a failure. Prints the distribution, writes
// monte_carlo.csv (one row per run) and monte_carlo.png (the overshoot histogram). Exits 1 when a
// run is unstable (a swing wider than 5 % of the step), raises a status bit (every plant is
// healthy: a false alarm) or its search fails, or fewer than 95 % of the runs overshoot by at
// most 10 %.
//
//   monte_carlo [--runs 200] [--seed 1] [--out DIR]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "report.hpp"
#include "supervised_setup.hpp"

namespace {
using namespace spool;
using namespace spool::sim;

struct Run {
  double k0, inertia, actuator_gain, intake_volumes, exhaust_volumes;
  BoostStepMetrics m;
  std::uint32_t status;
  bool failed = false;        ///< the servo was not running at the step
  bool out_of_reach = false;  ///< the run ends with the wastegate shut below the target
  double swing = NAN;         ///< detrended_swing()
};

/// Half the peak-to-peak of p_ic about its least-squares line over the last second, as a
/// fraction of the step: a swing, not the creep of a slow approach.
double detrended_swing(const Trace& tr, double step) {
  const auto t = tr.column("t"), p = tr.column("boost");
  std::vector<double> x, y;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t.back() - 1.0) {
      x.push_back(t[i]);
      y.push_back(p[i]);
    }
  const double n = static_cast<double>(x.size());
  if (n < 2) return NAN;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx), a = (sy - b * sx) / n;
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < x.size(); ++i) {
    lo = std::min(lo, y[i] - a - b * x[i]);
    hi = std::max(hi, y[i] - a - b * x[i]);
  }
  return 0.5 * (hi - lo) / std::abs(step);
}

/// The wastegate held shut (mean below 1 % over the last 0.5 s) and the boost below the target
/// there: this plant cannot reach the request; its settling and steady-state error are physics.
bool out_of_reach(const Trace& tr, double target) {
  const auto t = tr.column("t"), x = tr.column("wastegate"), p = tr.column("boost");
  double sx = 0, sp = 0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t.back() - 0.5) {
      sx += x[i];
      sp += p[i];
      ++n;
    }
  return n > 0 && sx / n < 0.01 && sp / n < target;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] + f * (v[i + 1] - v[i]) : v[i];
}
}  // namespace

int main(int argc, char** argv) {
  int runs = 200;
  unsigned seed = 1;
  std::string out = ".";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) runs = std::atoi(argv[++i]);
    else if (a == "--seed" && i + 1 < argc) seed = static_cast<unsigned>(std::strtoul(argv[++i], nullptr, 10));
    else if (a == "--out" && i + 1 < argc) out = argv[++i];
    else {
      std::fprintf(stderr, "usage: monte_carlo [--runs 200] [--seed 1] [--out DIR]\n");
      return 2;
    }
  }
  if (runs < 1 || runs > 100000) {
    std::fprintf(stderr, "monte_carlo: --runs must lie in [1, 100000]\n");
    return 2;
  }
  const plant::MeanValueEngine nominal;
  const BoostStepOptions step = examples::experiment_step();
  const auto controller = examples::design_experiment_controller(nominal, step, "monte_carlo");
  if (!controller) return 1;

  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> factor(0.8, 1.2);
  std::vector<Run> results;
  for (int i = 0; i < runs; ++i) {
    Run r{factor(gen), factor(gen), factor(gen), factor(gen), factor(gen), {}, 0, false};
    auto p = nominal.parameters();
    p.turbine_k0 *= r.k0;
    p.turbo_inertia *= r.inertia;
    for (double* v : {&p.v_compressor, &p.v_intercooler, &p.v_intake}) *v *= r.intake_volumes;
    for (double* v : {&p.v_exhaust_manifold, &p.v_exhaust_system}) *v *= r.exhaust_volumes;
    FaultExperimentOptions x;
    x.step = step;
    x.step.plant.actuator.gain *= r.actuator_gain;
    auto& s = x.step.plant.sensors;
    for (auto* sensor : {&s.wastegate_position, &s.turbo_speed, &s.air_flow, &s.ambient_pressure, &s.ambient_temperature, &s.boost_pressure,
                         &s.intake_pressure})
      sensor->noise *= 3.0;
    x.step.plant.seed = 1000u + static_cast<unsigned>(i);
    x.fault = InjectedFault::none;
    x.fault_at = x.step.after;  // no fault: the plain step, with the supervisor's status recorded
    const plant::MeanValueEngine engine(p);
    auto res = run_fault_experiment(engine, *controller, x);
    if (!res) {  // the servo not running at the step (its search failed, or a monitor tripped it): counted, and reported
      std::printf("run %d (k0 x%.3f, inertia x%.3f, actuator gain x%.3f, volumes x%.3f / x%.3f): %s\n", i, r.k0, r.inertia,
                  r.actuator_gain, r.intake_volumes, r.exhaust_volumes, res.error().message.c_str());
      r.failed = true;
      results.push_back(r);
      continue;
    }
    r.m = boost_step_metrics(res->trace, res->step_time, step.boost_before, step.boost_after);
    r.status = res->status_before;
    r.out_of_reach = out_of_reach(res->trace, step.boost_after);
    r.swing = detrended_swing(res->trace, step.boost_after - step.boost_before);
    // a run that swings or ends far off its target: its trace beside the table
    if ((r.swing > 0.05 || (!r.out_of_reach && r.m.steady_state_error > 10e3)) &&
        !res->trace.write_csv(out + "/monte_carlo_run_" + std::to_string(i) + ".csv"))
      std::fprintf(stderr, "monte_carlo: cannot write the trace of run %d\n", i);
    results.push_back(r);
  }

  std::vector<double> overshoot, t90, settle, sse, oscillation;
  int within = 0, unstable = 0, unsettled = 0, alarms = 0, unreachable = 0;
  std::uint32_t seen = 0;
  std::FILE* csv = std::fopen((out + "/monte_carlo.csv").c_str(), "w");
  if (!csv) {
    std::fprintf(stderr, "monte_carlo: cannot write %s/monte_carlo.csv\n", out.c_str());
    return 1;
  }
  std::fprintf(csv, "run,turbine_k0,inertia,actuator_gain,intake_volumes,exhaust_volumes,t90_s,overshoot,settling_after_t90_s,"
                    "steady_state_error_kpa,oscillation,swing,out_of_reach,status\n");
  int failed = 0;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    if (r.failed) {
      ++failed;
      std::fprintf(csv, "%zu,%.4f,%.4f,%.4f,%.4f,%.4f,,,,,,,,servo-not-running\n", i, r.k0, r.inertia, r.actuator_gain, r.intake_volumes,
                   r.exhaust_volumes);
      continue;
    }
    std::fprintf(csv, "%zu,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.5f,%.4f,%.3f,%.5f,%.5f,%d,%s\n", i, r.k0, r.inertia, r.actuator_gain,
                 r.intake_volumes, r.exhaust_volumes, r.m.rise_time_90, r.m.overshoot, r.m.settling_time - r.m.rise_time_90,
                 r.m.steady_state_error / 1e3, r.m.oscillation, r.swing, r.out_of_reach ? 1 : 0, examples::status_names(r.status).c_str());
    alarms += r.status != 0;
    seen |= r.status;
    overshoot.push_back(r.m.overshoot);
    oscillation.push_back(r.swing);
    within += r.m.overshoot <= 0.10;
    // instability: a swing about the trend of the last second wider than 5 % of the step either
    // way (BoostStepMetrics::oscillation counts the creep of a slow approach as swing, and its 2 %
    // is within what three times the sensor noise moves the loop)
    unstable += r.swing > 0.05;
    if (r.out_of_reach) {
      ++unreachable;
      continue;
    }
    t90.push_back(r.m.rise_time_90);
    if (std::isfinite(r.m.settling_time)) settle.push_back(r.m.settling_time - r.m.rise_time_90);
    else ++unsettled;
    sse.push_back(r.m.steady_state_error);
  }
  std::fclose(csv);
  const double n = static_cast<double>(results.size());
  std::printf("%d runs, seed %u: turbine k0, inertia, actuator gain, intake and exhaust volumes each x U(0.8, 1.2), sensor noise x 3\n",
              runs, seed);
  std::printf("%-28s %8s %8s %8s %8s %8s\n", "", "min", "p50", "p95", "max", "mean");
  auto row = [](const char* name, std::vector<double> v, double scale) {
    std::erase_if(v, [](double x) { return !std::isfinite(x); });  // a run that never reached 90 %
    double sum = 0;
    for (double x : v) sum += x;
    std::printf("%-28s %8.3f %8.3f %8.3f %8.3f %8.3f\n", name, scale * percentile(v, 0), scale * percentile(v, 0.5),
                scale * percentile(v, 0.95), scale * percentile(v, 1), v.empty() ? NAN : scale * sum / static_cast<double>(v.size()));
  };
  row("overshoot [%]", overshoot, 100);
  row("swing about trend [% step]", oscillation, 100);
  std::printf("of the runs that reach the target (%d; %d end with the wastegate shut below it: out of this plant's reach):\n",
              static_cast<int>(t90.size()), unreachable);
  row("t90 [s]", t90, 1);
  row("settling after t90 [s]", settle, 1);
  row("steady-state error [kPa]", sse, 1e-3);
  std::printf("overshoot <= 10 %%: %d of %d (%.1f %%); unstable (swing > 5 %% of the step): %d; not settled within 2 %%: %d; "
              "servo not running at the step: %d\n",
              within, runs, 100.0 * within / n, unstable, unsettled, failed);
  std::printf("runs with a status bit after the search: %d (%s)\n", alarms, examples::status_names(seen).c_str());

  examples::plot(out + "/monte_carlo.gp",
                 "set terminal pngcairo size 900,500 noenhanced\nset output '" + out + "/monte_carlo.png'\nset datafile separator ','\n"
                 "set grid\nset xlabel 'overshoot [%]'\nset ylabel 'runs'\nset boxwidth 0.5\nset style fill solid 0.5\n"
                 "plot '" + out + "/monte_carlo.csv' every ::1 using (0.5*floor(200*$8)+0.25):(1) smooth frequency with boxes title '" +
                 std::to_string(runs) + " runs'\n");
  std::printf("wrote %s/monte_carlo.csv%s\n", out.c_str(), std::system("command -v gnuplot >/dev/null 2>&1") == 0 ? " and monte_carlo.png" : "");
  // every plant is healthy: a status bit is a false alarm
  const bool ok = unstable == 0 && failed == 0 && alarms == 0 && within >= 0.95 * n;
  std::printf("%s\n", ok ? "no instability, no false alarm, overshoot at most 10 % in at least 95 % of runs" : "FAILED: see the figures above");
  return ok ? 0 : 1;
}

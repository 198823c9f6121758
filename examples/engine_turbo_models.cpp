// The VEP4 engine with other turbo models. refit_turbo_models() fits the extended ellipse
// (3.12)-(3.18), the restriction turbine (3.24)-(3.25) and the linear-enthalpy efficiency
// (3.35)-(3.37) to the maps the engine's own models draw (basic ellipse, square root, blade
// speed ratio). Three engines are then built, each with a one-line change of type:
//
//   vep4      BasicMeanValueEngine<>                                  (MeanValueEngine)
//   flows     <ExtendedEllipseCompressor, RestrictionTurbine, BsrTurbineEfficiency>
//   all       <ExtendedEllipseCompressor, RestrictionTurbine, LinearEnthalpyTurbineEfficiency<13>>
//
// For each engine the program prints the fits' errors and the steady states at 1500-5000 rpm,
// throttle 30 % and wide open, wastegate open and at 30 %. A row gives the boost pressure, the
// turbo speed and the air per revolution of each engine, and the other two engines' deviation
// from vep4. Then the time constant from wastegate to turbo speed (T_t of (5.1)) of a
// wastegate step at 3000 rpm, wide open throttle, 0.3 -> 0.25, for each engine.
// Writes engine_turbo_models.csv.
//
//   engine_turbo_models [--out DIR]
#include <spool/ident/process_models.hpp>
#include <spool/plant/engine/engine_experiments.hpp>
#include <spool/plant/engine/refit_turbo_models.hpp>
#include <spool/plant/engine/steady_state.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include "report.hpp"

namespace {
using namespace spool;
using namespace spool::plant;

using FlowsEngine = BasicMeanValueEngine<ExtendedEllipseCompressor<double>, RestrictionTurbine<double>, BsrTurbineEfficiency<double>>;
using AllEngine = BasicMeanValueEngine<ExtendedEllipseCompressor<double>, RestrictionTurbine<double>,
                                       LinearEnthalpyTurbineEfficiency<double, 13>>;

/// T_t of a wastegate step 0.3 -> 0.25 at 3000 rpm, wide open throttle; NaN if none.
template <class Engine>
double turbo_time_constant(const Engine& engine) {
  EngineInput u;
  u.engine_speed = 3000.0 * std::numbers::pi / 30.0;
  u.throttle = 100.0;
  u.wastegate = 0.3;
  const auto r = step_record(engine, u, [](EngineInput& v) { v.wastegate = 0.25; }, 1.0, 5.0);
  if (!r) return NAN;
  const auto id = identify_boost_dynamics(deviation(r->wastegate), deviation(r->turbo_speed), deviation(r->boost_pressure),
                                          units::ms(10.0), 2);
  return id ? id->speed.model.T : NAN;
}
}  // namespace

int main(int argc, char** argv) {
  std::string out = ".";
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--out") == 0 && i + 1 < argc) out = argv[++i];
  const MeanValueEngine vep4_engine;
  const auto refit = refit_turbo_models<12>(vep4_engine);
  if (!refit) {
    std::printf("%s\n", refit.error().message.c_str());
    return 1;
  }
  std::printf("fits to the VEP4 turbo's maps, relative error mean / max:\n");
  std::printf("  extended ellipse     %5.1f %% / %5.1f %%  (%zu speed lines)\n", 100 * refit->compressor_error.mean,
              100 * refit->compressor_error.max, refit->compressor_map.lines.size());
  std::printf("  restriction turbine  %5.1f %% / %5.1f %%  (%zu speed lines)\n", 100 * refit->turbine_error.mean,
              100 * refit->turbine_error.max, refit->turbine_map.lines.size());
  std::printf("  linear enthalpy      %5.1f %% / %5.1f %%\n\n", 100 * refit->turbine_efficiency_error.mean,
              100 * refit->turbine_efficiency_error.max);
  const auto& m = refit->models;
  const FlowsEngine flows(vep4(), {m.compressor, m.compressor_efficiency, m.turbine, vep4_engine.turbine_efficiency()});
  const AllEngine all(vep4(), m);

  std::printf("%5s %4s %4s | %21s | %21s | %21s | %17s | %17s\n", "rpm", "thr", "wg", "p_ic [kPa]", "N_tc [krpm]",
              "air [g/rev]", "flows - vep4 [%]", "all - vep4 [%]");
  std::printf("%5s %4s %4s | %6s %6s %7s | %6s %6s %7s | %6s %6s %7s | %5s %5s %5s | %5s %5s %5s\n", "", "%", "", "vep4",
              "flows", "all", "vep4", "flows", "all", "vep4", "flows", "all", "p_ic", "N_tc", "air", "p_ic", "N_tc", "air");
  std::vector<double> c_rpm, c_thr, c_wg, c_p[3], c_n[3], c_air[3];
  int failed = 0;
  for (double rpm : {1500.0, 2000.0, 3000.0, 4000.0, 5000.0})
    for (double wastegate : {1.0, 0.3})
      for (double throttle : {30.0, 100.0}) {
        EngineInput u;
        u.engine_speed = rpm * std::numbers::pi / 30;
        u.throttle = throttle;
        u.wastegate = wastegate;
        const Expected<EngineOperatingPoint> ops[3] = {steady_state(vep4_engine, u), steady_state(flows, u), steady_state(all, u)};
        bool ok = true;
        for (const auto& op : ops) ok = ok && op.has_value();
        if (!ok) {
          std::printf("%5.0f %4.0f %4.1f | no steady state for one of the engines\n", rpm, throttle, wastegate);
          ++failed;
          continue;
        }
        double p[3], n[3], air[3];
        for (int k = 0; k < 3; ++k) {
          p[k] = ops[k]->state[p_ic] / 1e3;
          n[k] = ops[k]->state[w_tc] * 30.0 / std::numbers::pi / 1e3;
          air[k] = ops[k]->signals.air_per_rev * 1e3;
          c_p[k].push_back(p[k]);
          c_n[k].push_back(n[k]);
          c_air[k].push_back(air[k]);
        }
        const auto dev = [](double a, double b) { return 100.0 * (a / b - 1.0); };
        std::printf("%5.0f %4.0f %4.1f | %6.1f %6.1f %7.1f | %6.1f %6.1f %7.1f | %6.3f %6.3f %7.3f | %5.1f %5.1f %5.1f | %5.1f %5.1f %5.1f\n",
                    rpm, throttle, wastegate, p[0], p[1], p[2], n[0], n[1], n[2], air[0], air[1], air[2], dev(p[1], p[0]),
                    dev(n[1], n[0]), dev(air[1], air[0]), dev(p[2], p[0]), dev(n[2], n[0]), dev(air[2], air[0]));
        c_rpm.push_back(rpm);
        c_thr.push_back(throttle);
        c_wg.push_back(wastegate);
      }
  {  // the two efficiency models at one VEP4 steady state (the same Pi_t, TSP and TFP)
    EngineInput u;
    u.engine_speed = 3000.0 * std::numbers::pi / 30.0;
    u.throttle = 100.0;
    u.wastegate = 0.3;
    const auto op = steady_state(vep4_engine, u);
    if (op) {
      const auto& s = op->signals;
      const double tem = s.t_exhaust_manifold, tsp = op->state[w_tc] / std::sqrt(tem);
      const double tfp = s.w_turbine * std::sqrt(tem) / op->state[p_em];
      std::printf("\nturbine efficiency at vep4's 3000 rpm, wide open, wastegate 0.3 (Pi_t %.3f, TSP %.1f): BSR %.3f, "
                  "linear enthalpy %.3f\n",
                  s.turbine_ratio, tsp, s.turbine_efficiency, m.turbine_efficiency.efficiency_at(s.turbine_ratio, tsp, tfp));
    }
  }
  std::printf("T_t, wastegate 0.3 -> 0.25 at 3000 rpm, wide open: vep4 %.3f s, flows %.3f s, all %.3f s\n",
              turbo_time_constant(vep4_engine), turbo_time_constant(flows), turbo_time_constant(all));
  const std::string path = out + "/engine_turbo_models.csv";
  spool::examples::write_csv(path,
                             "engine speed [rpm],throttle [%],wastegate [-],p_ic vep4 [kPa],p_ic flows [kPa],p_ic all [kPa],"
                             "turbo speed vep4 [krpm],turbo speed flows [krpm],turbo speed all [krpm],air vep4 [g/rev],"
                             "air flows [g/rev],air all [g/rev]",
                             {&c_rpm, &c_thr, &c_wg, &c_p[0], &c_p[1], &c_p[2], &c_n[0], &c_n[1], &c_n[2], &c_air[0], &c_air[1],
                              &c_air[2]});
  std::printf("%zu operating points, %d without a steady state; wrote %s\n", c_rpm.size(), failed, path.c_str());
  return failed == 0 ? 0 : 1;
}

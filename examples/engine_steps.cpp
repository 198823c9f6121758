// Wastegate steps (-0.05) on the mean value engine model at high load (1.4 g of air per
// revolution, with the throttle wide open and the wastegate set by bisection) and at part load
// (throttle 30 %, wastegate 0.3), at 2000, 3000 and 4000 rpm. From each record,
// identify_boost_dynamics gives the time constant from wastegate position to turbo speed (T_t) and from turbo speed to boost
// pressure (T_p), as in Table 5.1 (the thesis measured about 0.35 s and 0.08 s).
// Writes engine_steps.csv (the 3000 rpm high-load record) and a plot, and the two steps of
// docs/plant/engine.md ("Step responses"), each with a plot: a throttle step 40 -> 100 % at
// 3000 rpm with the wastegate at 0.3 (engine_throttle_step), and a wastegate step 0.6 -> 0.2
// at 3000 rpm with the throttle wide open (engine_wastegate_step).
//
//   engine_steps [--out DIR]
#include <spool/ident/process_models.hpp>
#include <spool/plant/engine/engine_experiments.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include "report.hpp"

int main(int argc, char** argv) {
  std::string out = ".";
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--out") == 0 && i + 1 < argc) out = argv[++i];
  using namespace spool::plant;
  const MeanValueEngine engine;
  std::printf("%5s %-6s %8s %6s %6s | %9s %8s | %9s %8s\n", "rpm", "load", "throttle", "wg", "air", "T_t [s]", "fit [%]",
              "T_p [s]", "fit [%]");
  EngineRecord plotted;
  for (double rpm : {2000.0, 3000.0, 4000.0})
    for (int high = 1; high >= 0; --high) {
      EngineInput u;
      u.engine_speed = rpm * std::numbers::pi / 30;
      u.throttle = high ? 100.0 : 30.0;
      u.wastegate = 0.3;
      if (high) u.wastegate = wastegate_for_air(engine, u, 1.4e-3).value();
      const double air = steady_state(engine, u).value().signals.air_per_rev;
      const auto r = step_record(engine, u, [](EngineInput& v) { v.wastegate -= 0.05; }, 1.0, 5.0).value();
      const auto id = spool::identify_boost_dynamics(deviation(r.wastegate), deviation(r.turbo_speed),
                                                     deviation(r.boost_pressure), spool::units::ms(10.0),
                                                     2);  // delays of 0-2 samples: the model has no transport delay
      if (!id) {
        std::printf("%5.0f %-6s %s\n", rpm, high ? "high" : "part", id.error().message.c_str());
        return 1;
      }
      std::printf("%5.0f %-6s %7.0f%% %6.3f %6.2f | %9.3f %8.1f | %9.3f %8.1f\n", rpm, high ? "high" : "part", u.throttle,
                  u.wastegate, 1e3 * air, id->speed.model.T, id->speed.fit_percent, id->boost.model.T, id->boost.fit_percent);
      if (high && rpm == 3000.0) plotted = r;
    }
  const std::string stem = out + "/engine_steps";
  spool::examples::write_csv(stem + ".csv", "t [s],wastegate [-],turbo speed [rad/s],boost pressure [Pa],intake pressure [Pa]",
                             {&plotted.t, &plotted.wastegate, &plotted.turbo_speed, &plotted.boost_pressure, &plotted.intake_pressure});
  const bool plotted_png = spool::examples::plot(
      stem + ".gp", "set terminal pngcairo size 1000,800\nset output '" + stem +
                        ".png'\nset datafile separator ','\nset key autotitle columnhead\nset grid\nset multiplot layout 3,1\n"
                        "plot '" + stem + ".csv' using 1:2 with lines\nplot '' using 1:3 with lines\n"
                        "plot '' using 1:4 with lines, '' using 1:5 with lines\nunset multiplot\n");
  std::printf("\nwrote %s.csv%s\n", stem.c_str(), plotted_png ? (" and " + stem + ".png").c_str() : "");

  // the two steps plotted for the documentation: input, turbo speed, pressures
  auto plot_step = [&](const std::string& name, const std::string& input_title, EngineInput u, auto change, bool throttle_input) {
    const auto r = step_record(engine, u, change, 1.0, 4.0).value();
    std::vector<double> t(r.t.size()), w(r.t.size()), pic(r.t.size()), pim(r.t.size());
    for (std::size_t k = 0; k < r.t.size(); ++k) {
      t[k] = r.t[k] - 1.0;
      w[k] = r.turbo_speed[k] * 30.0 / std::numbers::pi / 1000.0;
      pic[k] = r.boost_pressure[k] / 1000.0;
      pim[k] = r.intake_pressure[k] / 1000.0;
    }
    const std::string f = out + "/" + name;
    spool::examples::write_csv(f + ".csv", "t [s]," + input_title + ",turbo speed [krpm],boost pressure [kPa],intake pressure [kPa]",
                               {&t, throttle_input ? &r.throttle : &r.wastegate, &w, &pic, &pim});
    const bool png = spool::examples::plot(
        f + ".gp", "set terminal pngcairo size 900,700\nset output '" + f +
                       ".png'\nset datafile separator ','\nset key autotitle columnhead\nset grid\nset xlabel 't [s]'\n"
                       "set multiplot layout 3,1\nplot '" + f + ".csv' using 1:2 with lines\nplot '' using 1:3 with lines\n"
                       "plot '' using 1:4 with lines, '' using 1:5 with lines\nunset multiplot\n");
    const std::size_t end = r.t.size() - 1;
    std::printf("%s: turbo speed %.1f -> %.1f krpm, boost %.1f -> %.1f kPa; wrote %s.csv%s\n", name.c_str(), w[0], w[end], pic[0],
                pic[end], f.c_str(), png ? (" and " + f + ".png").c_str() : "");
  };
  EngineInput u;
  u.engine_speed = 3000.0 * std::numbers::pi / 30;
  u.throttle = 40.0;
  u.wastegate = 0.3;
  plot_step("engine_throttle_step", "throttle [%]", u, [](EngineInput& v) { v.throttle = 100.0; }, true);
  u.throttle = 100.0;
  u.wastegate = 0.6;
  plot_step("engine_wastegate_step", "wastegate [-]", u, [](EngineInput& v) { v.wastegate = 0.2; }, false);
  return 0;
}

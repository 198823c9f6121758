// The closed-loop engine experiment: the turbo-speed PI and the wastegate servo at 1 kHz on the
// engine plant (mean value engine model, electric actuator, sensors) over the drive cycle with
// wide-open throttle. Prints how many times faster than real time the fixed-step plant runs,
// then runs the same loop on the reference (the coupled model under an adaptive Dormand-Prince
// solver, tolerances 1e-10) and prints each state's largest difference from it, relative to
// the largest magnitude the state takes, and when it is. Writes engine_closed_loop.csv and a
// plot.
//
//   engine_closed_loop [--seconds S] [--out DIR] [--ideal-sensors] [--replay]
//
// S: the first S seconds of the 25 s cycle. --ideal-sensors: every sensor without noise and
// quantisation (their lags and sampling kept), in both plants. --replay: also drives a second
// reference open loop with the fixed-step plant's own commands, sample by sample, so that both
// integrate the same input and the closed loop's sensitivity to small differences drops out.
// Nothing corrects the open loop's drift, so it compares the first seconds best (--seconds 3;
// docs/plant/engine.md, "Accuracy").
#include <spool/plant/engine/reference_engine.hpp>
#include <spool/plant/engine/steady_state.hpp>
#include <spool/sim/closed_loop.hpp>
#include <spool/sim/turbo_speed_loop.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include "report.hpp"

namespace {
using namespace spool;
using namespace spool::plant;

constexpr std::size_t n_states = engine_states + 2;
const std::array<const char*, n_states> state_names{"p_af", "p_c", "p_ic", "p_im", "p_em", "p_t", "w_tc", "throttle", "valve x", "valve v"};

std::array<double, n_states> states_of(const TurbochargedEngine& p) {
  std::array<double, n_states> z{};
  for (int i = 0; i < engine_states; ++i) z[static_cast<std::size_t>(i)] = p.engine_state()[i];
  z[engine_states] = p.actuator().position();
  z[engine_states + 1] = p.actuator().velocity();
  return z;
}
std::array<double, n_states> states_of(const ReferenceEngine& p) {
  std::array<double, n_states> z{};
  std::copy(p.state().begin(), p.state().end(), z.begin());
  return z;
}
}  // namespace

int main(int argc, char** argv) {
  std::string out = ".";
  double seconds = 25.0;
  bool ideal_sensors = false, replay = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--out") == 0 && i + 1 < argc) out = argv[++i];
    else if (std::strcmp(argv[i], "--seconds") == 0 && i + 1 < argc) seconds = std::atof(argv[++i]);
    else if (std::strcmp(argv[i], "--ideal-sensors") == 0) ideal_sensors = true;
    else if (std::strcmp(argv[i], "--replay") == 0) replay = true;
    else {
      std::fprintf(stderr, "engine_closed_loop: unknown or incomplete option %s\n", argv[i]);
      return 2;
    }
  }
  const MeanValueEngine engine;
  const DriveCycle cycle = wot_drive_cycle();
  seconds = std::clamp(seconds, 0.001, cycle.duration());
  TurbochargedEngineOptions options;
  if (ideal_sensors) {
    auto& s = options.sensors;
    for (SensorParameters* p : {&s.wastegate_position, &s.turbo_speed, &s.air_flow, &s.ambient_pressure,
                                &s.ambient_temperature, &s.boost_pressure, &s.intake_pressure}) {
      p->noise = 0.0;
      p->resolution = 0.0;
    }
  }
  EngineInput u0;
  u0.engine_speed = 1500.0 * std::numbers::pi / 30.0;
  u0.throttle = 20.0;
  const EngineState start = steady_state(engine, u0).value().state;
  const auto loop_design = sim::TurboSpeedLoop::design(options.actuator, cycle).value();

  // 1. speed: the plant and the loop alone, no trace, best of three runs
  TurbochargedEngine plant(engine, options);
  const long samples = std::lround(seconds * 1e3);
  double best = 1e9;
  for (int run = 0; run < 3; ++run) {
    plant.set_state(start, 1.0, {});
    auto loop = loop_design;
    const auto t0 = std::chrono::steady_clock::now();
    for (long k = 0; k < samples; ++k) plant.advance(loop(plant.measurements(), static_cast<double>(k) * 1e-3), 1e-3);
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::printf("closed loop (turbo-speed PI, wastegate servo, electric actuator, engine, %s), %.1f s of the cycle:\n",
              ideal_sensors ? "ideal sensors" : "sensors", seconds);
  std::printf("  %.1f ms on one core, %.0f times faster than real time (best of three)\n\n", 1e3 * best, seconds / best);

  // 2. accuracy: the same loop on both plants, every state sampled at each controller period
  std::vector<std::string> names(state_names.begin(), state_names.end());
  names.insert(names.end(), {"turbo speed request", "wastegate request", "duty"});
  // the fixed-step plant's commands, one per sample, kept from its run for --replay
  enum class Commands { loop, loop_recorded, replayed };
  std::vector<PlantInput> commands;
  auto trace_of = [&](auto& p, Commands mode) {
    p.set_state(start, 1.0, {});
    auto loop = loop_design;
    std::size_t k = 0;
    auto controller = [&](const EngineMeasurements& m, double t) {
      if (mode == Commands::replayed) return commands[std::min(k++, commands.size() - 1)];
      const PlantInput u = loop(m, t);
      if (mode == Commands::loop_recorded) commands.push_back(u);
      return u;
    };
    auto probe = [&loop, &cycle](double t, const auto& q, const PlantInput& cmd, std::span<double> row) {
      const auto z = states_of(q);
      std::copy(z.begin(), z.end(), row.begin());
      row[n_states] = cycle.at(t).turbo_speed;
      row[n_states + 1] = loop.position_request();
      row[n_states + 2] = cmd.wastegate_duty;
    };
    return sim::run_closed_loop(p, controller, units::seconds(seconds), {}, names, probe).value();
  };
  // each state's largest difference, where it is, and the largest magnitude in the reference
  auto print_differences = [](const sim::Trace& fast, const sim::Trace& ref) {
    std::printf("  %-9s %12s %8s %12s %10s\n", "state", "max |diff|", "at [s]", "max |ref|", "relative");
    double worst_engine = 0.0;
    for (std::size_t j = 1; j <= n_states; ++j) {
      double err = 0.0, at = 0.0, scale = 0.0;
      for (std::size_t i = 0; i < fast.rows(); ++i) {
        const double d = std::abs(fast.at(i, j) - ref.at(i, j));
        if (d > err) {
          err = d;
          at = fast.at(i, 0);
        }
        scale = std::max(scale, std::abs(ref.at(i, j)));
      }
      if (j <= static_cast<std::size_t>(engine_states)) worst_engine = std::max(worst_engine, err / scale);
      std::printf("  %-9s %12.4g %8.3f %12.4g %10.2e\n", fast.names[j].c_str(), err, at, scale, err / scale);
    }
    std::printf("  worst engine state: %.2e relative\n", worst_engine);
  };
  const sim::Trace fast = trace_of(plant, Commands::loop_recorded);
  ReferenceEngine reference(engine, options);
  const auto t0 = std::chrono::steady_clock::now();
  const sim::Trace ref = trace_of(reference, Commands::loop);
  const double ref_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("against the reference (Dormand-Prince 5(4), tolerances 1e-10: %ld evaluations, %.2f s):\n",
              reference.evaluations(), ref_time);
  print_differences(fast, ref);
  if (replay) {
    ReferenceEngine open_loop(engine, options);
    std::printf("\nagainst the reference driven by the plant's own commands (open loop, the same input):\n");
    print_differences(fast, trace_of(open_loop, Commands::replayed));
  }

  const std::string stem = out + "/engine_closed_loop";
  if (!fast.write_csv(stem + ".csv")) return 1;
  const bool png = spool::examples::plot(
      stem + ".gp",
      "set terminal pngcairo size 1000,900\nset output '" + stem + ".png'\nset datafile separator ','\n"
      "set key autotitle columnhead\nset grid\nset multiplot layout 3,1\nset xlabel 't [s]'\n"
      "plot '" + stem + ".csv' using 1:8 with lines title 'turbo speed [rad/s]', '' using 1:12 with lines title 'request'\n"
      "plot '' using 1:10 with lines title 'wastegate position', '' using 1:13 with lines title 'wastegate request'\n"
      "plot '' using 1:($4/1000) with lines title 'boost pressure [kPa]', '' using 1:($5/1000) with lines title 'intake pressure [kPa]', "
      "'' using 1:9 with lines title 'throttle [%]'\nunset multiplot\n");
  std::printf("\nwrote %s.csv%s\n", stem.c_str(), png ? (" and " + stem + ".png").c_str() : "");
  return 0;
}

// The electric wastegate servo's start-up end-stop search (section 4.5.2, Fig. 5.30) on the
// simulated actuator, with sensor noise and exhaust pulsations at 3000 rpm: an up-sweep to
// the open stop and a down-sweep to the closed one, each confirmed by CUSUM (4.57) on the
// position derivative. Then the three fault cases. Prints the figures, writes
// actuator_init.csv and a plot (actuator_init.png).
//
//   actuator_init [--out DIR]
#include <spool/servo/wastegate_servo.hpp>
#include <spool/plant/electric_actuator.hpp>
#include <spool/sim/servo_loop.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "report.hpp"

namespace {

using namespace spool;
using namespace spool::units;

constexpr double Ts = 1e-3;

struct Outcome {
  sim::ServoTrace trace;
  WastegateServo<double> servo;
};

Outcome search(plant::ElectricActuatorParameters p, double lo = 0.0, double hi = 1.0) {
  plant::ElectricActuator act(p, plant::electric_actuator_exhaust(3000.0), 3);
  act.set_position(std::clamp(0.3, lo, hi));
  act.restrict_travel(lo, hi);
  auto servo = design_wastegate_servo<double>({p.gain, seconds(p.time_constant), seconds(p.delay)}, {}).value();
  auto all = sim::run_search(servo, act, Ts);
  return {all, servo};
}

const char* name(EndStopSearchState s) {
  switch (s) {
    case EndStopSearchState::done: return "found";
    case EndStopSearchState::fault_no_movement: return "fault: no movement";
    case EndStopSearchState::fault_stops_too_close: return "fault: stops too close";
    case EndStopSearchState::fault_timeout: return "fault: timeout";
    default: return "searching";
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string out = ".";
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--out") == 0 && i + 1 < argc) out = argv[++i];
  const plant::ElectricActuatorParameters p{};
  auto ok = search(p);
  const double span = p.raw_open - p.raw_closed;
  std::printf("Start-up end-stop search, electric actuator (K = %.0f travel/s, T = %.0f ms, L = %.0f ms), 3000 rpm pulsations\n",
              p.gain, 1e3 * p.time_constant, 1e3 * p.delay);
  std::printf("  %s after %.3f s\n", name(ok.servo.search().state()), ok.trace.t.back() + Ts);
  std::printf("  open stop:   sensor %.5f, true %.5f, off by %.3f %% of travel\n", ok.servo.raw_open(), p.raw_open,
              100 * std::abs(ok.servo.raw_open() - p.raw_open) / span);
  std::printf("  closed stop: sensor %.5f, true %.5f, off by %.3f %% of travel\n\n", ok.servo.raw_closed(), p.raw_closed,
              100 * std::abs(ok.servo.raw_closed() - p.raw_closed) / span);

  std::printf("%-40s %-26s %10s %10s\n", "fault case", "outcome", "time [s]", "duty");
  auto noisy = p;
  noisy.sensor_noise = 0.02;
  std::pair<const char*, Outcome> cases[] = {{"actuator seized at 0.3", search(p, 0.3, 0.3)},
                                                   {"travel blocked to [0.25, 0.40]", search(p, 0.25, 0.40)},
                                                   {"sensor noise 40 x (no rest seen)", search(noisy)}};
  for (auto& [what, o] : cases)
    std::printf("%-40s %-26s %10.3f %10.2f\n", what, name(o.servo.search().state()), o.trace.t.back() + Ts,
                o.servo.step({ratio(0.5), 0.5}).duty);

  const std::string stem = out + "/actuator_init";
  spool::examples::write_csv(stem + ".csv", "t [s],sensor [-],position [travel],duty [-]",
                             {&ok.trace.t, &ok.trace.measured, &ok.trace.position, &ok.trace.duty});
  const bool plotted = spool::examples::plot(
      stem + ".gp", "set terminal pngcairo size 1000,600\nset output '" + stem +
                        ".png'\nset datafile separator ','\nset key autotitle columnhead\nset grid\nset xlabel 't [s]'\n"
                        "set title 'End-stop search: up-sweep, then down-sweep, each confirmed by CUSUM'\n"
                        "plot '" + stem + ".csv' using 1:2 with lines, '' using 1:3 with lines, '' using 1:4 with lines\n");
  std::printf("\nwrote %s.csv%s\n", stem.c_str(), plotted ? (" and " + stem + ".png").c_str() : "");
  return ok.servo.search().state() == EndStopSearchState::done ? 0 : 1;
}

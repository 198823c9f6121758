// Position steps of the electric wastegate servo (section 4.5, Fig. 5.31) on the simulated
// actuator with sensor noise and exhaust pulsations at 3000 rpm, after its start-up search.
// Prints, per step, the settling time (into +-2 % of travel), overshoot and rise time, and the bound a
// full-travel step is held to: 1.6 times the time the same motor takes from stop to stop at
// full PWM (computed from the model). Writes actuator_step.csv and a plot.
//
//   actuator_step [--out DIR]
#include <spool/servo/wastegate_servo.hpp>
#include <spool/plant/electric_actuator.hpp>
#include <spool/sim/servo_loop.hpp>
#include <spool/sim/step_response.hpp>

#include <cmath>
#include <cstdio>
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "report.hpp"

int main(int argc, char** argv) {
  using namespace spool;
  using namespace spool::units;
  std::string out = ".";
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--out") == 0 && i + 1 < argc) out = argv[++i];
  constexpr double Ts = 1e-3;
  const plant::ElectricActuatorParameters p{};
  const auto exhaust = plant::electric_actuator_exhaust(3000.0);
  WastegateServoDesign design;
  const auto servo0 =
      design_wastegate_servo<double>({p.gain, seconds(p.time_constant), seconds(p.delay)}, {}, &design).value();
  std::printf("Electric wastegate servo at 1 kHz: l1 = %.4f, l2 = %.3f (LQ, Q = diag(%.3g, %.3g)), Kalman M = [%.4f %.4f]\n",
              design.lq.K(0, 0), design.lq.K(0, 1), WastegateServoOptions{}.q_speed, WastegateServoOptions{}.q_position,
              design.kalman.M(0, 0), design.kalman.M(1, 0));
  const double t_open = sim::full_pwm_travel_time(p, exhaust, true), t_close = sim::full_pwm_travel_time(p, exhaust, false);
  std::printf("full-PWM travel of the motor: closed -> open %.1f ms, open -> closed %.1f ms\n\n", 1e3 * t_open, 1e3 * t_close);
  std::printf("%-14s %11s %11s %11s %13s\n", "step (travel)", "settle [ms]", "overshoot", "rise [ms]", "bound [ms]");
  std::vector<double> t, r, y, d;
  double offset = 0;
  for (auto [from, to] : {std::pair{0.0, 1.0}, {1.0, 0.0}, {0.4, 0.5}, {0.5, 0.4}, {0.05, 0.15}, {0.9, 0.8}, {0.2, 0.7}}) {
    plant::ElectricActuator act(p, exhaust, 3);
    act.set_position(0.3);
    auto servo = servo0;
    sim::run_search(servo, act, Ts);
    sim::run_servo(servo, act, [f = from](double) { return f; }, 0.5, Ts);
    const auto tr = sim::run_servo(servo, act, [f = to](double) { return f; }, 0.6, Ts);
    // settling band +-2 % of travel, as the full-travel criterion is stated
    const auto m = sim::analyse_step(tr.t, tr.position, tr.t.front(), from, to, 0.02 / std::abs(to - from)).value();
    const bool full = std::abs(to - from) > 0.99;
    char bound[32] = "";
    if (full) std::snprintf(bound, sizeof bound, "%.1f", 1.6e3 * (to > from ? t_open : t_close));
    std::printf("%4.2f -> %4.2f   %11.1f %10.2f%% %11.1f %13s\n", from, to, 1e3 * m.settling_time, 100 * m.overshoot,
                1e3 * m.rise_time, bound);
    for (std::size_t k = 0; k < tr.t.size(); ++k) {
      t.push_back(offset + tr.t[k] - tr.t.front());
      r.push_back(tr.set_point[k]);
      y.push_back(tr.position[k]);
      d.push_back(tr.duty[k]);
    }
    offset += 0.6;
  }
  // soft landing: the speed at which the valve meets the stop in the full-travel steps (over the
  // 2 s after the step), the first contact and the highest of all contacts, each as the mean
  // over eight noise and pulsation seeds (the contact speed is a random variable under both)
  std::printf("\n%-14s %-22s %24s %24s\n", "step (travel)", "contact speed [1/s]", "with soft landing", "without");
  constexpr int seeds = 8;
  for (auto [from, to] : {std::pair{0.0, 1.0}, {1.0, 0.0}}) {
    double first[2] = {0, 0}, highest[2] = {0, 0}, worst[2] = {0, 0};
    for (int soft = 1; soft >= 0; --soft) {
      WastegateServoOptions o;
      o.soft_landing = soft == 1;
      const auto servo1 = design_wastegate_servo<double>({p.gain, seconds(p.time_constant), seconds(p.delay)}, o).value();
      for (int seed = 1; seed <= seeds; ++seed) {
        auto servo = servo1;
        plant::ElectricActuator act(p, exhaust, static_cast<std::uint32_t>(seed));
        act.set_position(0.3);
        sim::run_search(servo, act, Ts);
        sim::run_servo(servo, act, [f = from](double) { return f; }, 0.5, Ts);
        act.clear_impacts();
        sim::run_servo(servo, act, [f = to](double) { return f; }, 2.0, Ts);
        first[soft] += act.first_impact_speed() / seeds;
        highest[soft] += act.max_impact_speed() / seeds;
        worst[soft] = std::max(worst[soft], act.max_impact_speed());
      }
    }
    std::printf("%4.2f -> %4.2f   %-22s %24.3f %24.3f  (%.1f times)\n", from, to, "first, mean", first[1], first[0], first[0] / first[1]);
    std::printf("%14s %-22s %24.3f %24.3f  (%.1f times)\n", "", "highest, mean", highest[1], highest[0], highest[0] / highest[1]);
    std::printf("%14s %-22s %24.3f %24.3f  (%.1f times)\n", "", "highest of all seeds", worst[1], worst[0], worst[0] / worst[1]);
  }

  const std::string stem = out + "/actuator_step";
  examples::write_csv(stem + ".csv", "t [s],set point [travel],position [travel],duty [-]", {&t, &r, &y, &d});
  const bool plotted = examples::plot(stem + ".gp", "set terminal pngcairo size 1200,600\nset output '" + stem +
                                                        ".png'\nset datafile separator ','\nset key autotitle columnhead\n"
                                                        "set grid\nset xlabel 't [s] (steps one after another)'\n"
                                                        "plot '" + stem + ".csv' using 1:2 with lines, '' using 1:3 with lines lw 2, '' using 1:4 with lines\n");
  std::printf("\nwrote %s.csv%s\n", stem.c_str(), plotted ? (" and " + stem + ".png").c_str() : "");
  return 0;
}

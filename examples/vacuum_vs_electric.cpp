// The electric wastegate servo against the vacuum actuator (sections 5.11-5.12): holding a
// position under pulsating exhaust force at 2000 and 3000 rpm, their position spectra
// (Welch) at the engine orders, and the times from fully open to closed and back
// (Figs. 5.35-5.36). Writes vacuum_vs_electric_spectra.csv, vacuum_vs_electric_travel.csv
// and plots.
//
//   vacuum_vs_electric [--out DIR]
#include <spool/servo/wastegate_servo.hpp>
#include <spool/plant/electric_actuator.hpp>
#include <spool/plant/vacuum_actuator.hpp>
#include <spool/sim/servo_loop.hpp>
#include <spool/spectral/spectrum.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "report.hpp"

namespace {

using namespace spool;
using namespace spool::units;
constexpr double Ts = 1e-3;

WastegateServo<double> searched_servo(plant::ElectricActuator& act) {
  const auto& p = act.parameters();
  auto servo = design_wastegate_servo<double>({p.gain, seconds(p.time_constant), seconds(p.delay)}, {}).value();
  sim::run_search(servo, act, Ts);
  return servo;
}

/// First time after t0 at which x enters [target - 0.02, target + 0.02] and stays there.
double time_to_band(const std::vector<double>& t, const std::vector<double>& x, double target) {
  for (std::size_t k = x.size(); k-- > 0;)
    if (std::abs(x[k] - target) > 0.02) return k + 1 < t.size() ? t[k + 1] - t.front() : INFINITY;
  return 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out = ".";
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--out") == 0 && i + 1 < argc) out = argv[++i];
  const std::string stem = out + "/vacuum_vs_electric";

  std::printf("Holding a position under pulsating exhaust force (servo at 0.45; vacuum at 50 %% duty)\n");
  std::printf("%8s %22s %24s\n", "rpm", "servo: worst |x - r|", "vacuum: peak to peak");
  std::vector<double> freq, p_vac, p_el;
  for (double rpm_ : {2000.0, 3000.0}) {
    plant::ElectricActuator act({}, plant::electric_actuator_exhaust(rpm_), 11);
    act.set_position(0.3);
    auto servo = searched_servo(act);
    sim::run_servo(servo, act, [](double) { return 0.45; }, 1.0, Ts);
    const auto tr = sim::run_servo(servo, act, [](double) { return 0.45; }, 4.0, Ts);
    double worst = 0;
    for (double x : tr.position) worst = std::max(worst, std::abs(x - 0.45));
    plant::VacuumActuator vac({}, plant::vacuum_actuator_exhaust(rpm_));
    std::vector<double> xv, xm;
    for (int k = 0; k < 5000; ++k) {
      vac.step(0.5, Ts);
      if (k >= 1000) {
        xv.push_back(vac.position());
        xm.push_back(vac.measured_position());
      }
    }
    const auto [lo, hi] = std::minmax_element(xv.begin(), xv.end());
    std::vector<double> measured;  // the electric actuator's position as its sensor sees it
    for (double raw : tr.measured) measured.push_back((raw - servo.raw_closed()) / (servo.raw_open() - servo.raw_closed()));
    std::printf("%8.0f %21.3f%% %23.2f%%\n", rpm_, 100 * worst, 100 * (*hi - *lo));
    WelchOptions wo;
    wo.segment_length = 1000;
    const auto sv = welch(xm, Hz(1000.0), wo).value(), se = welch(measured, Hz(1000.0), wo).value();
    const auto orders = engine_order_frequencies(rpm(rpm_), 4).value();
    for (double f : {orders.camshaft.value(), orders.crankshaft.value(), orders.firing.value()}) {
      const auto k = static_cast<std::size_t>(std::lround(f));
      std::printf("         %6.1f Hz: vacuum %9.3g, electric %9.3g travel^2/Hz: %6.1f dB\n", f, sv.power[k], se.power[k],
                  10 * std::log10(se.power[k] / sv.power[k]));
    }
    if (rpm_ == 3000.0) {
      freq = sv.frequency;
      p_vac = sv.power;
      p_el = se.power;
    }
  }

  std::printf("\nFully open -> closed and back (to within 2 %% of travel), as in Figs. 5.35-5.36\n");
  std::printf("%8s %-22s %14s %14s\n", "rpm", "actuator", "open->closed", "closed->open");
  std::vector<double> tt, xe_close, xv_close;
  for (double rpm_ : {2000.0, 3000.0}) {
    plant::ElectricActuator act({}, plant::electric_actuator_exhaust(rpm_), 11);
    act.set_position(0.5);
    auto servo = searched_servo(act);
    sim::run_servo(servo, act, [](double) { return 1.0; }, 0.5, Ts);
    const auto c = sim::run_servo(servo, act, [](double) { return 0.0; }, 0.6, Ts);
    const auto o = sim::run_servo(servo, act, [](double) { return 1.0; }, 0.6, Ts);
    std::printf("%8.0f %-22s %11.0f ms %11.0f ms\n", rpm_, "electric (servo)", 1e3 * time_to_band(c.t, c.position, 0.0),
                1e3 * time_to_band(o.t, o.position, 1.0));
    plant::VacuumActuator vac({}, plant::vacuum_actuator_exhaust(rpm_));
    vac.set_state(1.0, 1.0);
    std::vector<double> t1, x1, t2, x2;
    for (int k = 0; k < 600; ++k) {
      vac.step(0.0, Ts);
      t1.push_back(vac.time());
      x1.push_back(vac.position());
    }
    for (int k = 0; k < 600; ++k) {
      vac.step(1.0, Ts);
      t2.push_back(vac.time());
      x2.push_back(vac.position());
    }
    std::printf("%8.0f %-22s %11.0f ms %11.0f ms\n", rpm_, "vacuum (duty 0 / 1)", 1e3 * time_to_band(t1, x1, 0.0),
                1e3 * time_to_band(t2, x2, 1.0));
    if (rpm_ == 3000.0)
      for (std::size_t k = 0; k < 600; ++k) {
        tt.push_back(1e-3 * static_cast<double>(k));
        xe_close.push_back(c.position[k]);
        xv_close.push_back(x1[k]);
      }
  }
  examples::write_csv(stem + "_spectra.csv", "f [Hz],vacuum [travel^2/Hz],electric [travel^2/Hz]", {&freq, &p_vac, &p_el});
  examples::write_csv(stem + "_travel.csv", "t [s],electric [travel],vacuum [travel]", {&tt, &xe_close, &xv_close});
  const bool plotted = examples::plot(
      stem + ".gp", "set terminal pngcairo size 1200,500\nset output '" + stem +
                        ".png'\nset datafile separator ','\nset key autotitle columnhead\nset grid\nset multiplot layout 1,2\n"
                        "set title 'Position spectra at 3000 rpm (Welch)'\nset logscale y\nset xlabel 'f [Hz]'\nset xrange [0:200]\n"
                        "plot '" + stem + "_spectra.csv' using 1:2 with lines, '' using 1:3 with lines\n"
                        "unset logscale y\nset xrange [*:*]\nset title 'Open -> closed at 3000 rpm'\nset xlabel 't [s]'\n"
                        "plot '" + stem + "_travel.csv' using 1:2 with lines lw 2, '' using 1:3 with lines lw 2\nunset multiplot\n");
  std::printf("\nwrote %s_spectra.csv, %s_travel.csv%s\n", stem.c_str(), stem.c_str(), plotted ? (" and " + stem + ".png").c_str() : "");
  return 0;
}

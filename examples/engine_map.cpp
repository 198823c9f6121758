// Steady states of the mean value engine model (the corrected VEP4 2.0 L engine) over
// 1500-5000 rpm and part to full load, with the wastegate open and at 30 %: boost, turbo
// speed, air per revolution, torque, temperatures and efficiencies, and the largest flow
// imbalance of any junction (mass conservation). Writes engine_map.csv.
//
//   engine_map [--out DIR]
#include <spool/plant/engine/mean_value_engine.hpp>
#include <spool/plant/engine/steady_state.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include "report.hpp"

int main(int argc, char** argv) {
  using namespace spool::plant;
  std::string out = ".";
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--out") == 0 && i + 1 < argc) out = argv[++i];
  const MeanValueEngine engine;
  std::printf("%5s %4s %4s | %6s %6s %6s %6s | %5s | %5s %6s %5s | %5s %5s %5s | %5s %5s | %8s\n", "rpm", "thr", "wg", "p_im",
              "p_c", "p_em", "p_t", "N_tc", "air", "torque", "bmep", "T_c", "T_ic", "T_em", "eta_c", "eta_t", "balance");
  std::printf("%5s %4s %4s | %6s %6s %6s %6s | %5s | %5s %6s %5s | %5s %5s %5s | %5s %5s | %8s\n", "", "%", "", "kPa", "kPa",
              "kPa", "kPa", "krpm", "g/rev", "N m", "bar", "K", "K", "K", "", "", "rel.");
  std::vector<double> c_rpm, c_thr, c_wg, c_pim, c_pc, c_pem, c_pt, c_n, c_air, c_tq, c_tem;
  int failed = 0;
  for (double rpm : {1500.0, 2000.0, 3000.0, 4000.0, 5000.0})
    for (double wastegate : {1.0, 0.3})
      for (double throttle : {15.0, 30.0, 60.0, 100.0}) {
        EngineInput u;
        u.engine_speed = rpm * std::numbers::pi / 30;
        u.throttle = throttle;
        u.wastegate = wastegate;
        const auto op = steady_state(engine, u);
        if (!op) {
          std::printf("%5.0f %4.0f %4.1f | %s\n", rpm, throttle, wastegate, op.error().message.c_str());
          ++failed;
          continue;
        }
        const auto& x = op->state;
        const auto& s = op->signals;
        const double w = s.w_cylinder_air;
        const double balance = std::max({std::abs(s.w_air_filter - w), std::abs(s.w_compressor - s.w_bypass - w),
                                         std::abs(s.w_throttle - w), std::abs(s.w_turbine + s.w_wastegate - s.w_exhaust),
                                         std::abs(s.w_exhaust_system - s.w_exhaust)}) / w;
        const double bmep = 4 * std::numbers::pi * s.torque / engine.parameters().displacement;
        std::printf("%5.0f %4.0f %4.1f | %6.1f %6.1f %6.1f %6.1f | %5.0f | %5.2f %6.1f %5.1f | %5.0f %5.0f %5.0f | %5.2f %5.2f | %8.1e\n",
                    rpm, throttle, wastegate, x[p_im] / 1e3, x[p_c] / 1e3, x[p_em] / 1e3, x[p_t] / 1e3,
                    x[w_tc] * 30 / std::numbers::pi / 1e3, 1e3 * s.air_per_rev, s.torque, bmep / 1e5, s.t_compressor,
                    s.t_intercooler, s.t_exhaust_manifold, s.compressor_efficiency, s.turbine_efficiency, balance);
        c_rpm.push_back(rpm);
        c_thr.push_back(throttle);
        c_wg.push_back(wastegate);
        c_pim.push_back(x[p_im]);
        c_pc.push_back(x[p_c]);
        c_pem.push_back(x[p_em]);
        c_pt.push_back(x[p_t]);
        c_n.push_back(x[w_tc]);
        c_air.push_back(s.air_per_rev);
        c_tq.push_back(s.torque);
        c_tem.push_back(s.t_exhaust_manifold);
      }
  const std::string path = out + "/engine_map.csv";
  spool::examples::write_csv(path,
                             "engine speed [rpm],throttle [%],wastegate [-],p_im [Pa],p_c [Pa],p_em [Pa],p_t [Pa],turbo speed "
                             "[rad/s],air per revolution [kg],torque [N m],T_em [K]",
                             {&c_rpm, &c_thr, &c_wg, &c_pim, &c_pc, &c_pem, &c_pt, &c_n, &c_air, &c_tq, &c_tem});
  std::printf("\n%zu steady states, %d without one; wrote %s\n", c_rpm.size(), failed, path.c_str());
  return failed == 0 ? 0 : 1;
}

// The steady-state grid of the engine tests (1500-5000 rpm, throttle 15-100 %, wastegate open
// and at 0.3), and what every steady state of the mean value engine must obey, whatever its
// turbo models: each junction of the air path balances within 0.1 %, and each restriction
// drops the pressure in the direction of the flow.
#pragma once

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "spool/plant/engine/steady_state.hpp"

namespace spool::test {

/// The engine's input at an engine speed (rpm), a throttle (%) and a wastegate position.
inline plant::EngineInput operating_input(double rpm, double throttle, double wastegate) {
  plant::EngineInput u;
  u.engine_speed = rpm * std::numbers::pi / 30.0;
  u.throttle = throttle;
  u.wastegate = wastegate;
  return u;
}

/// f(u) at each of the 40 points of the steady-state grid, the point named in Catch's output.
template <class F>
void over_steady_state_grid(F f) {
  for (double rpm : {1500.0, 2000.0, 3000.0, 4000.0, 5000.0})
    for (double throttle : {15.0, 30.0, 60.0, 100.0})
      for (double wastegate : {1.0, 0.3}) {
        INFO(rpm << " rpm, throttle " << throttle << " %, wastegate " << wastegate);
        f(operating_input(rpm, throttle, wastegate));
      }
}

inline void check_mass_and_pressures(const plant::EngineOperatingPoint& op, const plant::EngineInput& u) {
  using namespace spool::plant;
  const auto& x = op.state;
  const auto& s = op.signals;
  const double w = s.w_cylinder_air;
  CHECK(std::abs(s.w_air_filter - w) <= 1e-3 * w);
  CHECK(std::abs(s.w_compressor - s.w_bypass - w) <= 1e-3 * w);
  CHECK(std::abs(s.w_intercooler - w) <= 1e-3 * w);
  CHECK(std::abs(s.w_throttle - w) <= 1e-3 * w);
  CHECK(std::abs(s.w_turbine + s.w_wastegate - s.w_exhaust) <= 1e-3 * s.w_exhaust);
  CHECK(std::abs(s.w_exhaust_system - s.w_exhaust) <= 1e-3 * s.w_exhaust);
  CHECK(x[p_af] < u.ambient_pressure);
  CHECK(x[p_ic] < x[p_c]);
  CHECK(x[p_im] < x[p_ic]);
  CHECK(x[p_t] > u.ambient_pressure);
  CHECK(x[p_em] > x[p_t]);
}

}  // namespace spool::test

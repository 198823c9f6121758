// What every steady state of the mean value engine must obey, whatever its turbo models: each
// junction of the air path balances within 0.1 %, and each restriction drops the pressure in
// the direction of the flow.
#pragma once

#include <catch2/catch.hpp>

#include <cmath>

#include "spool/plant/engine/steady_state.hpp"

namespace spool::test {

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

// What the boost controller is calibrated from, measured on the engine model as it would be
// on an engine in a test cell (section 5.13): its compressor's map (turbo_maps.hpp), steady
// states at a constant air mass per revolution (the throttle holding the load while the
// wastegate sets the boost), and wastegate steps for the identification of T_t and T_p.
// Design time (simulation).
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "spool/control/pid.hpp"
#include "spool/expected.hpp"
#include "spool/maps/map_data.hpp"
#include "spool/plant/engine/engine_experiments.hpp"
#include "spool/plant/engine/engine_simulator.hpp"
#include "spool/plant/engine/steady_state.hpp"
#include "spool/plant/engine/turbo_maps.hpp"
#include "spool/turbo/corrected.hpp"

namespace spool::plant {

/// A steady state at constant load: the throttle that gives `air_per_rev` at this wastegate
/// position (bisection; the air rises with the throttle), or wide open if `air_per_rev` <= 0.
struct LoadPoint {
  double engine_speed, wastegate, throttle;
  double boost_pressure, turbo_speed, air_flow, fuel_flow, air_per_rev;
  /// the exhaust side before and after the turbine: p_em, T_em and p_t (what the physical
  /// compensator (4.28)-(4.32) is fitted to)
  double exhaust_manifold_pressure, exhaust_manifold_temperature, turbine_outlet_pressure;
};

template <MeanValueEngineModel Engine>
[[nodiscard]] Expected<LoadPoint> steady_state_at_load(const Engine& engine, double engine_speed, double air_per_rev,
                                                       double wastegate, double lambda = 1.0) {
  EngineInput u;
  u.engine_speed = engine_speed;
  u.wastegate = wastegate;
  u.lambda = lambda;
  u.throttle = 100.0;
  auto top = steady_state(engine, u);
  if (!top) return top.error();
  EngineOperatingPoint op = *top;
  if (air_per_rev > 0) {
    if (top->signals.air_per_rev < air_per_rev)
      return make_error(Errc::invalid_argument, "steady_state_at_load: the load is out of reach at this wastegate position");
    double lo = 0.0, hi = 100.0;
    for (int i = 0; i < 50; ++i) {
      u.throttle = 0.5 * (lo + hi);
      auto s = steady_state(engine, u);
      if (!s) return s.error();
      (s->signals.air_per_rev < air_per_rev ? lo : hi) = u.throttle;
      op = *s;
    }
  }
  return LoadPoint{engine_speed,
                   wastegate,
                   u.throttle,
                   op.state[p_ic],
                   op.state[w_tc],
                   op.signals.w_compressor,
                   op.signals.w_fuel,
                   op.signals.air_per_rev,
                   op.state[p_em],
                   op.signals.t_exhaust_manifold,
                   op.state[p_t]};
}

/// The steady states at each wastegate position of `positions` where the load is reachable.
template <MeanValueEngineModel Engine>
[[nodiscard]] std::vector<LoadPoint> load_line(const Engine& engine, double engine_speed, double air_per_rev,
                                               const std::vector<double>& positions, double lambda = 1.0) {
  std::vector<LoadPoint> v;
  for (double x : positions)
    if (auto p = steady_state_at_load(engine, engine_speed, air_per_rev, x, lambda)) v.push_back(*p);
  return v;
}

/// The wastegate position that gives `boost` on a load line (linear interpolation between its
/// points; the boost falls as the wastegate opens), clamped to the line's ends.
[[nodiscard]] inline double wastegate_for_boost(const std::vector<LoadPoint>& line, double boost) {
  if (line.empty()) return 1.0;
  if (boost >= line.front().boost_pressure) return line.front().wastegate;
  for (std::size_t i = 1; i < line.size(); ++i)
    if (boost >= line[i].boost_pressure) {
      const auto& a = line[i - 1];
      const auto& b = line[i];
      return a.wastegate + (b.wastegate - a.wastegate) * (boost - a.boost_pressure) / (b.boost_pressure - a.boost_pressure);
    }
  return line.back().wastegate;
}

/// A wastegate-position step from the steady state at `air_per_rev` and `from`: the record the
/// identification of (5.1) and (5.2) takes, sampled every `sample_time`. The throttle stays
/// where that steady state has it (the turbo's own dynamics, as in the step tests of Table 5.1),
/// unless `hold_load`, when a PI on the air flow moves it to keep the load (its own dynamics
/// then enter the record).
template <MeanValueEngineModel Engine>
[[nodiscard]] Expected<EngineRecord> wastegate_step_at_load(const Engine& engine, double engine_speed, double air_per_rev,
                                                            double from, double to, double before, double after,
                                                            double sample_time = 0.01, bool hold_load = false,
                                                            PidParameters throttle = {110.0, 0.05, 0.0}) {
  auto start = steady_state_at_load(engine, engine_speed, air_per_rev, from);
  if (!start) return make_error(start.error().code, "wastegate_step_at_load: " + start.error().message);
  auto pid = design_pid<double>(throttle, PidOptions{units::seconds(sample_time), 0.1, 0.0, 100.0, false, 1.0});
  if (!pid) return make_error(pid.error().code, "wastegate_step_at_load: " + pid.error().message);
  pid->reset(units::Ratio<double>::from_value(start->throttle));
  EngineInput u;
  u.engine_speed = engine_speed;
  u.wastegate = from;
  u.throttle = start->throttle;
  auto op = steady_state(engine, u);
  if (!op) return op.error();
  BasicEngineSimulator<Engine> sim(engine);
  sim.set_state(op->state);
  const double air_flow = air_per_rev * engine_speed / (2.0 * std::numbers::pi);
  EngineRecord r;
  const auto n_before = static_cast<std::size_t>(before / sample_time + 0.5);
  const auto n = n_before + static_cast<std::size_t>(after / sample_time + 0.5);
  for (std::size_t k = 0; k < n; ++k) {
    if (k == n_before) u.wastegate = to;
    if (hold_load && air_per_rev > 0)
      u.throttle = pid->step({units::Ratio<double>::from_value(air_flow), units::Ratio<double>::from_value(sim.signals().w_compressor)}).u.value();
    sim.advance(u, sample_time);
    r.append(sim, u);
  }
  return r;
}

}  // namespace spool::plant

// Standard experiments on the mean value engine model, as in the test cell: the wastegate
// position that gives a load, and a step record from a steady state. Design time (simulation).
#pragma once

#include <cstddef>
#include <vector>

#include "spool/expected.hpp"
#include "spool/plant/engine/engine_simulator.hpp"
#include "spool/plant/engine/steady_state.hpp"

namespace spool::plant {

/// The wastegate position at which the steady state has `air_per_rev` kg of air per engine
/// revolution, the rest of `u` held (bisection; the air falls as the wastegate opens). An error
/// when the load is outside what the wastegate's travel gives.
template <MeanValueEngineModel Engine>
[[nodiscard]] Expected<double> wastegate_for_air(const Engine& engine, EngineInput u, double air_per_rev) {
  const auto air_at = [&](double wastegate) -> Expected<double> {
    u.wastegate = wastegate;
    auto op = steady_state(engine, u);
    if (!op) return op.error();
    return op->signals.air_per_rev;
  };
  const auto shut = air_at(0.0), open = air_at(1.0);
  if (!shut || !open) return make_error(Errc::not_converged, "wastegate_for_air: no steady state at the ends of the travel");
  if (!(air_per_rev <= *shut && air_per_rev >= *open))
    return make_error(Errc::invalid_argument, "wastegate_for_air: the load is outside what the wastegate's travel gives");
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    const auto a = air_at(mid);
    if (!a) return a.error();
    (*a > air_per_rev ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

/// A record of the engine sampled every `sample_time`.
struct EngineRecord {
  std::vector<double> t, throttle, wastegate, turbo_speed, boost_pressure, intake_pressure, air_flow;

  /// One sample: the simulator's state after a step under `u`.
  template <MeanValueEngineModel Engine>
  void append(const BasicEngineSimulator<Engine>& sim, const EngineInput& u) {
    t.push_back(sim.time());
    throttle.push_back(u.throttle);
    wastegate.push_back(u.wastegate);
    turbo_speed.push_back(sim.state()[w_tc]);
    boost_pressure.push_back(sim.state()[p_ic]);
    intake_pressure.push_back(sim.state()[p_im]);
    air_flow.push_back(sim.signals().w_compressor);
  }
};

/// From the steady state at `u`: `before` s as it is, then `change` applied to the input,
/// `after` s more; each sample after advancing by `sample_time`.
template <MeanValueEngineModel Engine, class Change>
[[nodiscard]] Expected<EngineRecord> step_record(const Engine& engine, EngineInput u, Change change, double before,
                                                 double after, double sample_time = 0.01) {
  auto op = steady_state(engine, u);
  if (!op) return op.error();
  BasicEngineSimulator<Engine> sim(engine);
  sim.set_state(op->state);
  EngineRecord r;
  const auto n_before = static_cast<std::size_t>(before / sample_time + 0.5);
  const auto n = n_before + static_cast<std::size_t>(after / sample_time + 0.5);
  for (std::size_t k = 0; k < n; ++k) {
    if (k == n_before) change(u);
    sim.advance(u, sample_time);
    r.append(sim, u);
  }
  return r;
}

/// Deviation from the first sample: the identified models start at rest at zero.
[[nodiscard]] inline std::vector<double> deviation(std::vector<double> v) {
  if (v.empty()) return v;
  const double v0 = v.front();
  for (double& x : v) x -= v0;
  return v;
}

}  // namespace spool::plant

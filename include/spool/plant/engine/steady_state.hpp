// Steady state of the mean value engine at a constant input. Design time (simulation).
//
// The model is integrated by ROS2 with a step that grows by 10 % per step from 1 ms up to
// 1 s. ROS2 is L-stable, so long steps damp every transient; with the Jacobian refreshed
// at each step, a long step is close to a damped Newton step on f(x) = 0. The run ends when
// every state moves by less than `tolerance` of its scale per second.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include "spool/expected.hpp"
#include "spool/plant/engine/mean_value_engine.hpp"
#include "spool/sim/rosenbrock.hpp"

namespace spool::plant {

struct EngineOperatingPoint {
  EngineState state;
  EngineSignals signals;
  double residual;  ///< max_i |dx_i/dt| / scale_i, 1/s
  int steps;
};

/// Typical magnitudes of the states: pressures 1e5 Pa, turbo speed 1e4 rad/s, throttle 100 %.
[[nodiscard]] inline EngineState engine_state_scale() noexcept {
  EngineState s;
  s << 1e5, 1e5, 1e5, 1e5, 1e5, 1e5, 1e4, 100.0;
  return s;
}

struct SteadyStateOptions {
  double tolerance = 1e-10;  ///< on the scaled residual, 1/s
  int max_steps = 2000;
  double initial_turbo_speed = 5000.0;  ///< rad/s
};

template <MeanValueEngineModel Engine>
[[nodiscard]] Expected<EngineOperatingPoint> steady_state(const Engine& engine, const EngineInput& u,
                                                          const SteadyStateOptions& o = {}) {
  const EngineState scale = engine_state_scale();
  EngineState x = engine.initial_state(u, o.initial_turbo_speed);
  sim::Ros2<engine_states> ros(scale, 1);
  const PreparedEngineInput prepared = engine.prepare(u);
  const auto f = [&](const EngineState& s) { return engine.derivative(s, prepared); };
  double h = 1e-3;
  for (int k = 1; k <= o.max_steps; ++k) {
    ros.step(x, h, f);
    const double r = (f(x).array() / scale.array()).abs().maxCoeff();
    if (!std::isfinite(r)) return make_error(Errc::not_converged, "steady_state: the state became non-finite");
    if (r < o.tolerance) return EngineOperatingPoint{x, engine.signals(x, u), r, k};
    h = std::min(1.1 * h, 1.0);
  }
  return make_error(Errc::not_converged, "steady_state: no steady state within " + std::to_string(o.max_steps) + " steps");
}

}  // namespace spool::plant

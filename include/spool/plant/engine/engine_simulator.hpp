// The mean value engine model in time: ROS2 steps of a fixed length with the input held over
// each (zero-order hold, as an ECU's outputs are). Plant simulation code: allocation-free per
// step. The Jacobian is refreshed every `jacobian_interval` steps and whenever the input
// changes by more than a small amount, since the stiff eigenvalues move with the throttle.
#pragma once

#include <cmath>

#include "spool/plant/engine/mean_value_engine.hpp"
#include "spool/plant/engine/steady_state.hpp"
#include "spool/sim/rosenbrock.hpp"

namespace spool::plant {

class EngineSimulator {
 public:
  explicit EngineSimulator(const MeanValueEngine& engine, double step = 1e-3, int jacobian_interval = 10) noexcept
      : engine_(engine), ros_(engine_state_scale(), jacobian_interval), h_(step) {
    x_ = engine_.initial_state(u_);
  }

  void set_state(const EngineState& x) noexcept {
    x_ = x;
    ros_.refresh();
  }
  /// Advances by `duration` (a whole number of steps, at least one) with `u` held.
  void advance(const EngineInput& u, double duration) noexcept {
    if (changed(u)) ros_.refresh();
    u_ = u;
    const auto f = [this](const EngineState& s) { return engine_.derivative(s, u_); };
    const long n = std::max(1L, std::lround(duration / h_));
    for (long k = 0; k < n; ++k) ros_.step(x_, h_, f);
    t_ += static_cast<double>(n) * h_;
  }

  [[nodiscard]] const EngineState& state() const noexcept { return x_; }
  [[nodiscard]] EngineSignals signals() const noexcept { return engine_.signals(x_, u_); }
  [[nodiscard]] double time() const noexcept { return t_; }
  [[nodiscard]] double step() const noexcept { return h_; }
  [[nodiscard]] const MeanValueEngine& engine() const noexcept { return engine_; }

 private:
  [[nodiscard]] bool changed(const EngineInput& u) const noexcept {
    return std::abs(u.throttle - u_.throttle) > 0.5 || std::abs(u.wastegate - u_.wastegate) > 0.01 ||
           std::abs(u.engine_speed - u_.engine_speed) > 1.0 || std::abs(u.bypass - u_.bypass) > 0.01;
  }

  const MeanValueEngine& engine_;
  sim::Ros2<engine_states> ros_;
  double h_;
  double t_ = 0.0;
  EngineInput u_{};
  EngineState x_;
};

}  // namespace spool::plant

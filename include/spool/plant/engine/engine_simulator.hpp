// The mean value engine model in time: ROS2 steps of a fixed length with the input held over
// each (zero-order hold, as an ECU's outputs are). Plant simulation code: allocation-free per
// step. The Jacobian is refreshed every `jacobian_interval` steps and whenever the input
// changes by more than a small amount, since the stiff eigenvalues move with the throttle.
#pragma once

#include <cmath>

#include "spool/detail/round_to_long.hpp"
#include "spool/plant/engine/mean_value_engine.hpp"
#include "spool/plant/engine/steady_state.hpp"
#include "spool/sim/rosenbrock.hpp"

namespace spool::plant {

/// `Engine`: a BasicMeanValueEngine with any choice of turbo models.
template <MeanValueEngineModel Engine>
class BasicEngineSimulator {
 public:
  explicit BasicEngineSimulator(const Engine& engine, double step = 1e-3, int jacobian_interval = 10) noexcept
      : engine_(engine), ros_(engine_state_scale(), jacobian_interval), h_(step) {
    x_ = engine_.initial_state(u_);
    prepared_ = engine_.prepare(u_);
  }

  void set_state(const EngineState& x) noexcept {
    x_ = x;
    ros_.refresh();
  }
  /// Restarts the clock (time() is 0 from now on).
  void reset_time() noexcept { t_ = 0.0; }
  /// Holds `u` from now on without advancing (the next step uses a fresh Jacobian).
  void set_input(const EngineInput& u) noexcept {
    u_ = u;
    prepared_ = engine_.prepare(u);
    ros_.refresh();
  }
  /// Advances by `duration` (a whole number of steps, at least one) with `u` held.
  void advance(const EngineInput& u, double duration) noexcept {
    if (changed(u)) ros_.refresh();
    u_ = u;
    prepared_ = engine_.prepare(u);
    const auto f = [this](const EngineState& s) { return engine_.derivative(s, prepared_); };
    const long n = std::max(1L, spool::detail::round_to_long(duration / h_));
    for (long k = 0; k < n; ++k) ros_.step(x_, h_, f);
    t_ += static_cast<double>(n) * h_;
  }

  /// One step of length `step()` with the wastegate moving linearly from `wastegate_from` to
  /// the position in `to` over it (first-order hold: a valve that moves during the step), the
  /// rest of `to` held.
  void advance_linear(double wastegate_from, const EngineInput& to) noexcept {
    if (changed(to)) ros_.refresh();
    u_ = to;
    prepared_ = engine_.prepare(to);
    const PreparedEngineInput start = engine_.with_wastegate(prepared_, wastegate_from);
    // f_t = df/du du/dt for the valve's motion, with df/du by a difference quotient taken
    // whenever the Jacobian is refreshed; f at the start serves the quotient and the first stage
    const EngineState f0 = engine_.derivative(x_, start);
    if (ros_.refresh_due()) {
      PreparedEngineInput moved = start;
      const double du = 1e-4 * engine_.parameters().wastegate_area;
      moved.wastegate_area += du;
      df_dwastegate_ = (engine_.derivative(x_, moved) - f0) / du;
    }
    const EngineState f_t = df_dwastegate_ * ((prepared_.wastegate_area - start.wastegate_area) / h_);
    ros_.step_from(
        x_, h_, f0, [&](const EngineState& s) { return engine_.derivative(s, start); },
        [this](const EngineState& s) { return engine_.derivative(s, prepared_); }, f_t);
    t_ += h_;
  }

  [[nodiscard]] const EngineState& state() const noexcept { return x_; }
  [[nodiscard]] EngineSignals signals() const noexcept { return engine_.signals(x_, u_); }
  [[nodiscard]] double time() const noexcept { return t_; }
  /// The input of the last advance(), as the model uses it (limited, with its derived terms).
  [[nodiscard]] const PreparedEngineInput& prepared_input() const noexcept { return prepared_; }
  [[nodiscard]] double step() const noexcept { return h_; }
  [[nodiscard]] const Engine& engine() const noexcept { return engine_; }

 private:
  [[nodiscard]] bool changed(const EngineInput& u) const noexcept {
    return std::abs(u.throttle - u_.throttle) > 0.5 || std::abs(u.wastegate - u_.wastegate) > 0.01 ||
           std::abs(u.engine_speed - u_.engine_speed) > 1.0 || std::abs(u.bypass - u_.bypass) > 0.01;
  }

  const Engine& engine_;
  sim::Ros2<engine_states> ros_;
  double h_;
  double t_ = 0.0;
  EngineInput u_{};
  PreparedEngineInput prepared_{};
  EngineState x_;
  EngineState df_dwastegate_ = EngineState::Zero();  // per m^2 of wastegate area
};

using EngineSimulator = BasicEngineSimulator<MeanValueEngine>;

}  // namespace spool::plant

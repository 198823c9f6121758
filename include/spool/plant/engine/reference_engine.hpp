// The coupled plant of turbocharged_engine.hpp integrated as one continuous system by an
// independent, adaptive integrator with tight tolerances: the reference that the fixed-step
// plant's accuracy is measured against. Same models (the engine's derivative, the actuator's
// acceleration), same coupling in continuous time instead of per step:
//
//   z = [engine state (8), valve position, valve velocity]
//   engine' = f(engine, input with the wastegate at the valve's position now)
//   valve'' = a(x, v, u(t - L), k_f (p_em - p_t) (1 + sum_i a_i sin(o_i theta(t) + phi_i)))
//
// integrated by Boost.Odeint's Dormand-Prince 5(4) with step-size control, stopping at every
// time the delayed motor input changes. Same sensors with the same seeds, sampled at the same
// instants. Simulation code, slow by design: a reference, not a plant to run experiments on.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>

#include <boost/numeric/odeint.hpp>

#include "spool/plant/engine/turbocharged_engine.hpp"

namespace spool::plant {

struct ReferenceEngineOptions {
  double relative_tolerance = 1e-10;
  double absolute_tolerance = 1e-10;  ///< in each state's own unit (Pa, rad/s, %, travel, travel/s)
};

/// `Engine`: a BasicMeanValueEngine with any choice of turbo models.
template <MeanValueEngineModel Engine>
class BasicReferenceEngine {
 public:
  using input = PlantInput;
  using measurement = EngineMeasurements;
  using State = std::array<double, engine_states + 2>;
  static constexpr std::size_t valve_position = engine_states, valve_velocity = engine_states + 1;

  /// The same options as the fixed-step plant it is the reference of.
  BasicReferenceEngine(const Engine& engine, const TurbochargedEngineOptions& o, const ReferenceEngineOptions& r = {})
      : engine_(engine), o_(o), r_(r), actuator_(o.actuator, o.pulsation), sensors_(o.sensors, o.actuator, o.seed) {}

  /// Starts an experiment at t = 0, as TurbochargedEngine::set_state does.
  void set_state(const EngineState& x, double wastegate_position, const PlantInput& u = {}) {
    t_ = crank_angle_ = applied_u_ = 0.0;
    pending_count_ = applied_count_ = 0;
    evaluations_ = 0;
    sensors_ = EngineSensors(o_.sensors, o_.actuator, o_.seed);
    for (int i = 0; i < engine_states; ++i) z_[static_cast<std::size_t>(i)] = x[i];
    z_[valve_position] = wastegate_position;
    z_[valve_velocity] = 0.0;
    sensors_.reset(sensed_signals(engine_, x, engine_.prepare(engine_input(u, wastegate_position)), wastegate_position));
  }

  /// Advances by dt (whole engine steps of the fixed-step plant, at whose ends the sensors sample).
  void advance(const PlantInput& u, double dt) {
    const double h = o_.engine_step;
    const long n = std::max(1L, std::lround(dt / h));
    const double we = std::isfinite(u.engine_speed) ? u.engine_speed : 0.0;
    const double duty = std::isfinite(u.wastegate_duty) ? std::clamp(u.wastegate_duty, 0.0, 1.0) : 0.5;
    for (long k = 0; k < n; ++k) {
      // the motor input applied from t + L on; the one before stays in force until then
      pending_[pending_count_++ % pending_.size()] = {t_ + o_.actuator.delay, duty - 0.5};
      const double t_end = t_ + h;
      while (true) {
        const Change* next = next_change();
        const double t_stop = next && next->time < t_end ? next->time : t_end;
        if (t_stop > t_) integrate(u, we, t_stop);
        if (next && next->time <= t_stop) {
          applied_u_ = next->u;
          ++applied_count_;
          continue;
        }
        break;
      }
      t_ = t_end;
      const double x_valve = z_[valve_position];
      sensors_.update(sensed_signals(engine_, engine_state(), engine_.prepare(engine_input(u, x_valve)), x_valve), h);
    }
  }

  [[nodiscard]] const EngineMeasurements& measurements() const noexcept { return sensors_.readings(); }
  [[nodiscard]] EngineState engine_state() const noexcept {
    EngineState x;
    for (int i = 0; i < engine_states; ++i) x[i] = z_[static_cast<std::size_t>(i)];
    return x;
  }
  [[nodiscard]] const State& state() const noexcept { return z_; }
  [[nodiscard]] double time() const noexcept { return t_; }
  /// Right-hand sides evaluated so far (the reference's cost).
  [[nodiscard]] long evaluations() const noexcept { return evaluations_; }

 private:
  struct Change {
    double time, u;
  };
  [[nodiscard]] const Change* next_change() const noexcept {
    return applied_count_ < pending_count_ ? &pending_[applied_count_ % pending_.size()] : nullptr;
  }

  void integrate(const PlantInput& u, double we, double t_stop) {
    namespace ode = boost::numeric::odeint;
    const double t_start = t_, angle_start = crank_angle_;
    const double u_motor = applied_u_;
    auto rhs = [&](const State& z, State& dz, double t) {
      ++evaluations_;
      EngineState x;
      for (int i = 0; i < engine_states; ++i) x[i] = z[static_cast<std::size_t>(i)];
      const EngineState dx = engine_.derivative(x, engine_input(u, z[valve_position]));
      for (int i = 0; i < engine_states; ++i) dz[static_cast<std::size_t>(i)] = dx[i];
      const double f_exh =
          o_.exhaust_force_per_pa * (x[p_em] - x[p_t]) * o_.pulsation.pulsation_at_angle(angle_start + we * (t - t_start));
      dz[valve_position] = z[valve_velocity];
      dz[valve_velocity] = actuator_.acceleration(z[valve_position], z[valve_velocity], u_motor, f_exh);
    };
    auto stepper = ode::make_controlled(r_.absolute_tolerance, r_.relative_tolerance, ode::runge_kutta_dopri5<State>());
    ode::integrate_adaptive(stepper, rhs, z_, t_, t_stop, std::min(1e-5, t_stop - t_));
    t_ = t_stop;
    crank_angle_ = angle_start + we * (t_stop - t_start);
  }

  const Engine& engine_;
  TurbochargedEngineOptions o_;
  ReferenceEngineOptions r_;
  ElectricActuator actuator_;  // its model only (acceleration), not its integrator
  EngineSensors sensors_;
  State z_{};
  std::array<Change, 1024> pending_{};
  std::size_t pending_count_ = 0, applied_count_ = 0;
  double applied_u_ = 0.0, t_ = 0.0, crank_angle_ = 0.0;
  long evaluations_ = 0;
};

using ReferenceEngine = BasicReferenceEngine<MeanValueEngine>;

}  // namespace spool::plant

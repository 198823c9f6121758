// The closed-loop plant: the mean value engine model with the electric wastegate actuator
// coupled in and the sensors of Table 4.1 (plus the intake-manifold pressure). Its input is
// what an ECU drives: throttle and the wastegate motor's PWM duty, with the engine speed,
// lambda and the ambient conditions prescribed; its output is what the ECU reads.
//
// Coupling, per engine step h (a fraction of the controller's period):
//   1. the exhaust force on the valve from the pressure drop across it (extrapolated linearly
//      over the step from the last two steps' starts),
//        f_exh(t) = k_f (p_em(t) - p_t),  p_em(t) = p_em + (p_em - p_t) sum_i a_i sin(o_i theta + phi_i),
//      the pulsations at the engine orders o_i (the firing frequency among them) riding on the
//      mean exhaust-manifold pressure, theta the crank angle (section 5.12);
//   2. the actuator (its own RK4 substeps) under the duty held over h;
//   3. the engine (one ROS2 step) with the valve moving from its position at the step's start
//      to that at its end (the stages see the valve where it is at their times);
//   4. the sensors, with the signals at the end of h.
// States: the engine's eight and the actuator's position and velocity (and its input delay).
// Simulation code: noexcept and allocation-free per advance().
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

#include "spool/detail/round_to_long.hpp"
#include "spool/plant/electric_actuator.hpp"
#include "spool/plant/engine/engine_simulator.hpp"
#include "spool/plant/sensor.hpp"

namespace spool::plant {

/// What the plant takes from the controller (and the prescribed conditions).
struct PlantInput {
  double throttle = 100.0;            ///< command, %
  double wastegate_duty = 0.5;        ///< PWM duty of the wastegate motor, 0.5 idle, above opens
  double engine_speed = 314.159;      ///< rad/s
  double lambda = 1.0;
  double ambient_pressure = 101300.0; ///< Pa
  double ambient_temperature = 293.0; ///< K
  double bypass = 0.0;                ///< compressor bypass valve, 0 closed, 1 open
};

/// The sensor readings (Table 4.1 and p_im), in SI units; the position as the raw sensor fraction.
struct EngineMeasurements {
  double wastegate_position;   ///< raw reading, fraction of the sensor's range
  double turbo_speed;          ///< rad/s
  double air_flow;             ///< kg/s
  double ambient_pressure;     ///< Pa
  double ambient_temperature;  ///< K
  double boost_pressure;       ///< p_ic, Pa
  double intake_pressure;      ///< p_im, Pa
};

/// Defaults: plausible production sensors (docs/plant/engine.md, "Sensors"), not measured ones.
struct EngineSensorParameters {
  /// gain and offset are those of the actuator's sensor (set from ElectricActuatorParameters)
  SensorParameters wastegate_position{0.0, 1e-3, 0.0005, 1.0 / 4095.0, 1.0, 0.0, 0.0, 1.0};
  SensorParameters turbo_speed{0.0005, 1e-3, 20.0};        ///< period counting over about a revolution
  SensorParameters air_flow{0.010, 1e-3, 2e-4};            ///< hot-film sensor, 10 ms
  SensorParameters ambient_pressure{0.1, 0.1, 50.0};
  SensorParameters ambient_temperature{5.0, 0.1, 0.2};     ///< a slow thermistor
  SensorParameters boost_pressure{0.001, 1e-3, 100.0};     ///< piezoresistive, 1 ms
  SensorParameters intake_pressure{0.001, 1e-3, 100.0};
};

/// The seven sensors together. Their input is the true signals in the layout of the readings,
/// the valve's position in travel (0 closed, 1 open): the position sensor maps it to its raw
/// reading with the actuator sensor's offset and gain.
class EngineSensors {
 public:
  EngineSensors(const EngineSensorParameters& p, const ElectricActuatorParameters& actuator, std::uint64_t seed) noexcept
      : position_(with_actuator_mapping(p.wastegate_position, actuator), seed * 8 + 1),
        speed_(p.turbo_speed, seed * 8 + 2),
        air_(p.air_flow, seed * 8 + 3),
        p_amb_(p.ambient_pressure, seed * 8 + 4),
        t_amb_(p.ambient_temperature, seed * 8 + 5),
        p_boost_(p.boost_pressure, seed * 8 + 6),
        p_intake_(p.intake_pressure, seed * 8 + 7) {}

  /// Every element settled at the true signals, a fresh sample taken.
  void reset(const EngineMeasurements& truth) noexcept {
    each(truth, [](Sensor& s, double v) { s.reset(v); });
  }
  /// The plant has advanced by h to the true signals `truth`.
  void update(const EngineMeasurements& truth, double h) noexcept {
    each(truth, [h](Sensor& s, double v) { s.update(v, h); });
  }
  [[nodiscard]] const EngineMeasurements& readings() const noexcept { return m_; }

 private:
  [[nodiscard]] static SensorParameters with_actuator_mapping(SensorParameters s, const ElectricActuatorParameters& a) noexcept {
    s.offset = a.raw_closed;
    s.gain = a.raw_open - a.raw_closed;
    return s;
  }
  template <class F>
  void each(const EngineMeasurements& v, F f) noexcept {
    f(position_, v.wastegate_position);
    f(speed_, v.turbo_speed);
    f(air_, v.air_flow);
    f(p_amb_, v.ambient_pressure);
    f(t_amb_, v.ambient_temperature);
    f(p_boost_, v.boost_pressure);
    f(p_intake_, v.intake_pressure);
    m_ = {position_.reading(), speed_.reading(),   air_.reading(),     p_amb_.reading(),
          t_amb_.reading(),    p_boost_.reading(), p_intake_.reading()};
  }

  Sensor position_, speed_, air_, p_amb_, t_amb_, p_boost_, p_intake_;
  EngineMeasurements m_{};
};

/// The engine model's input: the plant's, with the valve at `wastegate`.
[[nodiscard]] inline EngineInput engine_input(const PlantInput& u, double wastegate) noexcept {
  return {u.throttle, wastegate, u.bypass, u.engine_speed, u.lambda, u.ambient_pressure, u.ambient_temperature};
}

/// The true values of what the sensors measure, from the engine's state and prepared input.
template <MeanValueEngineModel Engine>
[[nodiscard]] EngineMeasurements sensed_signals(const Engine& engine, const EngineState& x, const PreparedEngineInput& u,
                                                double valve_position) noexcept {
  return {valve_position, x[w_tc], engine.air_filter_flow(x, u), u.p_amb, u.t_amb, x[p_ic], x[p_im]};
}

struct TurbochargedEngineOptions {
  double engine_step = 1e-3;  ///< s, ROS2 step of the engine (and the coupling interval)
  int jacobian_interval = 50;
  /// k_f, travel/s^2 per Pa of p_em - p_t: 20 travel/s^2 (5 % of the motor's authority) at the
  /// 36.6 kPa of 3000 rpm, wide-open throttle, wastegate at 0.3
  double exhaust_force_per_pa = 20.0 / 36.6e3;
  /// the default actuator, with RK4 substeps of 1 ms where it can reach neither stop nor rest
  ElectricActuatorParameters actuator = [] {
    ElectricActuatorParameters a;
    a.free_substep = 1e-3;
    return a;
  }();
  ExhaustPulsation pulsation{};  ///< orders, amplitudes (of p_em - p_t) and phases; mean and speed set here
  EngineSensorParameters sensors{};
  std::uint64_t seed = 1;        ///< of the sensors' noise (each sensor its own stream)
};

/// `Engine`: a BasicMeanValueEngine with any choice of turbo models.
template <MeanValueEngineModel Engine>
class BasicTurbochargedEngine {
 public:
  using input = PlantInput;
  using measurement = EngineMeasurements;

  explicit BasicTurbochargedEngine(const Engine& engine, const TurbochargedEngineOptions& o = {}) noexcept
      : o_(o),
        sim_(engine, o.engine_step, o.jacobian_interval),
        actuator_(o.actuator, o.pulsation, static_cast<std::uint32_t>(o.seed)),
        sensors_(o.sensors, o.actuator, o.seed) {
    reset_sensors();
  }

  /// Starts an experiment at t = 0 from an engine state and a valve position (at rest): the
  /// actuator's delay line and pulsation phase and the sensors' noise streams start afresh, the
  /// sensors settled at the state, so that every run from the same start is the same.
  void set_state(const EngineState& x, double wastegate_position, const PlantInput& u = {}) noexcept {
    actuator_ = ElectricActuator(o_.actuator, o_.pulsation, static_cast<std::uint32_t>(o_.seed));
    actuator_.set_position(wastegate_position);
    sensors_ = EngineSensors(o_.sensors, o_.actuator, o_.seed);
    sim_.set_input(engine_input(u, wastegate_position));
    sim_.set_state(x);
    sim_.reset_time();
    last_drop_ = NAN;
    reset_sensors();
  }

  /// Advances by dt (a whole number of engine steps, at least one) with `u` held.
  void advance(const PlantInput& u, double dt) noexcept {
    const double h = o_.engine_step;
    const long n = std::max(1L, spool::detail::round_to_long(dt / h));
    const double rpm = (std::isfinite(u.engine_speed) ? u.engine_speed : 0.0) * 30.0 / std::numbers::pi;
    for (long k = 0; k < n; ++k) {
      // the drop across the valve, extrapolated linearly over the step from the last two
      const EngineState& x = sim_.state();
      const double drop = x[p_em] - x[p_t];
      const double rate = std::isfinite(last_drop_) ? (drop - last_drop_) / h : 0.0;
      last_drop_ = drop;
      actuator_.set_exhaust(o_.exhaust_force_per_pa * drop, rpm, o_.exhaust_force_per_pa * rate);
      const double position_start = actuator_.position();
      actuator_.step(u.wastegate_duty, h);
      sim_.advance_linear(position_start, engine_input(u, actuator_.position()));
      sensors_.update(truth(), h);
    }
  }

  [[nodiscard]] const EngineMeasurements& measurements() const noexcept { return sensors_.readings(); }
  [[nodiscard]] const EngineState& engine_state() const noexcept { return sim_.state(); }
  [[nodiscard]] const ElectricActuator& actuator() const noexcept { return actuator_; }
  /// Blocks the wastegate valve between two positions (a seized shaft: lo = hi), for fault injection.
  void restrict_wastegate_travel(double lo, double hi) noexcept { actuator_.restrict_travel(lo, hi); }
  /// Sets the wastegate's Coulomb friction, travel/s^2 (a fouled shaft), for fault injection.
  void set_wastegate_friction(double coulomb) noexcept { actuator_.set_coulomb_friction(coulomb); }
  [[nodiscard]] const BasicEngineSimulator<Engine>& engine() const noexcept { return sim_; }
  [[nodiscard]] EngineSignals signals() const noexcept { return sim_.signals(); }
  [[nodiscard]] double time() const noexcept { return sim_.time(); }
  [[nodiscard]] const TurbochargedEngineOptions& options() const noexcept { return o_; }
  /// p_em with its pulsations now (the pressure that pushes on the valve), Pa.
  [[nodiscard]] double pulsating_exhaust_pressure() const noexcept {
    const EngineState& x = sim_.state();
    return x[p_t] + (x[p_em] - x[p_t]) * o_.pulsation.pulsation_at_angle(actuator_.crank_angle());
  }

 private:
  [[nodiscard]] EngineMeasurements truth() const noexcept {
    return sensed_signals(sim_.engine(), sim_.state(), sim_.prepared_input(), actuator_.position());
  }
  void reset_sensors() noexcept { sensors_.reset(truth()); }

  TurbochargedEngineOptions o_;
  BasicEngineSimulator<Engine> sim_;
  ElectricActuator actuator_;
  EngineSensors sensors_;
  double last_drop_ = NAN;  // p_em - p_t at the last step's start; NaN before the first
};

using TurbochargedEngine = BasicTurbochargedEngine<MeanValueEngine>;

}  // namespace spool::plant

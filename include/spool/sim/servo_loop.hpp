// Closed-loop simulation of a wastegate servo on the electric actuator model, and the
// open-loop travel time it is judged against. Design time (simulation): allocates traces.
#pragma once

#include <cmath>
#include <functional>
#include <vector>

#include "spool/servo/wastegate_servo.hpp"
#include "spool/plant/electric_actuator.hpp"

namespace spool::sim {

struct ServoTrace {
  std::vector<double> t, set_point, duty, position, measured, estimate, speed;
  std::vector<ServoMode> mode;
  std::vector<std::uint16_t> status;
};

namespace detail {
/// One sample after another, for at most n samples or until `done()` holds after one.
template <class T, class Done>
ServoTrace run_servo_samples(WastegateServo<T>& servo, plant::ElectricActuator& actuator,
                             const std::function<double(double)>& set_point, long n, double ts, Done done) {
  ServoTrace tr;
  for (long k = 0; k < n; ++k) {
    const double t = actuator.time();
    const double raw = actuator.sensor();
    const double r = set_point(t);
    const auto out = servo.step({units::Ratio<T>::from_value(static_cast<T>(r)), static_cast<T>(raw)});
    tr.t.push_back(t);
    tr.set_point.push_back(r);
    tr.duty.push_back(static_cast<double>(out.duty));
    tr.position.push_back(actuator.position());
    tr.measured.push_back(raw);
    tr.estimate.push_back(static_cast<double>(out.position.value()));
    tr.speed.push_back(actuator.velocity());
    tr.mode.push_back(out.mode);
    tr.status.push_back(out.status);
    actuator.step(static_cast<double>(out.duty), ts);
    if (done()) break;
  }
  return tr;
}
}  // namespace detail

/// Runs servo and actuator together for `duration` at the servo's sample time `ts`: each
/// sample reads the sensor, steps the servo, and holds its duty over the next sample.
template <class T>
ServoTrace run_servo(WastegateServo<T>& servo, plant::ElectricActuator& actuator, const std::function<double(double)>& set_point,
                     double duration, double ts) {
  return detail::run_servo_samples(servo, actuator, set_point, std::lround(duration / ts), ts, [] { return false; });
}

/// Runs the start-up search until it ends (running or fault) or `timeout` has passed; its trace.
template <class T>
ServoTrace run_search(WastegateServo<T>& servo, plant::ElectricActuator& actuator, double ts, double timeout = 10.0) {
  if (servo.mode() != ServoMode::searching) return {};
  return detail::run_servo_samples(servo, actuator, [](double) { return 0.5; }, std::lround(timeout / ts), ts,
                                   [&servo] { return servo.mode() != ServoMode::searching; });
}

/// The time the actuator takes from resting at one stop to touching the other at full PWM
/// (duty 1 towards open, 0 towards closed): the bound a servo's full-travel step is judged by.
inline double full_pwm_travel_time(const plant::ElectricActuatorParameters& p, const plant::ExhaustPulsation& exhaust,
                                   bool opening) {
  plant::ElectricActuatorParameters q = p;
  q.sensor_noise = 0.0;
  plant::ElectricActuator a(q, exhaust);
  a.set_position(opening ? 0.0 : 1.0);
  const double dt = 1e-4;
  for (int k = 0; k < 100000; ++k) {
    a.step(opening ? 1.0 : 0.0, dt);
    if (opening ? a.position() >= 1.0 : a.position() <= 0.0) return a.time();
  }
  return INFINITY;
}

}  // namespace spool::sim

// The controller of the closed-loop engine experiments: a PI on turbo speed sets the wastegate
// position, and the wastegate servo (Kalman observer, LQ feedback, end-stop search at start-up)
// drives the electric actuator to it; throttle, engine speed and the turbo-speed request come
// from a drive cycle. Until the servo has found its end stops the position request is "open".
//
// It is the load a real boost controller puts on the plant simulation at 1 kHz, with the
// servo's run-time step and a PID, so that the simulation's speed and accuracy are judged in
// closed loop; the boost controller itself (set point, outer loop, compensator) is composed in
// spool/control. Design time to build; operator() is noexcept and allocation-free.
#pragma once

#include <numbers>

#include "spool/control/pid.hpp"
#include "spool/expected.hpp"
#include "spool/plant/engine/drive_cycle.hpp"
#include "spool/plant/engine/turbocharged_engine.hpp"
#include "spool/servo/wastegate_servo.hpp"

namespace spool::sim {

struct TurboSpeedLoopOptions {
  units::Time<double> sample_time = units::ms(1.0);
  /// wastegate travel per rad/s of turbo-speed error (negative: closing raises the speed): IMC
  /// for T_t of about 0.5 s and a gain of about -2e4 rad/s per unit of travel, lambda 0.3 s
  PidParameters speed{-8e-5, 0.5, 0.0};
  WastegateServoOptions servo{};
};

class TurboSpeedLoop {
 public:
  /// The servo is designed for the actuator's motor model (3.38).
  [[nodiscard]] static Expected<TurboSpeedLoop> design(const plant::ElectricActuatorParameters& actuator,
                                                       const plant::DriveCycle& cycle, const TurboSpeedLoopOptions& o = {}) {
    WastegateServoOptions so = o.servo;
    so.sample_time = o.sample_time;
    auto servo = design_wastegate_servo<double>(
        {actuator.gain, units::seconds(actuator.time_constant), units::seconds(actuator.delay)}, so);
    if (!servo) return make_error(servo.error().code, "TurboSpeedLoop: " + servo.error().message);
    auto pi = design_pid<double>(o.speed, PidOptions{o.sample_time, 0.1, 0.0, 1.0, false, 1.0});
    if (!pi) return make_error(pi.error().code, "TurboSpeedLoop: speed loop: " + pi.error().message);
    return TurboSpeedLoop(*servo, *pi, cycle);
  }

  [[nodiscard]] plant::PlantInput operator()(const plant::EngineMeasurements& m, double t) noexcept {
    const plant::DrivePoint p = cycle_->at(t);
    double request = 1.0;
    if (servo_.mode() == ServoMode::running) {
      request = pi_.step({units::Ratio<double>::from_value(p.turbo_speed), units::Ratio<double>::from_value(m.turbo_speed)}).u.value();
    } else {
      pi_.reset(units::Ratio<double>::from_value(1.0));
    }
    last_ = servo_.step({units::Ratio<double>::from_value(request), m.wastegate_position});
    position_request_ = request;
    plant::PlantInput u;
    u.throttle = p.throttle;
    u.wastegate_duty = last_.duty;
    u.engine_speed = p.engine_speed_rpm * std::numbers::pi / 30.0;
    return u;
  }

  [[nodiscard]] const WastegateServo<double>& servo() const noexcept { return servo_; }
  [[nodiscard]] double position_request() const noexcept { return position_request_; }
  [[nodiscard]] const WastegateServo<double>::output& last_servo_output() const noexcept { return last_; }

 private:
  TurboSpeedLoop(const WastegateServo<double>& s, const Pid<double>& p, const plant::DriveCycle& c) noexcept
      : servo_(s), pi_(p), cycle_(&c) {}
  WastegateServo<double> servo_;
  Pid<double> pi_;
  const plant::DriveCycle* cycle_;
  WastegateServo<double>::output last_{};
  double position_request_ = 1.0;
};

}  // namespace spool::sim

// The inner loop of the cascade (Fig. 4.11, Fig. 4.20): a PID on turbo speed whose output
// is a virtual speed u~, turned into a wastegate position by a compensator's inverse
// f_turb^-1, with anti-windup through f_turb of the position actually commanded.
//
//   u~[k]   = PID(N_ref - N_t)                      (4.46), in rad/s
//   u_wg[k] = f_turb^-1(u~[k], operating point)      clamped to the travel (4.36) or (4.32)
//   the PID's integrator takes f_turb(u_wg[k]) - u~[k] when the inverse saturated (Fig. 4.20)
//
// That is SpeedLoopStructure::feedback, the thesis' loop. SpeedLoopStructure::reference_feedforward
// adds the reference to the virtual signal and replaces the back-calculation by conditional
// integration:
//   I[k]    += R[k] - R[k-1]    before the PID's step, R = N_ref clamped to the PID's output
//                               range, so that
//   u~[k]    = R[k] + PID(N_ref - N_t)   the PID's integrator holding R plus its own integral
//   the PID's integrator stands still while f_turb^-1 held the wastegate at a stop on the
//   last step and the error pushes further towards it
// After reset() the integrator starts from its reset value and the first reference is added
// whole; after the bumpless reset(position) the integrator holds f_turb(position) and the
// feedforward counts from the first reference on. It needs integral action (a finite Ti): the
// feedforward lives in the integrator.
// f_turb^-1 makes the static gain from u~ to N_t one, so N_ref is the exact steady input for a
// new reference. After a large step the wastegate stays shut until the speed is near its
// reference and then goes to the new position. In the feedback loop it reopens early: its
// integrator still holds the old speed, and the back-calculation pulls it towards
// f_turb(0) - P while the wastegate is shut, so the wastegate opens as soon as P falls. The
// feedforward enters through the integrator: a bumpless reset and the PID's own limits act on
// the sum. The structure is a template parameter: the feedback loop's step is the one it had
// before the structure existed (it carries three members of state it does not use).
//
// The compensator is a type parameter: EmpiricalCompensator<T> or PhysicalCompensator<T, ...>,
// or anything that models spool::Compensator. The virtual signal's limits are the PID's
// output limits (typically [0, the turbo's maximum speed]); the compensator's range at the
// operating point, which moves with the air flow, is enforced by the inverse.
#pragma once

#include <cmath>
#include <concepts>

#include "spool/block.hpp"
#include "spool/compensator/compensator.hpp"
#include "spool/control/pid.hpp"
#include "spool/detail/limits.hpp"
#include "spool/expected.hpp"
#include "spool/units.hpp"

namespace spool {

enum class SpeedLoopStructure { feedback, reference_feedforward };

template <Compensator C, SpeedLoopStructure S = SpeedLoopStructure::feedback>
class SpeedController {
 public:
  using scalar = typename C::scalar;
  using compensator_type = C;
  static constexpr SpeedLoopStructure structure = S;
  using pid_type = Pid<scalar, units::si::angular_velocity>;

  struct input {
    units::AngularVelocity<scalar> reference;    ///< N_t,ref (omega_ref of the cascade)
    units::AngularVelocity<scalar> measurement;  ///< N_t from the speed sensor
    CompensatorInput<scalar> operating_point;
  };
  struct output {
    units::Ratio<scalar> position;                 ///< u_wg in [0, 1], 0 closed
    units::AngularVelocity<scalar> virtual_speed;  ///< f_turb(u_wg): the PID output actually realised
    CompensatorSaturation saturation;
  };

  SpeedController() noexcept = default;
  SpeedController(const pid_type& pid, const C& compensator) noexcept : pid_(pid), compensator_(compensator) {
    start_from_integrator();
  }

  [[nodiscard]] output step(const input& in) noexcept {
    if constexpr (S == SpeedLoopStructure::feedback) {
      const auto v = pid_.step({in.reference, in.measurement});
      const auto inv = compensator_.inverse(v.u, in.operating_point);
      pid_.track(inv.speed);
      return {inv.position, inv.speed, inv.saturation};
    } else {
      const scalar r = in.reference.value();
      if (std::isfinite(r)) {
        const auto& c = pid_.coefficients();
        const scalar rc = detail::clamp(r, c.u_min, c.u_max);
        if (primed_) pid_.shift(units::AngularVelocity<scalar>::from_value(rc - last_reference_));
        last_reference_ = rc;
        primed_ = true;
      }
      const scalar e = r - in.measurement.value();
      const bool hold = (last_saturation_ == CompensatorSaturation::closed && e > 0) ||
                        (last_saturation_ == CompensatorSaturation::open && e < 0);
      const auto v = hold ? pid_.step_held({in.reference, in.measurement}) : pid_.step({in.reference, in.measurement});
      const auto inv = compensator_.inverse(v.u, in.operating_point);
      last_saturation_ = inv.saturation;
      return {inv.position, inv.speed, inv.saturation};
    }
  }

  /// Ports for spool::cascade (spool/compose/ports.hpp).
  static constexpr auto& reference_of(input& in) noexcept { return in.reference; }
  static constexpr const auto& command_of(const output& out) noexcept { return out.position; }

  void reset() noexcept {
    pid_.reset();
    start_from_integrator();
  }
  /// Bumpless start at a known position: the integrator takes f_turb(position) (and, with the
  /// reference fed forward, the first reference is not added to it).
  void reset(units::Ratio<scalar> position, const CompensatorInput<scalar>& op) noexcept {
    pid_.reset(compensator_.speed(position, op));
    primed_ = false;
    last_saturation_ = CompensatorSaturation::none;
  }

  [[nodiscard]] const pid_type& pid() const noexcept { return pid_; }
  [[nodiscard]] const C& compensator() const noexcept { return compensator_; }

 private:
  /// The first reference is added to the integrator whole.
  void start_from_integrator() noexcept {
    last_reference_ = pid_.integrator();
    primed_ = true;
    last_saturation_ = CompensatorSaturation::none;
  }

  pid_type pid_{};
  C compensator_{};
  // of the reference_feedforward structure only
  scalar last_reference_{0};
  bool primed_{false};
  CompensatorSaturation last_saturation_{CompensatorSaturation::none};
};

/// The speed loop from PID parameters (e.g. imc_pid() of the identified G_0,t (4.40)-(4.44))
/// and a designed compensator.
template <SpeedLoopStructure S = SpeedLoopStructure::feedback, Compensator C>
[[nodiscard]] Expected<SpeedController<C, S>> design_speed_controller(const PidParameters& p, const PidOptions& o,
                                                                      const C& compensator) {
  auto pid = design_pid<typename C::scalar, units::si::angular_velocity>(p, o);
  if (!pid) return make_error(pid.error().code, "design_speed_controller: " + pid.error().message);
  if constexpr (S == SpeedLoopStructure::reference_feedforward) {
    if (!std::isfinite(p.Ti))
      return make_error(Errc::invalid_argument,
                        "design_speed_controller: the reference-feedforward structure needs integral action (a finite Ti): "
                        "the feedforward is carried by the integrator");
  }
  return SpeedController<C, S>(*pid, compensator);
}

}  // namespace spool

// The inner loop of the cascade (Fig. 4.11, Fig. 4.20): a PID on turbo speed whose output
// is a virtual speed u~, turned into a wastegate position by a compensator's inverse
// f_turb^-1, with anti-windup through f_turb of the position actually commanded.
//
//   u~[k]   = PID(N_ref - N_t)                      (4.46), in rad/s
//   u_wg[k] = f_turb^-1(u~[k], operating point)      clamped to the travel (4.36) or (4.32)
//   the PID's integrator takes f_turb(u_wg[k]) - u~[k] when the inverse saturated (Fig. 4.20)
//
// The compensator is a type parameter: EmpiricalCompensator<T> or PhysicalCompensator<T, ...>,
// or anything that models spool::Compensator. The virtual signal's limits are the PID's
// output limits (typically [0, the turbo's maximum speed]); the compensator's range at the
// operating point, which moves with the air flow, is enforced by the inverse.
#pragma once

#include <concepts>

#include "spool/block.hpp"
#include "spool/compensator/compensator.hpp"
#include "spool/control/pid.hpp"
#include "spool/expected.hpp"
#include "spool/units.hpp"

namespace spool {

template <Compensator C>
class SpeedController {
 public:
  using scalar = typename C::scalar;
  using compensator_type = C;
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
  SpeedController(const pid_type& pid, const C& compensator) noexcept : pid_(pid), compensator_(compensator) {}

  [[nodiscard]] output step(const input& in) noexcept {
    const auto v = pid_.step({in.reference, in.measurement});
    const auto inv = compensator_.inverse(v.u, in.operating_point);
    pid_.track(inv.speed);
    return {inv.position, inv.speed, inv.saturation};
  }

  /// Ports for spool::cascade (spool/compose/ports.hpp).
  static constexpr auto& reference_of(input& in) noexcept { return in.reference; }
  static constexpr const auto& command_of(const output& out) noexcept { return out.position; }

  void reset() noexcept { pid_.reset(); }
  /// Bumpless start at a known position: the integrator takes f_turb(position).
  void reset(units::Ratio<scalar> position, const CompensatorInput<scalar>& op) noexcept {
    pid_.reset(compensator_.speed(position, op));
  }

  [[nodiscard]] const pid_type& pid() const noexcept { return pid_; }
  [[nodiscard]] const C& compensator() const noexcept { return compensator_; }

 private:
  pid_type pid_{};
  C compensator_{};
};

/// The speed loop from PID parameters (e.g. imc_pid() of the identified G_0,t (4.40)-(4.44))
/// and a designed compensator.
template <Compensator C>
[[nodiscard]] Expected<SpeedController<C>> design_speed_controller(const PidParameters& p, const PidOptions& o,
                                                                   const C& compensator) {
  auto pid = design_pid<typename C::scalar, units::si::angular_velocity>(p, o);
  if (!pid) return make_error(pid.error().code, "design_speed_controller: " + pid.error().message);
  return SpeedController<C>(*pid, compensator);
}

}  // namespace spool

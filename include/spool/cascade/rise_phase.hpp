// A rise phase for the outer loop's F_boost (a choice beyond the thesis;
// docs/cascade/boost_controller.md, "The rise phase"): WithRisePhase<FBoost> is F_boost with it,
// in BoostLoop's place for F_boost, so that a cascade without it carries none of its code.
//
// A request that rises to more than `threshold` above the measured boost starts the phase. In it
// F_boost is held (its integrator stands still, its P and D act on) and its output carries
//
//   e / K_p,   e = p_ref - p_ic
//
// K_p the boost path's gain of (5.1): the turbo speed the error still needs, so that omega_ref
// = omega_ff + omega_comp lies above the turbo speed and the speed loop keeps the wastegate shut.
// The phase ends at the first sample where
//
//   e <= T_h dp_ic/dt     dp_ic/dt = (p_ic[k] - p_ic[k-2]) / (2 Ts)
//
// the boost will rise by the rest within the horizon T_h, which stands for the servo's opening and
// the boost's lag; or where e <= 0; or where the boost has stopped rising (dp_ic/dt <= 0) after
// `min_samples` of the phase; or after `max_samples` whatever the boost does. Then F_boost runs on
// as before. A Pid does so from the integrator it held. A ConditionalIntegrator does not: its
// reset of (4.26) acts while held, and the phase (the wastegate shut, the boost short) is what
// triggers it, so after `hold_samples` of the phase its integrator is zero. It is a switching rule
// in the manner of a time-optimal control: shut until the switch, then the loops.
//
// While the phase lasts the wrapper passes no anti-windup (track) to F_boost: the limits cut the
// phase's term, not F_boost's output.
//
// Ports:   as F_boost's: input { reference p_ref, measurement p_ic (, wastegate_position) },
//          output { correction (F_boost's command, with the phase's term), rising }
// Run time: a non-finite p_ref or p_ic ends the phase (F_boost's own control, which holds its
// output on such an input, takes over) and leaves the history of both alone, so that a request
// step on a bad sample starts the phase at the next good one. After reset() (which the cascade
// does while the servo searches or a supervisor holds the wastegate) the history is unknown and
// a request already standing starts no phase. In the phase the output is F_boost's held output
// plus a finite term.
#pragma once

#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>

#include "spool/block.hpp"
#include "spool/compose/ports.hpp"
#include "spool/units.hpp"

namespace spool {

/// The rise phase's parameters (above). A gain, horizon or sample time that is not positive and
/// finite, or a threshold that is not finite, leaves the phase out: the wrapper is then F_boost.
struct RisePhaseParameters {
  double boost_gain = 0;                                 ///< K_p of (5.1), Pa per rad/s
  units::Time<double> horizon = units::seconds(0.0);     ///< T_h: ends once e <= T_h dp_ic/dt
  units::Pressure<double> threshold = units::kPa(10.0);  ///< a rising request this far above p_ic starts it
  units::Time<double> sample_time = units::ms(10.0);     ///< the loop's period, for dp_ic/dt
  std::uint32_t min_samples = 5;                         ///< before a boost that stopped rising ends it
  std::uint32_t max_samples = 300;                       ///< the phase ends after these, whatever the boost does
};

namespace detail {
template <class C>
concept rise_phase_correction = Block<C> && names_command_port<C> && requires(C& c, const typename C::input& in) {
  { in.reference } -> std::convertible_to<units::Pressure<typename C::scalar>>;
  { in.measurement } -> std::convertible_to<units::Pressure<typename C::scalar>>;
  c.step_held(in);
};
}  // namespace detail

template <class FBoost>
class WithRisePhase {
  static_assert(detail::rise_phase_correction<FBoost>,
                "spool::WithRisePhase: F_boost must be a block on boost pressure (`reference`, `measurement`) with "
                "step_held() and a command port (Pid or ConditionalIntegrator).");

 public:
  using scalar = typename FBoost::scalar;
  using inner_type = FBoost;
  using input = typename FBoost::input;
  using command = command_type<FBoost>;
  struct output {
    command correction;  ///< F_boost's command, with e / K_p in the phase
    bool rising;         ///< this sample is in the rise phase
  };

  WithRisePhase() noexcept = default;
  WithRisePhase(const FBoost& f_boost, const RisePhaseParameters& p) noexcept : f_boost_(f_boost) {
    // in the scalar type: a gain or rate scale that is 0, negative, NaN or beyond its range leaves the phase out
    const auto g = static_cast<scalar>(1.0 / p.boost_gain), h = static_cast<scalar>(p.horizon.value()),
               r = static_cast<scalar>(0.5 / p.sample_time.value()), pt = static_cast<scalar>(p.threshold.value());
    if (std::isfinite(g) && g > 0 && std::isfinite(h) && h > 0 && std::isfinite(r) && r > 0 && std::isfinite(pt)) {
      gain_ = g;
      horizon_ = h;
      rate_scale_ = r;
      threshold_ = pt;
      min_samples_ = p.min_samples;
      max_samples_ = p.max_samples < 1000000u ? p.max_samples : 1000000u;
    }
  }

  [[nodiscard]] output step(const input& in) noexcept {
    return update(in) ? phase(in) : output{FBoost::command_of(f_boost_.step(in)), false};
  }
  /// F_boost's step_held(), in or out of the phase.
  [[nodiscard]] output step_held(const input& in) noexcept {
    return update(in) ? phase(in) : output{FBoost::command_of(f_boost_.step_held(in)), false};
  }
  /// The anti-windup, passed on to F_boost outside the phase.
  void track(command applied) noexcept requires requires(FBoost& f) { f.track(applied); }
  {
    if (!rising_) f_boost_.track(applied);
  }

  void reset() noexcept {
    f_boost_.reset();
    rising_ = false;
    boost_last_ = boost_before_ = request_last_ = std::numeric_limits<scalar>::quiet_NaN();
  }

  static constexpr auto& reference_of(input& in) noexcept { return FBoost::reference_of(in); }
  static constexpr const command& command_of(const output& out) noexcept { return out.correction; }

  [[nodiscard]] const FBoost& inner() const noexcept { return f_boost_; }
  /// Whether the last step was in the rise phase.
  [[nodiscard]] bool rising() const noexcept { return rising_; }
  /// Whether it has a rise phase (a positive gain and horizon).
  [[nodiscard]] bool has_rise_phase() const noexcept { return gain_ > 0; }

 private:
  // F_boost held, e / K_p added
  [[nodiscard]] output phase(const input& in) noexcept {
    const scalar held = FBoost::command_of(f_boost_.step_held(in)).value();
    const scalar e = in.reference.value() - in.measurement.value();
    return {command::from_value(held + e * gain_), true};
  }

  // starts and ends the phase on this sample; whether the sample is in it
  [[nodiscard]] bool update(const input& in) noexcept {
    if (!(gain_ > 0)) return false;
    const scalar p = in.measurement.value(), p_ref = in.reference.value(), e = p_ref - p;
    if (!std::isfinite(e)) {
      rising_ = false;
    } else {
      if (!rising_ && p_ref > request_last_ && e > threshold_) {
        rising_ = true;
        samples_ = 0;
      }
      if (rising_) {
        if (samples_ <= max_samples_) ++samples_;
        const scalar rate = (p - boost_before_) * rate_scale_;
        const bool coasts = e <= horizon_ * rate;  // false while the rate is not known (NaN)
        const bool stalled = samples_ > min_samples_ && !(rate > scalar(0));
        if (e <= scalar(0) || coasts || stalled || samples_ > max_samples_) rising_ = false;
      }
      boost_before_ = boost_last_;
      boost_last_ = p;
      request_last_ = p_ref;
    }
    return rising_;
  }

  FBoost f_boost_{};
  // 1 / K_p (0: no phase), T_h, the threshold, 1 / (2 Ts) for the rate over two samples
  scalar gain_{0}, horizon_{0}, threshold_{0}, rate_scale_{0};
  std::uint32_t min_samples_{0}, max_samples_{0}, samples_{0};
  bool rising_ = false;
  scalar boost_last_{std::numeric_limits<scalar>::quiet_NaN()};
  scalar boost_before_{std::numeric_limits<scalar>::quiet_NaN()};
  scalar request_last_{std::numeric_limits<scalar>::quiet_NaN()};
};

}  // namespace spool

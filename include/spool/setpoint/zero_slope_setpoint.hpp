// The zero-slope turbo-speed set point (4.15)-(4.17).
//
// Eriksson et al. (2016) found, over 305 compressor maps, that the zero-slope line (each
// speed line's highest pressure ratio) follows
//   (Pi_Z - 1) / (Pi_c,max - 1) = N_norm^e,   N_norm = N_corr / N_max,map,   e = 2.29       (4.15)
// so that the corrected speed for a requested pressure ratio is
//   N_corr = N_max,map ((Pi - 1) / (Pi_c,max - 1))^(1/e)                                   (4.16)
// and w = 2 pi N (4.17), here taken back from corrected to physical speed with the inlet
// temperature (3.5). It needs only the map's highest speed and pressure ratio, and no mass
// flow. Since the zero-slope line is the lowest speed that gives a pressure ratio, it does
// not overestimate the speed (and so risk surge); the boost loop adds what is missing.
// The exponent defaults to 2.29 and can be estimated from a map's zero-slope points with
// estimate_zero_slope_exponent(): least squares on the relative speed error of (4.16),
// limited so that no zero-slope point is overestimated by more than 2 % (configurable).
//
// Ports: SetpointInput -> SetpointOutput; the mass-flow request is not used. A non-finite
// input holds the last set point; the output stays within [0, max_speed].
#pragma once

#include <cmath>
#include <concepts>
#include <limits>
#include <string>
#include <vector>

#include "spool/block.hpp"
#include "spool/detail/limits.hpp"
#include "spool/expected.hpp"
#include "spool/maps/map_data.hpp"
#include "spool/setpoint/setpoint_ports.hpp"

namespace spool {

struct ZeroSlopeParameters {
  units::AngularVelocity<double> max_map_speed;  ///< N_max,map, corrected
  double max_pressure_ratio;                     ///< Pi_c,max of the map
  units::Temperature<double> reference_temperature;
  double exponent = 2.29;
};

template <std::floating_point T>
class ZeroSlopeSetpoint {
 public:
  using scalar = T;
  using input = SetpointInput<T>;
  using output = SetpointOutput<T>;

  ZeroSlopeSetpoint() noexcept = default;
  ZeroSlopeSetpoint(const ZeroSlopeParameters& p, units::AngularVelocity<double> max_speed) noexcept
      : w_max_(static_cast<T>(p.max_map_speed.value())), inv_span_(static_cast<T>(1.0 / (p.max_pressure_ratio - 1.0))),
        inv_exponent_(static_cast<T>(1.0 / p.exponent)), t_ref_(static_cast<T>(p.reference_temperature.value())) {
    held_.set_ceiling(max_speed.value());
  }

  /// (4.16) in corrected speed, for a pressure ratio >= 1.
  [[nodiscard]] T corrected_speed(T pressure_ratio) const noexcept {
    return w_max_ * std::pow(detail::max((pressure_ratio - T(1)) * inv_span_, T(0)), inv_exponent_);
  }

  [[nodiscard]] output step(const input& in) noexcept {
    const T p01 = in.inlet_pressure.value(), t01 = in.inlet_temperature.value();
    const T pi = in.boost_pressure_request.value() / p01;
    if (!(p01 > T(0)) || !(t01 > T(0)) || !std::isfinite(pi) || !std::isfinite(t01))
      return held_.emit(std::numeric_limits<T>::quiet_NaN());
    return held_.emit(corrected_speed(pi) * std::sqrt(t01 / t_ref_));
  }
  /// Ports for spool::cascade (spool/compose/ports.hpp).
  static constexpr auto& reference_of(input& in) noexcept { return in.boost_pressure_request; }
  static constexpr const auto& command_of(const output& out) noexcept { return out.turbo_speed; }

  void reset() noexcept { held_.last = T(0); }

  /// What the step uses: (4.16) as N_max,map ((Pi - 1) / (Pi_c,max - 1))^(1/e) with the
  /// reciprocals taken at construction, the reference temperature, and the speed ceiling.
  struct Coefficients {
    T max_map_speed, inv_pressure_ratio_span, inv_exponent, reference_temperature, max_speed;
  };
  [[nodiscard]] Coefficients coefficients() const noexcept { return {w_max_, inv_span_, inv_exponent_, t_ref_, held_.max_speed}; }

 private:
  T w_max_{0}, inv_span_{1}, inv_exponent_{T(1) / T(2.29)}, t_ref_{298};
  detail::HeldSetpoint<T> held_{};
};

/// The block for (4.16) and a speed ceiling, checked.
template <std::floating_point T>
[[nodiscard]] Expected<ZeroSlopeSetpoint<T>> design_zero_slope_setpoint(const ZeroSlopeParameters& p,
                                                                        units::AngularVelocity<double> max_speed) {
  const double w = p.max_map_speed.value(), t = p.reference_temperature.value();
  if (!std::isfinite(w) || !std::isfinite(p.max_pressure_ratio) || !std::isfinite(p.exponent) || !std::isfinite(t) ||
      !std::isfinite(max_speed.value()))
    return make_error(Errc::not_finite, "design_zero_slope_setpoint: every parameter must be finite");
  if (!(w > 0) || !(p.max_pressure_ratio > 1) || !(p.exponent > 0) || !(t > 0) || !(max_speed.value() > 0))
    return make_error(Errc::invalid_argument,
                      "design_zero_slope_setpoint: N_max, the exponent, T_ref and the ceiling must be positive and Pi_max above 1");
  return ZeroSlopeSetpoint<T>(p, max_speed);
}

/// The zero-slope points of a map: each speed line's highest pressure ratio.
struct ZeroSlopePoint {
  units::AngularVelocity<double> corrected_speed;
  double pressure_ratio;
};

[[nodiscard]] inline std::vector<ZeroSlopePoint> zero_slope_points(const CompressorMap& map) {
  std::vector<ZeroSlopePoint> z;
  for (const auto& l : map.lines) {
    double top = 0;
    for (const auto& p : l.points) top = detail::max(top, p.pressure_ratio);
    z.push_back({l.corrected_speed, top});
  }
  return z;
}

/// N_max,map, Pi_c,max and the exponent of (4.15) estimated from the map's zero-slope points.
/// The exponent minimises the relative speed error of (4.16) over those points, subject to
/// (4.16) overestimating none of them by more than `max_overestimate` (a set point above the
/// zero-slope line risks surge): e = min(e_ls, e_limit), where e_limit is the largest
/// exponent that keeps the limit (the overestimate grows with e below Pi_max).
struct ZeroSlopeEstimate {
  ZeroSlopeParameters parameters;
  double least_squares_exponent;  ///< e_ls, without the limit
  double worst_overestimate;      ///< of (4.16) with the chosen exponent, as a fraction
};

[[nodiscard]] inline Expected<ZeroSlopeEstimate> estimate_zero_slope_exponent(const CompressorMap& map,
                                                                             double max_overestimate = 0.02) {
  const auto z = zero_slope_points(map);
  if (z.size() < 2)
    return make_error(Errc::invalid_argument, "estimate_zero_slope_exponent: " + map.source + ": at least two speed lines are needed");
  if (!(max_overestimate >= 0) || !std::isfinite(max_overestimate))
    return make_error(Errc::invalid_argument, "estimate_zero_slope_exponent: the overestimate limit must be finite and >= 0");
  double w_max = 0, pi_max = 0;
  for (const auto& l : map.lines) {
    w_max = detail::max(w_max, l.corrected_speed.value());
    for (const auto& p : l.points) pi_max = detail::max(pi_max, p.pressure_ratio);
  }
  if (!(pi_max > 1) || !(w_max > 0))
    return make_error(Errc::invalid_argument, "estimate_zero_slope_exponent: " + map.source + ": no pressure ratio above 1");
  for (const auto& p : z)
    if (!(p.pressure_ratio > 1) || !(p.corrected_speed.value() > 0))
      return make_error(Errc::invalid_argument, "estimate_zero_slope_exponent: " + map.source + ": a speed line has no pressure ratio above 1");
  auto speed_errors = [&](double e, double& sum_sq, double& worst_over) {
    sum_sq = 0;
    worst_over = -INFINITY;
    for (const auto& p : z) {
      const double w = w_max * std::pow((p.pressure_ratio - 1) / (pi_max - 1), 1.0 / e);
      const double r = w / p.corrected_speed.value() - 1.0;
      sum_sq += r * r;
      worst_over = detail::max(worst_over, r);
    }
  };
  // least squares: a scan, then golden-section refinement around the best cell
  double e_ls = 1.0, best = INFINITY, ss = 0, over = 0;
  for (double e = 0.5; e <= 6.0; e += 0.01) {
    speed_errors(e, ss, over);
    if (ss < best) {
      best = ss;
      e_ls = e;
    }
  }
  double lo = e_ls - 0.01, hi = e_ls + 0.01;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int i = 0; i < 80; ++i) {
    const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    double sa, sb;
    speed_errors(a, sa, over);
    speed_errors(b, sb, over);
    (sa < sb ? hi : lo) = (sa < sb ? b : a);
  }
  e_ls = 0.5 * (lo + hi);
  // the limit: bisection for the largest exponent whose worst overestimate is within the bound
  double e = e_ls;
  speed_errors(e, ss, over);
  if (over > max_overestimate) {
    double ok = 0.5, bad = e;
    for (int i = 0; i < 100; ++i) {
      const double mid = 0.5 * (ok + bad);
      speed_errors(mid, ss, over);
      (over > max_overestimate ? bad : ok) = mid;
    }
    e = ok;
    speed_errors(e, ss, over);
    if (over > max_overestimate * (1 + 1e-9))
      return make_error(Errc::invalid_argument,
                        "estimate_zero_slope_exponent: " + map.source + ": no exponent keeps every zero-slope point within " +
                            std::to_string(100 * max_overestimate) +
                            " % (the highest pressure ratio is not on the fastest speed line?)");
  }
  return ZeroSlopeEstimate{ZeroSlopeParameters{units::rad_per_s(w_max), pi_max, map.reference.temperature, e}, e_ls, over};
}

static_assert(assert_block<ZeroSlopeSetpoint<float>>());
static_assert(assert_block<ZeroSlopeSetpoint<double>>());

}  // namespace spool

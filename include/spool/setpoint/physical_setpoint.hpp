// The physical turbo-speed set point (4.12)-(4.13).
//
// From Euler's turbine equation with friction and incidence losses (Eriksson and Nielsen 2014):
//   rho c_p T_1 (Pi_c^((gamma-1)/gamma) - 1) = c1 w^2 + c2 m w + c3 m^2                 (4.12)
// solved for the turbo speed:
//   w = -c2/(2 c1) m + sqrt((c2/(2 c1) m)^2 - (c3 m^2 - rho c_p T_1 (Pi_c^k - 1)) / c1)     (4.13)
// with rho = p_01 / (R T_01) and Pi_c = p_02,SP / p_01. A negative discriminant or speed
// (a request below what the flow alone gives) is taken to zero.
//
// c1, c2, c3 are estimated from data by linear least squares (4.12 is linear in them):
// fit_physical_setpoint() takes a compressor map at its reference conditions, where the
// corrected quantities are the physical ones, or operating points with the inlet conditions
// (4.13) will be given with them.
//
// Ports: SetpointInput -> SetpointOutput (spool/setpoint/setpoint_ports.hpp). A non-finite
// input holds the last set point; the output stays within [0, max_speed].
#pragma once

#include <Eigen/Dense>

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
#include "spool/turbo/detail/least_squares.hpp"
#include "spool/turbo/gas.hpp"

namespace spool {

struct PhysicalSetpointParameters {
  double c1, c2, c3;
};

template <std::floating_point T>
class PhysicalSetpoint {
 public:
  using scalar = T;
  using input = SetpointInput<T>;
  using output = SetpointOutput<T>;

  PhysicalSetpoint() noexcept = default;
  PhysicalSetpoint(const PhysicalSetpointParameters& p, units::AngularVelocity<double> max_speed,
                   const Gas<double>& gas = air<double>()) noexcept
      : c1_(static_cast<T>(p.c1)), half_c2_over_c1_(static_cast<T>(p.c2 / (2 * p.c1))), c3_(static_cast<T>(p.c3)),
        cp_(static_cast<T>(gas.cp().value())), R_(static_cast<T>(gas.R.value())),
        k_(static_cast<T>(gas.isentropic_exponent())) {
    held_.set_ceiling(max_speed.value());
  }

  /// (4.13) for one request, without holding or limits: NaN where (4.13) has no real solution.
  [[nodiscard]] T speed(T pressure_ratio, T mass_flow, T inlet_pressure, T inlet_temperature) const noexcept {
    const T rho = inlet_pressure / (R_ * inlet_temperature);
    const T energy = rho * cp_ * inlet_temperature * (std::pow(pressure_ratio, k_) - T(1));
    const T b = half_c2_over_c1_ * mass_flow;
    const T disc = b * b - (c3_ * mass_flow * mass_flow - energy) / c1_;
    return -b + std::sqrt(detail::max(disc, T(0)));
  }

  [[nodiscard]] output step(const input& in) noexcept {
    const T p01 = in.inlet_pressure.value(), t01 = in.inlet_temperature.value();
    const T pi = in.boost_pressure_request.value() / p01;
    if (!(p01 > T(0)) || !(t01 > T(0)) || !std::isfinite(pi)) return held_.emit(std::numeric_limits<T>::quiet_NaN());
    const T m = detail::max(in.mass_flow_request.value(), T(0));
    return held_.emit(speed(detail::max(pi, T(1)), m, p01, t01));
  }
  /// Ports for spool::cascade (spool/compose/ports.hpp).
  static constexpr auto& reference_of(input& in) noexcept { return in.boost_pressure_request; }
  static constexpr const auto& command_of(const output& out) noexcept { return out.turbo_speed; }

  void reset() noexcept { held_.last = T(0); }

 private:
  T c1_{1}, half_c2_over_c1_{0}, c3_{0}, cp_{1005}, R_{287}, k_{T(0.2857)};
  detail::HeldSetpoint<T> held_{};
};

/// Least-squares c1, c2, c3 of (4.12), and the relative speed error (3.1) of (4.13) on the
/// points they were fitted to.
struct PhysicalSetpointFit {
  PhysicalSetpointParameters parameters;
  detail::RelativeError speed_error;
};

/// One point (4.12) is fitted to: the speed that holds a pressure ratio at a mass flow, with the
/// inlet conditions that (4.13) will be given with it.
struct PhysicalSetpointSample {
  double pressure_ratio;
  units::MassFlow<double> mass_flow;
  units::AngularVelocity<double> speed;
  units::Pressure<double> inlet_pressure;
  units::Temperature<double> inlet_temperature;
};

/// c1, c2, c3 from points; `source` names them in the errors. The residuals of (4.12) are
/// weighted by 1 / its left side, so that every point counts by its relative error. (The left
/// side, rho c_p T_01 (Pi^k - 1) = p_01 c_p / R (Pi^k - 1), depends on the inlet's pressure, not
/// its temperature.)
[[nodiscard]] inline Expected<PhysicalSetpointFit> fit_physical_setpoint(const std::vector<PhysicalSetpointSample>& points,
                                                                         const Gas<double>& gas = air<double>(),
                                                                         const std::string& source = "the samples") {
  const std::string fn = "fit_physical_setpoint: " + source + ": ";
  const double cp = gas.cp().value(), R = gas.R.value(), k = gas.isentropic_exponent();
  if (points.size() < 3) return make_error(Errc::invalid_argument, fn + "too few points (at least 3)");
  const auto n = static_cast<Eigen::Index>(points.size());
  Eigen::MatrixXd A(n, 3);
  Eigen::VectorXd y(n), wt(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& pt = points[static_cast<std::size_t>(i)];
    const double pi = pt.pressure_ratio, m = pt.mass_flow.value(), w = pt.speed.value(), p = pt.inlet_pressure.value(),
                 t = pt.inlet_temperature.value();
    if (!std::isfinite(pi + m + w + p + t) || !(pi > 1) || !(m > 0) || !(w > 0) || !(p > 0) || !(t > 0))
      return make_error(Errc::invalid_argument, fn + "point " + std::to_string(i) +
                                                    " (counted from 0) is out of range: it needs a finite pressure ratio above 1 and a "
                                                    "finite, positive flow, speed, inlet pressure and temperature");
    A.row(i) << w * w, m * w, m * m;
    y(i) = p / (R * t) * cp * t * (std::pow(pi, k) - 1.0);
    wt(i) = 1.0 / y(i);
  }
  const Eigen::VectorXd c = detail::weighted_least_squares(A, y, wt);
  if (!(c(0) > 0)) return make_error(Errc::not_converged, fn + "c1 is not positive; (4.13) has no solution");
  const PhysicalSetpointParameters par{c(0), c(1), c(2)};
  const PhysicalSetpoint<double> model(par, units::rad_per_s(1e9), gas);
  std::vector<double> model_w, w;
  for (const auto& pt : points) {
    model_w.push_back(model.speed(pt.pressure_ratio, pt.mass_flow.value(), pt.inlet_pressure.value(), pt.inlet_temperature.value()));
    w.push_back(pt.speed.value());
  }
  return PhysicalSetpointFit{par, detail::relative_error(model_w, w)};
}

/// c1, c2, c3 from a compressor map, at its reference conditions (where the corrected
/// quantities are the physical ones).
[[nodiscard]] inline Expected<PhysicalSetpointFit> fit_physical_setpoint(const CompressorMap& map,
                                                                         const Gas<double>& gas = air<double>()) {
  std::vector<PhysicalSetpointSample> points;
  for (std::size_t i = 0; i < map.lines.size(); ++i)
    for (std::size_t j = 0; j < map.lines[i].points.size(); ++j) {
      const auto& l = map.lines[i];
      const auto& pt = l.points[j];
      if (!(pt.pressure_ratio > 1) || !(pt.corrected_mass_flow.value() > 0) || !std::isfinite(pt.pressure_ratio) ||
          !std::isfinite(pt.corrected_mass_flow.value()) || !(l.corrected_speed.value() > 0) || !std::isfinite(l.corrected_speed.value()))
        return make_error(Errc::invalid_argument, "fit_physical_setpoint: " + map.source + ": speed line " + std::to_string(i) + ", point " +
                                                      std::to_string(j) + " (counted from 0) is out of range");
      points.push_back({pt.pressure_ratio, pt.corrected_mass_flow, l.corrected_speed, map.reference.pressure, map.reference.temperature});
    }
  return fit_physical_setpoint(points, gas, map.source + " (at its reference conditions)");
}

/// The block for c1, c2, c3 (e.g. from fit_physical_setpoint()) and a speed ceiling, checked.
template <std::floating_point T>
[[nodiscard]] Expected<PhysicalSetpoint<T>> design_physical_setpoint(const PhysicalSetpointParameters& p,
                                                                     units::AngularVelocity<double> max_speed,
                                                                     const Gas<double>& gas = air<double>()) {
  if (!std::isfinite(p.c1) || !std::isfinite(p.c2) || !std::isfinite(p.c3) || !std::isfinite(max_speed.value()))
    return make_error(Errc::not_finite, "design_physical_setpoint: c1, c2, c3 and the ceiling must be finite");
  if (!(p.c1 > 0)) return make_error(Errc::invalid_argument, "design_physical_setpoint: c1 must be positive for (4.13) to have a solution");
  if (!(max_speed.value() > 0)) return make_error(Errc::invalid_argument, "design_physical_setpoint: the speed ceiling must be positive");
  return PhysicalSetpoint<T>(p, max_speed, gas);
}

static_assert(assert_block<PhysicalSetpoint<float>>());
static_assert(assert_block<PhysicalSetpoint<double>>());

}  // namespace spool

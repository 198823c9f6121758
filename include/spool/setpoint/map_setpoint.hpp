// The compressor-map look-up set point (4.14).
//
//   w = MAP(p_02,SP / p_01, m_c,SP)                                                      (4.14)
//
// The table is generated on a regular NX x NY grid of pressure ratio and corrected mass
// flow from a compressor model, e.g. a fitted extended ellipse (section 4.2.2 uses the same
// model to interpolate and extrapolate the map): at each grid point the corrected speed whose speed
// line passes through it is found by bisection on the model's flow (3.18). At run time the
// request is corrected (3.5), looked up with bilinear interpolation, and the corrected speed
// taken back to a physical one with the inlet temperature.
//
// Ports: SetpointInput -> SetpointOutput. A non-finite input holds the last set point; the
// output stays within [0, max_speed].
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <limits>
#include <cstddef>
#include <string>

#include "spool/block.hpp"
#include "spool/expected.hpp"
#include "spool/maps/table.hpp"
#include "spool/setpoint/setpoint_ports.hpp"
#include "spool/turbo/compressor.hpp"

namespace spool {

template <std::floating_point T, std::size_t NX, std::size_t NY>
class MapSetpoint {
 public:
  using scalar = T;
  using input = SetpointInput<T>;
  using output = SetpointOutput<T>;
  using table_type = Table2D<T, NX, NY>;

  MapSetpoint() noexcept = default;
  MapSetpoint(const table_type& corrected_speed, units::Pressure<double> p_ref, units::Temperature<double> t_ref,
              units::AngularVelocity<double> max_speed) noexcept
      : table_(corrected_speed), p_ref_(static_cast<T>(p_ref.value())), t_ref_(static_cast<T>(t_ref.value())) {
    held_.set_ceiling(max_speed.value());
  }

  [[nodiscard]] output step(const input& in) noexcept {
    const T p01 = in.inlet_pressure.value(), t01 = in.inlet_temperature.value();
    const T pi = in.boost_pressure_request.value() / p01;
    const T m_corr = in.mass_flow_request.value() * (p_ref_ / p01) * std::sqrt(t01 / t_ref_);
    if (!(p01 > T(0)) || !(t01 > T(0)) || !std::isfinite(pi) || !std::isfinite(m_corr) || !std::isfinite(t01))
      return held_.emit(std::numeric_limits<T>::quiet_NaN());
    return held_.emit(table_(pi, m_corr) * std::sqrt(t01 / t_ref_));
  }
  /// Ports for spool::cascade (spool/compose/ports.hpp).
  static constexpr auto& reference_of(input& in) noexcept { return in.boost_pressure_request; }
  static constexpr const auto& command_of(const output& out) noexcept { return out.turbo_speed; }

  void reset() noexcept { held_.last = T(0); }

  [[nodiscard]] const table_type& table() const noexcept { return table_; }

 private:
  table_type table_{};
  T p_ref_{100000}, t_ref_{298};
  detail::HeldSetpoint<T> held_{};
};

/// The grid of (4.14) from a compressor model: pressure ratios [pi_min, pi_max] and corrected
/// mass flows [m_min, m_max] (kg/s), NX and NY points, linearly spaced.
struct MapSetpointGrid {
  double pi_min, pi_max, m_min, m_max;
  double max_normalised_speed = 1.3;  ///< the bisection's upper bound, as a fraction of the model's N_max
};

/// The same from any compressor model: `corrected_flow(n, pi)` gives the corrected mass flow
/// (kg/s) at normalised corrected speed n (a fraction of `max_speed`, the model's N_max) and
/// pressure ratio pi, at the reference conditions `p_ref`, `t_ref` of the corrected quantities.
template <std::floating_point T, std::size_t NX, std::size_t NY, class CorrectedFlow>
[[nodiscard]] Expected<MapSetpoint<T, NX, NY>> make_map_setpoint(CorrectedFlow corrected_flow, units::AngularVelocity<double> model_max_speed,
                                                                 units::Pressure<double> p_ref, units::Temperature<double> t_ref,
                                                                 const MapSetpointGrid& g, units::AngularVelocity<double> max_speed) {
  static_assert(NX >= 2 && NY >= 2, "A look-up set point needs at least two breakpoints on each axis.");
  if (!(g.pi_min >= 1.0) || !(g.pi_max > g.pi_min) || !(g.m_min >= 0.0) || !(g.m_max > g.m_min) ||
      !(g.max_normalised_speed > 0) || !std::isfinite(g.pi_max) || !std::isfinite(g.m_max))
    return make_error(Errc::invalid_argument,
                      "make_map_setpoint: the grid needs 1 <= pi_min < pi_max and 0 <= m_min < m_max, all finite");
  if (!(model_max_speed.value() > 0) || !std::isfinite(model_max_speed.value()))
    return make_error(Errc::invalid_argument, "make_map_setpoint: the model's N_max must be positive and finite");
  std::array<double, NX> pis{};
  std::array<double, NY> flows{};
  std::array<std::array<double, NY>, NX> speeds{};
  for (std::size_t i = 0; i < NX; ++i) pis[i] = g.pi_min + (g.pi_max - g.pi_min) * static_cast<double>(i) / (NX - 1);
  for (std::size_t j = 0; j < NY; ++j) flows[j] = g.m_min + (g.m_max - g.m_min) * static_cast<double>(j) / (NY - 1);
  for (std::size_t i = 0; i < NX; ++i)
    for (std::size_t j = 0; j < NY; ++j) {
      // the speed line through (pi, m): flow rises with speed at a fixed pressure ratio
      double lo = 0.0, hi = g.max_normalised_speed;
      const double target = flows[j];
      if (corrected_flow(hi, pis[i]) <= target) {
        lo = hi;
      } else {
        for (int k = 0; k < 100; ++k) {
          const double mid = 0.5 * (lo + hi);
          (corrected_flow(mid, pis[i]) < target ? lo : hi) = mid;
        }
      }
      speeds[i][j] = 0.5 * (lo + hi) * model_max_speed.value();
    }
  auto table = make_table2d<T, NX, NY>(pis, flows, speeds, Extrapolation::clamp);
  if (!table) return table.error();
  return MapSetpoint<T, NX, NY>(*table, p_ref, t_ref, max_speed);
}

template <std::floating_point T, std::size_t NX, std::size_t NY>
[[nodiscard]] Expected<MapSetpoint<T, NX, NY>> make_map_setpoint(const ExtendedEllipseCompressor<double>& model,
                                                                 const MapSetpointGrid& g,
                                                                 units::AngularVelocity<double> max_speed) {
  return make_map_setpoint<T, NX, NY>([&model](double n, double pi) { return model.corrected_mass_flow_at(n, pi); },
                                      model.max_speed, model.reference_pressure, model.reference_temperature, g, max_speed);
}

static_assert(assert_block<MapSetpoint<float, 4, 4>>());

}  // namespace spool

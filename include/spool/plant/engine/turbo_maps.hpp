// The maps a test cell would measure on the engine model's turbocharger: its compressor map
// and its turbine map, from the models the engine holds. Design time: what a map-fitting
// function of spool/turbo/ takes, e.g. to give the same engine other turbo models.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "spool/expected.hpp"
#include "spool/maps/map_data.hpp"
#include "spool/plant/engine/mean_value_engine.hpp"
#include "spool/turbo/turbine.hpp"

namespace spool::plant {

/// The map of the engine's compressor (its basic ellipse and efficiency models) at the
/// reference conditions: `lines` speed lines up to `max_speed` (rad/s, corrected), each from
/// its zero-slope point (no flow, the top of the ellipse) to a pressure ratio of
/// `min_pressure_ratio` or the choke side, `points` points per line. Any engine whose
/// compressor is a basic ellipse (the top of each line is found from its k2).
template <class T, class E>
[[nodiscard]] CompressorMap compressor_map_of(const BasicMeanValueEngine<BasicEllipseCompressor<double>, T, E>& engine,
                                              double max_speed, int lines = 8, int points = 12, double min_pressure_ratio = 1.05) {
  const auto& c = engine.compressor();
  const auto& eta = engine.compressor_efficiency();
  CompressorMap map;
  map.source = "the engine model's compressor";
  const double p = map.reference.pressure.value(), t = map.reference.temperature.value();
  const double k = c.gas.isentropic_exponent(), cp = c.gas.cp().value();
  // the efficiency model takes the flow corrected to the engine's reference conditions, which
  // are not the map's
  const auto& par = engine.parameters();
  const double to_model_flow = std::sqrt(t / par.compressor_t_ref) / (p / par.compressor_p_ref);
  for (int i = 1; i <= lines; ++i) {
    const double w = max_speed * static_cast<double>(i) / lines;
    const double nd = w / (2.0 * std::numbers::pi) * c.diameter.value();
    // the top of the ellipse: Psi = k2 in (3.7), Psi = c_p T (Pi^k - 1) / (N D)^2
    const double pi_top = std::pow(1.0 + c.k2 * nd * nd / (cp * t), 1.0 / k);
    CompressorSpeedLine line{units::rad_per_s(w), {}};
    for (int j = 0; j < points; ++j) {
      const double pi = pi_top - (pi_top - std::min(min_pressure_ratio, 0.5 * (1.0 + pi_top))) * static_cast<double>(j) / (points - 1);
      const double m = c.mass_flow(units::Pressure<double>::from_value(p), units::Temperature<double>::from_value(t),
                                   units::AngularVelocity<double>::from_value(w), pi)
                           .value();
      line.points.push_back({units::kg_per_s(j == 0 ? 1e-4 : m), pi, eta.efficiency_at(m * to_model_flow, pi)});
    }
    map.lines.push_back(std::move(line));
  }
  return map;
}

/// The map of the engine's turbine (its flow and efficiency models, any choice of them): `lines`
/// speed lines evenly up to `max_tsp` ((rad/s) / K^0.5), each from `points` pressure ratios
/// with Pi_t - 1 spaced logarithmically from 0.002 to `max_pressure_ratio` - 1 (a slow line's
/// useful range is close to 1). Points where the efficiency is at or below `min_efficiency`
/// (far from the best blade speed ratio) are left out, as a test cell's map has none there.
template <class C, class T, class E>
[[nodiscard]] Expected<TurbineMap> turbine_map_of(const BasicMeanValueEngine<C, T, E>& engine, double max_tsp,
                                                  double max_pressure_ratio, int lines = 12, int points = 40,
                                                  double min_efficiency = 0.3) {
  const std::string fn = "turbine_map_of: ";
  if (lines < 1 || points < 2) return make_error(Errc::invalid_argument, fn + "at least one speed line of two pressure ratios");
  if (!(max_tsp > 0) || !std::isfinite(max_tsp)) return make_error(Errc::invalid_argument, fn + "the highest TSP must be positive");
  if (!(max_pressure_ratio > 1.002) || !std::isfinite(max_pressure_ratio))
    return make_error(Errc::invalid_argument, fn + "the highest pressure ratio must be above 1.002");
  if (!(min_efficiency >= 0 && min_efficiency < 1))
    return make_error(Errc::invalid_argument, fn + "the lowest efficiency kept must be in [0, 1)");
  const auto& flow = engine.turbine();
  const auto& eta = engine.turbine_efficiency();
  TurbineMap map;
  map.source = "the engine model's turbine";
  for (int i = 1; i <= lines; ++i) {
    const double tsp = max_tsp * static_cast<double>(i) / lines;
    TurbineSpeedLine line{tsp, {}};
    for (int j = 0; j < points; ++j) {
      const double pi = 1.0 + 0.002 * std::pow((max_pressure_ratio - 1.0) / 0.002, static_cast<double>(j) / (points - 1));
      const double tfp = flow.tfp(pi, tsp);
      const double e = eta.efficiency_at_head(expansion_head_per_kelvin_from_log(std::log(pi), eta.gas), tsp, tfp);
      if (e > min_efficiency) line.points.push_back({pi, tfp, e});
    }
    map.lines.push_back(std::move(line));
  }
  return map;
}

}  // namespace spool::plant

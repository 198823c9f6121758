// The engine's own turbo described by the other model forms of spool/turbo/: the extended
// ellipse (3.12)-(3.18), the restriction turbine (3.24)-(3.25) and the linear-enthalpy
// efficiency (3.35)-(3.37), each fitted to the maps that the engine's models draw
// (turbo_maps.hpp), over the range the engine's steady states reach. Design time: what a
// BasicMeanValueEngine with another choice of models is built from when no measured map is
// at hand, and a check that the choices describe the same turbo (docs/plant/engine.md).
#pragma once

#include <cmath>
#include <cstddef>
#include <string>

#include "spool/expected.hpp"
#include "spool/plant/engine/mean_value_engine.hpp"
#include "spool/plant/engine/turbo_maps.hpp"
#include "spool/turbo/fit_compressor.hpp"
#include "spool/turbo/fit_turbine.hpp"

namespace spool::plant {

struct RefitOptions {
  int compressor_lines = 16;           ///< speed lines of the compressor map, evenly up to the speed limit
  int compressor_points = 11;          ///< per line, the zero-flow top of the ellipse left out
  double compressor_min_ratio = 1.02;  ///< the compressor map's lowest pressure ratio (its choke end)
  /// the lowest normalised corrected speed at which the extended ellipse must hold together
  /// (check_extended_ellipse): the turbo idles at about 0.06 of its speed limit
  double compressor_min_speed = 0.02;
  int turbine_points = 80;             ///< pressure ratios tried per turbine speed line
  double turbine_max_ratio = 3.6;      ///< the highest Pi_t of the turbine map
  double turbine_min_efficiency = 0.45;  ///< turbine map points below it are left out
  /// The highest exhaust-manifold temperature at full load, K: the turbine map's top speed
  /// line is the turbo's speed limit at it (TSP = w / sqrt(T_em)).
  double full_load_exhaust_temperature = 1250.0;
};

/// `TurbineLines` speed lines in the turbine map: the linear-enthalpy model has one more breakpoint.
template <std::size_t TurbineLines>
struct RefittedTurboModels {
  using Models = TurboModels<ExtendedEllipseCompressor<double>, RestrictionTurbine<double>,
                             LinearEnthalpyTurbineEfficiency<double, TurbineLines + 1>>;
  Models models;
  FitError compressor_error, turbine_error, turbine_efficiency_error;  ///< (3.1) over each map
  CompressorMap compressor_map;
  TurbineMap turbine_map;
};

/// Any engine whose compressor is a basic ellipse (compressor_map_of() draws its map).
template <std::size_t TurbineLines = 12, class T, class E>
[[nodiscard]] Expected<RefittedTurboModels<TurbineLines>> refit_turbo_models(
    const BasicMeanValueEngine<BasicEllipseCompressor<double>, T, E>& engine, const RefitOptions& o = {}) {
  static_assert(TurbineLines >= 2, "The turbine map needs at least two speed lines.");
  const std::string fn = "refit_turbo_models: ";
  const auto& p = engine.parameters();
  const auto bad = [&](const char* what) { return make_error(Errc::invalid_argument, fn + what); };
  if (o.compressor_lines < 2) return bad("compressor_lines: at least two speed lines");
  if (o.compressor_points < 4) return bad("compressor_points: at least four points per line");
  if (!(o.compressor_min_ratio > 1.0) || !std::isfinite(o.compressor_min_ratio))
    return bad("compressor_min_ratio: the choke end's pressure ratio must be above 1");
  if (!(o.compressor_min_speed >= 0.0 && o.compressor_min_speed < 1.0))
    return bad("compressor_min_speed: a normalised speed in [0, 1)");
  if (o.turbine_points < 3) return bad("turbine_points: at least three pressure ratios per line");
  if (!(o.turbine_max_ratio > 1.1) || !std::isfinite(o.turbine_max_ratio))
    return bad("turbine_max_ratio: the highest pressure ratio must be above 1.1");
  if (!(o.turbine_min_efficiency >= 0.0 && o.turbine_min_efficiency < 1.0))
    return bad("turbine_min_efficiency: an efficiency in [0, 1)");
  if (!(o.full_load_exhaust_temperature > 0.0) || !std::isfinite(o.full_load_exhaust_temperature))
    return bad("full_load_exhaust_temperature: a temperature above 0 K");
  RefittedTurboModels<TurbineLines> r{};
  r.compressor_map = compressor_map_of(engine, p.turbo_speed_limit, o.compressor_lines, o.compressor_points + 1, o.compressor_min_ratio);
  // the top of the basic ellipse is a point of zero flow, which a measured map never has and
  // whose relative error would outweigh every other point's
  for (auto& line : r.compressor_map.lines) line.points.erase(line.points.begin());
  auto compressor = fit_extended_ellipse(r.compressor_map);
  if (!compressor) return make_error(compressor.error().code, fn + compressor.error().message);
  if (auto e = check_extended_ellipse(compressor->model, o.compressor_min_speed))
    return make_error(e->code, fn + "the extended ellipse fitted to the compressor map cannot serve the engine: " + e->message);
  const double max_tsp = p.turbo_speed_limit / std::sqrt(o.full_load_exhaust_temperature);
  auto turbine_map = turbine_map_of(engine, max_tsp, o.turbine_max_ratio, static_cast<int>(TurbineLines), o.turbine_points,
                                    o.turbine_min_efficiency);
  if (!turbine_map) return make_error(turbine_map.error().code, fn + turbine_map.error().message);
  r.turbine_map = *turbine_map;
  const Gas<double>& gas = engine.turbine_efficiency().gas;
  auto turbine = fit_restriction_turbine(r.turbine_map, gas);
  if (!turbine) return make_error(turbine.error().code, fn + turbine.error().message);
  auto enthalpy = fit_linear_enthalpy_efficiency(r.turbine_map, gas);
  if (!enthalpy) return make_error(enthalpy.error().code, fn + enthalpy.error().message);
  auto efficiency = make_linear_enthalpy_efficiency<double, TurbineLines + 1>(*enthalpy, p.turbine_eta_min);
  if (!efficiency) return make_error(efficiency.error().code, fn + efficiency.error().message);
  r.models = {compressor->model, engine.compressor_efficiency(), turbine->model, *efficiency};
  r.compressor_error = compressor->error;
  r.turbine_error = turbine->error;
  r.turbine_efficiency_error = enthalpy->error;
  return r;
}

}  // namespace spool::plant

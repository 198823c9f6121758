// The engine with other turbo models: the extended-ellipse compressor, the restriction turbine
// and the linear-enthalpy efficiency in place of the VEP4 engine's basic ellipse, square root
// and blade speed ratio. The engine's signals against each model's own evaluation, its steady
// states against the physics and against the VEP4 engine whose maps the models were fitted to,
// and the closed-loop plant over it: finite and allocation-free.
#include "spool/plant/engine/refit_turbo_models.hpp"
#include "spool/plant/engine/steady_state.hpp"
#include "spool/plant/engine/turbocharged_engine.hpp"

#include "support/allocation_guard.hpp"
#include "support/engine_checks.hpp"
#include "support/sequences.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace spool;
using namespace spool::plant;

namespace {
constexpr double rpm_to_rad = std::numbers::pi / 30.0;

const RefittedTurboModels<12>& refitted() {
  static const RefittedTurboModels<12> r = refit_turbo_models<12>(MeanValueEngine{}).value();
  return r;
}

using FittedEngine = BasicMeanValueEngine<ExtendedEllipseCompressor<double>, RestrictionTurbine<double>,
                                          LinearEnthalpyTurbineEfficiency<double, 13>>;
using FittedFlowEngine = BasicMeanValueEngine<ExtendedEllipseCompressor<double>, RestrictionTurbine<double>,
                                              BsrTurbineEfficiency<double>>;

FittedEngine fitted_engine() { return FittedEngine(vep4(), refitted().models); }
FittedFlowEngine fitted_flow_engine() {
  const auto& m = refitted().models;
  return FittedFlowEngine(vep4(), {m.compressor, m.compressor_efficiency, m.turbine, turbo_models_of(vep4()).turbine_efficiency});
}

using spool::test::operating_input;
using spool::test::over_steady_state_grid;
}  // namespace

TEST_CASE("an extended ellipse whose zero-slope line falls below its choke line is refused, with the speeds named",
          "[plant][engine][models]") {
  // Pi_C = 1.1 at every speed, Pi_Z = 1 + 2 * 0.5 n^2: the lines cross at n = sqrt(0.1) = 0.316
  ExtendedEllipseCompressor<double> m{{0.0, 0.2, 1.0, 0.2, 0.5, 1.1, 0.0, 1.0, 0.0, 1.0, 0.5, 2.0, 2.0, 0.0, 1.0},
                                      units::rad_per_s(20000.0), 2.0, units::kPa(100.0), units::kelvin(298.0)};
  const auto e = check_extended_ellipse(m, 0.02);
  REQUIRE(e);
  CHECK_THAT(e->message, Catch::Contains("from 0.020000 to 0.3159"));  // the highest of the 501 speeds below 0.3162
  CHECK_FALSE(check_extended_ellipse(m, 0.317));
  // the VEP4 compressor's own map, fitted with the zero-flow tops left out but its choke ends
  // only down to Pi = 1.05: the fit meets the map and crosses its lines below it
  RefitOptions o;
  o.compressor_points = 12;
  o.compressor_min_ratio = 1.05;
  const auto r = refit_turbo_models<12>(MeanValueEngine{}, o);
  REQUIRE_FALSE(r);
  CHECK_THAT(r.error().message, Catch::Contains("cannot serve the engine") && Catch::Contains("zero-slope line"));
}

TEST_CASE("the maps drawn from the engine are what the engine does at their points", "[plant][engine][models]") {
  const MeanValueEngine engine;
  EngineInput u = operating_input(3000.0, 100.0, 0.3);
  // the compressor map at its reference conditions (100 kPa, 298 K): the engine with its
  // compressor inlet there
  u.ambient_temperature = 298.0;
  const auto cmap = compressor_map_of(engine, engine.parameters().turbo_speed_limit, 4, 6);
  int compared = 0;
  for (const auto& line : cmap.lines)
    for (std::size_t j = 1; j < line.points.size(); ++j) {  // the top (zero flow) is stored as 1e-4 kg/s
      const auto& pt = line.points[j];
      EngineState x = engine.initial_state(u, line.corrected_speed.value());
      x[p_af] = 100e3;
      x[p_c] = pt.pressure_ratio * 100e3;
      const auto s = engine.signals(x, u);
      CHECK(s.w_compressor == Approx(pt.corrected_mass_flow.value()).epsilon(1e-9));
      CHECK(s.compressor_efficiency == Approx(pt.efficiency).epsilon(1e-9));
      ++compared;
    }
  CHECK(compared == 20);
  // the turbine map: a state at each point's Pi_t, with the turbo speed that gives its TSP at
  // the engine's exhaust-manifold temperature there (which does not depend on the turbo speed)
  const auto tmap = turbine_map_of(engine, 600.0, 3.0, 3, 12).value();
  for (const auto& line : tmap.lines)
    for (const auto& pt : line.points) {
      EngineState x = engine.initial_state(u);
      x[p_t] = 108e3;
      x[p_em] = pt.pressure_ratio * 108e3;
      x[p_im] = 150e3;
      const double tem = engine.signals(x, u).t_exhaust_manifold;
      x[w_tc] = line.tsp * std::sqrt(tem);
      const auto s = engine.signals(x, u);
      CHECK(s.t_exhaust_manifold == tem);
      CHECK(s.w_turbine * std::sqrt(tem) / x[p_em] == Approx(pt.tfp).epsilon(1e-9));
      CHECK(s.turbine_efficiency == Approx(pt.efficiency).epsilon(1e-9));
    }
}

TEST_CASE("the turbine map and the refit name a bad argument", "[plant][engine][models]") {
  const MeanValueEngine engine;
  const auto one_point = turbine_map_of(engine, 600.0, 3.0, 4, 1);
  REQUIRE_FALSE(one_point);
  CHECK_THAT(one_point.error().message, Catch::Contains("two pressure ratios"));
  CHECK_FALSE(turbine_map_of(engine, NAN, 3.0));
  CHECK_FALSE(turbine_map_of(engine, 600.0, 1.0));
  RefitOptions o;
  o.full_load_exhaust_temperature = INFINITY;
  const auto r = refit_turbo_models<12>(engine, o);
  REQUIRE_FALSE(r);
  CHECK(r.error().code == Errc::invalid_argument);
  CHECK_THAT(r.error().message, Catch::Contains("full_load_exhaust_temperature"));
}

// One test case, so that the fit (seconds of Levenberg-Marquardt) is made once for every section.
TEST_CASE("the VEP4 engine over other turbo models fitted to its own maps", "[plant][engine][models]") {
  SECTION("the models fitted to the VEP4 turbo's own maps describe them closely") {
    const auto& r = refitted();
    // the restriction turbine follows the square root within a few per cent over the map; the
    // extended ellipse follows the basic one on average, worst at the low-flow end of the lines;
    // the linear-enthalpy form cannot follow the BSR parabola over a whole speed line
    CHECK(r.turbine_error.mean < 0.02);
    CHECK(r.turbine_error.max < 0.08);
    CHECK(r.compressor_error.mean < 0.06);
    CHECK(r.turbine_efficiency_error.mean < 0.06);
    for (const auto& line : r.turbine_map.lines) CHECK(line.points.size() >= 3);
  }
  SECTION("with other turbo models the engine's signals are those models' own evaluations") {
    const FittedEngine engine = fitted_engine();
    const auto& m = refitted().models;
    const EngineInput u = operating_input(3000.0, 100.0, 0.3);
    for (double speed : {3000.0, 9000.0, 15000.0, 21000.0})
      for (double pc : {105e3, 150e3, 200e3})
        for (double pem_ratio : {1.2, 1.6, 2.4}) {
          EngineState x = engine.initial_state(u, speed);
          x[p_af] = 98e3;
          x[p_c] = pc;
          x[p_ic] = pc - 3e3;
          x[p_im] = pc - 10e3;
          x[p_t] = 108e3;
          x[p_em] = pem_ratio * x[p_t];
          const EngineSignals s = engine.signals(x, u);
          INFO(speed << " rad/s, p_c " << pc << " Pa, Pi_t " << pem_ratio);
          // compressor (3.5), (3.18) through the corrected quantities, at Pi = p_c / p_af
          const double w_c = m.compressor
                                 .mass_flow(units::Pa(98e3), units::kelvin(u.ambient_temperature), units::rad_per_s(speed),
                                            pc / 98e3)
                                 .value();
          CHECK(s.w_compressor == Approx(w_c).epsilon(1e-12));
          const double m_corr = w_c * std::sqrt(u.ambient_temperature / 293.15) / (98e3 / 101300.0);
          CHECK(s.compressor_efficiency == Approx(m.compressor_efficiency.efficiency_at(m_corr, pc / 98e3)).epsilon(1e-12));
          // turbine (3.22), (3.24)-(3.25), at the engine's exhaust-manifold temperature
          const double tem = s.t_exhaust_manifold;
          const double w_t = turbine_mass_flow(m.turbine, units::Pa(x[p_em]), units::kelvin(tem), units::Pa(x[p_t]),
                                               units::rad_per_s(speed))
                                 .value();
          CHECK(s.w_turbine == Approx(w_t).epsilon(1e-12));
          // efficiency (3.37), from Pi_t through its own head, not the engine's shared logarithm
          const double tsp = speed / std::sqrt(tem);
          const double tfp = m.turbine.tfp(pem_ratio, tsp);
          CHECK(s.turbine_efficiency == Approx(m.turbine_efficiency.efficiency_at(pem_ratio, tsp, tfp)).epsilon(1e-9));
          // the BSR signal of the engine's wheel (3.33), whatever the efficiency model
          const double head = 1.3 * 290.0 / 0.3 * (1.0 - std::pow(pem_ratio, -0.3 / 1.3));  // c_p = gamma R / (gamma - 1)
          CHECK(s.bsr == Approx(tsp * 0.0383 / 2 / std::sqrt(2 * head)).epsilon(1e-9));
        }
  }
  SECTION("steady states with the extended ellipse and the restriction turbine are the VEP4 engine's") {
    const MeanValueEngine vep4_engine;
    const FittedFlowEngine engine = fitted_flow_engine();
    int boosting = 0;
    over_steady_state_grid([&](const EngineInput& u) {
      const auto a = steady_state(vep4_engine, u);
      const auto b = steady_state(engine, u);
      REQUIRE(a);
      REQUIRE(b);
      // the air path is the same: flows and boost follow the fits' accuracy
      CHECK(b->signals.w_cylinder_air == Approx(a->signals.w_cylinder_air).epsilon(0.015));
      CHECK(b->state[p_ic] == Approx(a->state[p_ic]).epsilon(0.015));
      // where the turbo does work (boost above 105 kPa) its speed agrees too; idling with the
      // wastegate open it turns at Pi_t near 1, where the restriction fit is least accurate
      if (a->state[p_ic] > 105e3) {
        ++boosting;
        CHECK(b->state[w_tc] == Approx(a->state[w_tc]).epsilon(0.04));
      }
    });
    CHECK(boosting >= 10);
  }
  SECTION("with every turbo model replaced, steady states conserve mass and order the pressures") {
    const FittedEngine engine = fitted_engine();
    const auto& p = engine.parameters();
    int points = 0;
    over_steady_state_grid([&](const EngineInput& u) {
      const auto op = steady_state(engine, u);
      REQUIRE(op);
      const auto& x = op->state;
      const auto& s = op->signals;
      ++points;
      spool::test::check_mass_and_pressures(*op, u);
      CHECK(x[w_tc] > 0.0);
      CHECK(x[w_tc] < p.turbo_speed_limit);
      CHECK(s.turbine_efficiency >= p.turbine_eta_min);
      CHECK(s.turbine_efficiency <= 1.0);
    });
    CHECK(points == 40);
  }
  SECTION("the closed-loop plant over other turbo models is finite for any input and allocation-free") {
    const FittedEngine engine = fitted_engine();
    const auto op = steady_state(engine, operating_input(3000.0, 100.0, 0.3)).value();
    BasicTurbochargedEngine<FittedEngine> plant(engine);
    PlantInput u;
    u.engine_speed = 3000.0 * rpm_to_rad;
    u.throttle = 100.0;
    plant.set_state(op.state, 0.3, u);
    const auto hostile = spool::test::hostile_values<double>();
    bool finite = true;
    std::size_t counted = 0;
    {
      spool::test::AllocationGuard guard;
      for (int k = 0; k < 500; ++k) {  // a duty that closes the valve, then every hostile input
        u.wastegate_duty = 0.3;
        plant.advance(u, 1e-3);
      }
      for (double v : hostile)  // into one input at a time
        for (double PlantInput::*field : {&PlantInput::throttle, &PlantInput::wastegate_duty, &PlantInput::engine_speed,
                                          &PlantInput::lambda, &PlantInput::ambient_pressure, &PlantInput::ambient_temperature,
                                          &PlantInput::bypass}) {
          PlantInput w = u;
          w.*field = v;
          for (int k = 0; k < 5; ++k) plant.advance(w, 1e-3);
          finite = finite && plant.engine_state().allFinite() && std::isfinite(plant.actuator().position());
        }
      counted = guard.allocations();
    }
    CHECK(finite);
    CHECK(counted == 0);
    const double position = plant.actuator().position();
    CHECK(position >= 0.0);
    CHECK(position <= 1.0);
  }
}

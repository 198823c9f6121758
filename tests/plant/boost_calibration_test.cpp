// What the boost controller is calibrated from on the engine model (plant/engine/boost_calibration.hpp):
// the exhaust side of a steady state against the engine's own steady state, and the physical
// compensator (4.28)-(4.32) fitted to wide-open steady states at 2000, 4000 and 5000 rpm against
// those at 3000 rpm, which the fit does not see. The calibration's own use of it
// (sim/boost_design.hpp) runs in the examples' tests; here only its failure path, which is cheap.
#include "spool/plant/engine/boost_calibration.hpp"
#include "spool/compensator/fit_physical_compensator.hpp"
#include "spool/sim/boost_design.hpp"

#include "compensator/test_compensators.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

using namespace spool;
using namespace spool::plant;

namespace {
constexpr double rpm_to_rad = std::numbers::pi / 30.0;
const std::vector<double> positions{0.0, 0.03, 0.06, 0.1, 0.15, 0.2, 0.3};

}  // namespace

TEST_CASE("a steady state at load holds its load and carries the engine's p_ic, p_em, T_em and p_t",
          "[plant][calibration]") {
  const MeanValueEngine engine;
  // wide open, and at 1.59 g/rev, where the throttle is found by bisection
  for (const double load : {0.0, 1.59e-3}) {
    INFO("load " << load * 1e3 << " g/rev");
    const auto p = steady_state_at_load(engine, 3000.0 * rpm_to_rad, load, 0.1);
    REQUIRE(p);
    EngineInput u;
    u.engine_speed = 3000.0 * rpm_to_rad;
    u.wastegate = 0.1;
    u.throttle = p->throttle;
    const auto op = steady_state(engine, u);
    REQUIRE(op);
    if (load > 0) {  // the bisection found a part-throttle state with the load asked for
      CHECK(p->air_per_rev == Approx(load).epsilon(1e-3));
      CHECK(p->throttle < 100.0);
      CHECK(op->signals.air_per_rev == Approx(load).epsilon(1e-3));
    }
    CHECK(p->exhaust_manifold_pressure == op->state[p_em]);
    CHECK(p->turbine_outlet_pressure == op->state[p_t]);
    CHECK(p->exhaust_manifold_temperature == op->signals.t_exhaust_manifold);
    CHECK(p->boost_pressure == op->state[p_ic]);
    // the order the turbine and the exhaust system impose: p_em > p_t > p_amb
    CHECK(p->exhaust_manifold_pressure > p->turbine_outlet_pressure);
    CHECK(p->turbine_outlet_pressure > u.ambient_pressure);
  }
}

TEST_CASE("the physical compensator fitted on the engine's wide-open steady states gives their turbo speed",
          "[plant][calibration][compensator]") {
  const MeanValueEngine engine;
  const EngineInput ambient;
  std::vector<PhysicalCompensatorSample> samples;
  for (double rpm : {2000.0, 4000.0, 5000.0})
    for (const auto& p : load_line(engine, rpm * rpm_to_rad, 0.0, positions))
      samples.push_back(sim::physical_compensator_sample(p, ambient));
  REQUIRE(samples.size() == 3 * positions.size());
  const auto fit =
      fit_physical_compensator(samples, engine.turbine(), units::rad_per_s(engine.parameters().turbo_speed_limit));
  REQUIRE(fit);
  const auto comp = design_physical_compensator<double>(fit->parameters);
  REQUIRE(comp);
  // along the 3000 rpm line, from shut to 0.15 (where the high boosts are): the speed within
  // 2.5 % (1.2-2.0 % with these samples) and the inverse within 0.03 of travel (0.016-0.026).
  // The empirical compensator (4.33)-(4.35) of the calibration is 5 700 rad/s, 27 %, high at the
  // shut end there (docs/cascade/boost_controller.md). Towards the open end the power law (4.30)
  // falls off: 4.8 % at 0.2.
  const auto line = load_line(engine, 3000.0 * rpm_to_rad, 0.0, {0.0, 0.06, 0.1, 0.15});
  REQUIRE(line.size() == 4);
  for (const auto& p : line) {
    const auto s = sim::physical_compensator_sample(p, ambient);
    const auto op = compensator_input(s);
    INFO("position " << p.wastegate << ", turbo speed " << p.turbo_speed << " rad/s");
    CHECK(comp->speed(units::Ratio<double>::from_value(p.wastegate), op).value() ==
          Approx(p.turbo_speed).epsilon(0.025));
    CHECK(comp->inverse(s.turbo_speed, op).position.value() == Approx(p.wastegate).margin(0.03));
  }
}

TEST_CASE("a calibration whose physical fit failed fails only the physical compensator, with the fit's message",
          "[plant][calibration][compensator]") {
  sim::BoostCalibration c;
  c.physical_compensator_fit = make_error(Errc::invalid_argument, "the fit's own message");
  const auto physical = sim::make_compensator<PhysicalCompensator<double>>(c);
  REQUIRE_FALSE(physical);
  CHECK(physical.error().message == "the fit's own message");
  c.compensator_fit.parameters = test::empirical_compensator;
  CHECK(sim::make_compensator<EmpiricalCompensator<double>>(c));
}

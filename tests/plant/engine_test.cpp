// The mean value engine model: its restrictions against closed forms, its compressor and
// turbine against the published VEP4 formulas they were converted from, and its steady states
// over 1500-5000 rpm and part to full load against the physics every steady state must obey.
#include "spool/plant/engine/mean_value_engine.hpp"
#include "spool/plant/engine/steady_state.hpp"
#include "spool/plant/engine/engine_experiments.hpp"
#include "spool/ident/process_models.hpp"
#include "spool/plant/engine/validation_bench.hpp"

#include "support/allocation_guard.hpp"
#include "support/engine_checks.hpp"
#include "support/sequences.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <tuple>

using namespace spool::plant;

TEST_CASE("the compressible restriction's Psi is the closed form, linear near Pi = 1", "[plant][engine][restriction]") {
  const CompressibleRestriction r(1.4, 287.0, 0.99);
  // choked: Psi* = sqrt(gamma (2 / (gamma + 1))^((gamma + 1) / (gamma - 1))) = 0.68473 for gamma = 1.4
  const double choked = std::sqrt(1.4 * std::pow(2.0 / 2.4, 2.4 / 0.4));
  CHECK(r.psi(0.3) == Approx(choked).epsilon(1e-12));
  CHECK(r.psi(0.5) == Approx(choked).epsilon(1e-12));  // 0.5 < 0.5283, the critical ratio
  CHECK(choked == Approx(0.68473).epsilon(1e-5));
  // Psi(0.8) = sqrt(7 (0.8^(10/7) - 0.8^(12/7)))
  CHECK(r.psi(0.8) == Approx(std::sqrt(7.0 * (std::pow(0.8, 10.0 / 7.0) - std::pow(0.8, 12.0 / 7.0)))).epsilon(1e-12));
  CHECK(r.psi(1.0) == 0.0);
  CHECK(r.psi(0.995) == Approx(0.5 * r.psi(0.99)).epsilon(1e-12));
  CHECK(r.mass_flow(1e-4, 2e5, 300.0, 1e5, 300.0) == Approx(2e5 / std::sqrt(287.0 * 300.0) * 1e-4 * choked).epsilon(1e-12));
  CHECK(r.mass_flow(1e-4, 1e5, 300.0, 2e5, 300.0) == Approx(-r.mass_flow(1e-4, 2e5, 300.0, 1e5, 300.0)).epsilon(1e-12));
  CHECK(std::isfinite(r.psi(std::nan(""))));
}

TEST_CASE("the incompressible restriction is sqrt(p dp / (H T)), linear below p_lin, antisymmetric", "[plant][engine][restriction]") {
  const IncompressibleRestriction r{1.596e8, 1600.0};
  CHECK(r.mass_flow(101300.0, 293.0, 96300.0) == Approx(std::sqrt(101300.0 * 5000.0 / (1.596e8 * 293.0))).epsilon(1e-12));
  // continuous at p_lin
  CHECK(r.mass_flow(101300.0, 293.0, 101300.0 - 1600.0) == Approx(r.mass_flow(101300.0, 293.0, 101300.0 - 1600.0 * (1 - 1e-12))).epsilon(1e-9));
  CHECK(r.mass_flow(101300.0, 293.0, 100500.0) == Approx(std::sqrt(101300.0 / (1.596e8 * 293.0)) * 800.0 / 40.0).epsilon(1e-12));
  CHECK(r.mass_flow(96300.0, 293.0, 101300.0) == Approx(-r.mass_flow(101300.0, 293.0, 96300.0)).epsilon(1e-12));
  CHECK(r.mass_flow(1e5, 293.0, 1e5) == 0.0);
}

TEST_CASE("the engine's compressor and turbine are the published VEP4 formulas", "[plant][engine][vep4]") {
  const MeanValueEngine eng;
  EngineInput u;
  u.engine_speed = 3000 * std::numbers::pi / 30;
  for (double speed : {8000.0, 12000.0, 16000.0, 20000.0})
    for (double pc : {110e3, 150e3, 200e3}) {
      EngineState x = eng.initial_state(u, speed);
      x[p_af] = 98e3;
      x[p_c] = pc;
      x[p_em] = 1.3 * pc;
      x[p_t] = 108e3;
      const auto s = eng.signals(x, u);
      // the published compressor: U = w D / 2, Psi = 2 cp T (Pi^((g-1)/g) - 1) / U^2,
      // Phi = sqrt(max(0, (1 - K1 Psi^2) / K2)), W = p U pi D^2 / (2 R T) Phi
      const double D = 0.0394, T = u.ambient_temperature, U = speed * D / 2;
      const double psi = 2 * 1005.2 * T * (std::pow(pc / 98e3, 0.4 / 1.4) - 1) / (U * U);
      const double phi = std::sqrt(std::max(0.0, (1 - 0.31972 * psi * psi) / 18.1518));
      const double w_c = 98e3 * U * std::numbers::pi * D * D / (2 * 287.2 * T) * phi;
      CHECK(s.w_compressor == Approx(w_c).epsilon(1e-9).margin(1e-12));
      // the published turbine, k1 per kPa: W = k1 p_em[kPa] sqrt(1 - Pi^k2) / sqrt(T_em), Pi = p_t / p_em
      const double w_t = 0.015874 * x[p_em] / 1000 * std::sqrt(1 - std::pow(108e3 / x[p_em], 2.3411)) / std::sqrt(s.t_exhaust_manifold);
      CHECK(s.w_turbine == Approx(w_t).epsilon(1e-9));
    }
}

TEST_CASE("steady states from 1500 to 5000 rpm, part to full load, conserve mass and order the pressures",
          "[plant][engine][steady]") {
  const MeanValueEngine eng;
  const auto& p = eng.parameters();
  int points = 0;
  spool::test::over_steady_state_grid([&](const EngineInput& u) {
    const auto op = steady_state(eng, u);
    REQUIRE(op);
    const auto& x = op->state;
    const auto& s = op->signals;
    ++points;
    // mass: every junction of the air path balances within 0.1 %; pressures: each
    // restriction drops pressure in the direction of the flow
    spool::test::check_mass_and_pressures(*op, u);
    CHECK(s.w_exhaust == Approx(s.w_cylinder_air * (1 + 1 / p.stoichiometric_afr)).epsilon(1e-12));
    // the turbo below its speed limit, the compressor inside the VEP4 map's range
    CHECK(x[w_tc] < p.turbo_speed_limit);
    CHECK(s.compressor_ratio < 3.5885);
    CHECK(s.w_compressor * std::sqrt(u.ambient_temperature / 298.0) / (x[p_af] / 101300.0) < 0.2085);
    CHECK(x[w_tc] * 30 / std::numbers::pi * std::sqrt(298.0 / u.ambient_temperature) < 203718.0);
    // plausible for a 2.0 L engine
    CHECK(s.volumetric_efficiency > 0.6);
    CHECK(s.volumetric_efficiency < 1.05);
    CHECK(s.t_exhaust_manifold > 900.0);
    CHECK(s.t_exhaust_manifold < 1300.0);
    const double bmep = 4 * std::numbers::pi * s.torque / p.displacement;
    CHECK(bmep < 25e5);
    if (u.throttle >= 30.0) CHECK(s.torque > 0.0);
  });
  CHECK(points == 40);
}

// Table 5.1 measured T_t of about 0.35 s and T_p of about 0.08 s at 1.59 g/rev.
TEST_CASE("at high load, wastegate to turbo speed takes 0.2-1.0 s and turbo speed to boost 0.03-0.2 s",
          "[plant][engine][dynamics]") {
  const MeanValueEngine eng;
  for (double rpm : {2000.0, 3000.0, 4000.0})
    for (double air : {1.2e-3, 1.6e-3}) {
      EngineInput u;
      u.engine_speed = rpm * std::numbers::pi / 30;
      const auto wg = wastegate_for_air(eng, u, air);
      INFO(rpm << " rpm, " << 1e3 * air << " g/rev");
      REQUIRE(wg);
      u.wastegate = *wg;
      const double step = *wg > 0.05 ? -0.05 : 0.05;
      const auto r = step_record(eng, u, [step](EngineInput& v) { v.wastegate += step; }, 1.0, 5.0);
      REQUIRE(r);
      const auto id = spool::identify_boost_dynamics(deviation(r->wastegate), deviation(r->turbo_speed),
                                                     deviation(r->boost_pressure), spool::units::ms(10.0),
                                                     2);  // delays of 0-2 samples: the model has no transport delay
      REQUIRE(id);
      std::printf("engine at %.0f rpm, %.1f g/rev (wastegate %.3f): T_t %.3f s (fit %.1f %%), T_p %.3f s (fit %.1f %%)\n", rpm,
                  1e3 * air, *wg, id->speed.model.T, id->speed.fit_percent, id->boost.model.T, id->boost.fit_percent);
      CHECK(id->speed.model.T >= 0.2);
      CHECK(id->speed.model.T <= 1.0);
      CHECK(id->boost.model.T >= 0.03);
      CHECK(id->boost.model.T <= 0.2);
      CHECK(id->speed.fit_percent > 90.0);
      CHECK(id->boost.fit_percent > 90.0);
    }
}

TEST_CASE("the engine model's derivative is finite for any input and allocation-free", "[plant][engine][hostile]") {
  const MeanValueEngine eng;
  EngineInput u;
  const EngineState x0 = eng.initial_state(u);
  const auto hostile = spool::test::hostile_values<double>();
  bool finite = true;
  std::size_t counted = 0;
  {
    spool::test::AllocationGuard guard;
    for (double v : hostile) {
      for (int i = 0; i < engine_states; ++i) {
        EngineState x = x0;
        x[i] = v;
        finite = finite && eng.derivative(x, u).allFinite();
      }
      EngineInput w = u;
      w.throttle = v;
      w.wastegate = v;
      w.engine_speed = v;
      w.lambda = v;
      w.ambient_pressure = v;
      w.ambient_temperature = v;
      w.bypass = v;
      finite = finite && eng.derivative(x0, w).allFinite();
    }
    counted = guard.allocations();
  }
  CHECK(finite);
  CHECK(counted == 0);
}

// Section 3.3: from an operating point's air flow and turbo speed alone, the bench must find
// the wastegate that gives them (the throttle is nearly without effect near wide open, so it
// is not asked to match there).
TEST_CASE("the validation bench holds a measured air flow and turbo speed and finds the wastegate behind them",
          "[plant][engine][bench]") {
  const MeanValueEngine eng;
  for (auto [rpm, throttle, wastegate] : {std::tuple{3000.0, 100.0, 0.3}, {4000.0, 60.0, 0.3}, {4000.0, 100.0, 0.4}, {2000.0, 100.0, 0.15}}) {
    EngineInput u;
    u.engine_speed = rpm * std::numbers::pi / 30;
    u.throttle = throttle;
    u.wastegate = wastegate;
    const auto op = steady_state(eng, u);
    REQUIRE(op);
    const double w = op->signals.w_compressor, n = op->state[w_tc];
    u.throttle = 50.0;  // the bench starts elsewhere: half throttle, wastegate open
    const auto bench = run_validation_bench(eng, u, w, n, 20.0);
    REQUIRE(bench);
    std::printf("bench at %.0f rpm: holds %.4f kg/s and %.0f rad/s with throttle %.1f %% and wastegate %.3f (the point's: %.0f %%, %.3f)\n",
                rpm, bench->air_flow, bench->turbo_speed, bench->throttle, bench->wastegate, throttle, wastegate);
    CHECK(bench->air_flow == Approx(w).epsilon(0.01));
    CHECK(bench->turbo_speed == Approx(n).epsilon(0.01));
    CHECK(bench->wastegate == Approx(wastegate).margin(0.01));
  }
  CHECK_FALSE(run_validation_bench(eng, EngineInput{}, -1.0, 1000.0, 1.0));
}

// The shapes of docs/plant/engine.md's step plots (as in Figs. 5.41-5.42): a throttle step at
// 3000 rpm lifts the intake-manifold pressure at once (its fast part, the manifold filling),
// drawing the boost pressure down for a moment, and the rest follows the turbo as it spools up
// over its own, much longer time constant; a wastegate step moves the turbo speed first and the
// boost pressure after it.
TEST_CASE("step shapes: the manifold before the turbo on a throttle step, the turbo before the boost on a wastegate step",
          "[plant][engine][steps]") {
  const MeanValueEngine eng;
  EngineInput u;
  u.engine_speed = 3000 * std::numbers::pi / 30;
  u.throttle = 40.0;
  u.wastegate = 0.3;
  const auto r = step_record(eng, u, [](EngineInput& v) { v.throttle = 100.0; }, 1.0, 4.0).value();
  const std::size_t k0 = 100, end = r.t.size() - 1;  // the step, the end
  const auto share = [&](const std::vector<double>& v, std::size_t k) { return (v[k] - v[k0 - 1]) / (v[end] - v[k0 - 1]); };
  // 50 ms after the step the manifold has made a third of its whole rise, the turbo about a
  // ninth (1 - exp(-0.05 / T_t) for its T_t of about 0.4 s)
  CHECK(share(r.intake_pressure, k0 + 5) > 0.3);
  CHECK(share(r.turbo_speed, k0 + 5) < 0.15);
  CHECK(share(r.intake_pressure, k0 + 5) > 2.0 * share(r.turbo_speed, k0 + 5));
  double dip = r.boost_pressure[k0 - 1];
  for (std::size_t k = k0; k < k0 + 20; ++k) dip = std::min(dip, r.boost_pressure[k]);
  CHECK(dip < r.boost_pressure[k0 - 1] - 200.0);  // Pa: the intercooler volume drains into the manifold
  CHECK(r.boost_pressure[end] > r.boost_pressure[k0 - 1]);
  u.throttle = 100.0;
  u.wastegate = 0.6;
  const auto w = step_record(eng, u, [](EngineInput& v) { v.wastegate = 0.2; }, 1.0, 4.0).value();
  const auto share_w = [&](const std::vector<double>& v, std::size_t k) { return (v[k] - v[k0 - 1]) / (v.back() - v[k0 - 1]); };
  for (std::size_t k : {k0 + 5, k0 + 20, k0 + 50}) CHECK(share_w(w.turbo_speed, k) > share_w(w.boost_pressure, k));
  CHECK(share_w(w.turbo_speed, k0 + 50) > 0.5);  // the turbo's time constant is well below a second
}

#include "spool/setpoint/map_setpoint.hpp"
#include "spool/setpoint/physical_setpoint.hpp"
#include "spool/setpoint/zero_slope_setpoint.hpp"

#include "support/allocation_guard.hpp"
#include "support/sequences.hpp"
#include "turbo/synthetic_maps.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

using namespace spool;
using namespace spool::units;

namespace {
ExtendedEllipseCompressor<double> test_support_model() { return test::synthetic_extended_ellipse(3.5); }

// (4.12) with known c1, c2, c3: Pi = (1 + (c1 w^2 + c2 m w + c3 m^2) / (rho c_p T))^(1/k)
constexpr PhysicalSetpointParameters physical_truth{8.5e-4, 2.6e1, -1.3e6};
double physical_pressure_ratio(double w, double m, double p, double t) {
  const auto gas = air<double>();
  const double rho = p / (gas.R.value() * t);
  const double energy = physical_truth.c1 * w * w + physical_truth.c2 * m * w + physical_truth.c3 * m * m;
  return std::pow(1.0 + energy / (rho * gas.cp().value() * t), 1.0 / gas.isentropic_exponent());
}
CompressorMap physical_map() {
  CompressorMap map;
  map.source = "synthetic (4.12)";
  for (int i = 0; i < 5; ++i) {
    const double w = 6000.0 + 2500.0 * i;
    CompressorSpeedLine line{rad_per_s(w), {}};
    for (int j = 0; j < 6; ++j) {
      const double m = 0.03 + 0.012 * i + 0.02 * j;
      line.points.push_back({kg_per_s(m), physical_pressure_ratio(w, m, 100e3, 298.0), 0.7});
    }
    map.lines.push_back(line);
  }
  return map;
}
// A fit of points drawn from (4.12) with physical_truth: c1, c2, c3 back, and (4.13) exact on them.
void check_recovers_truth(const Expected<PhysicalSetpointFit>& fit) {
  REQUIRE(fit);
  CHECK(fit->parameters.c1 == Approx(physical_truth.c1).epsilon(1e-6));
  CHECK(fit->parameters.c2 == Approx(physical_truth.c2).epsilon(1e-6));
  CHECK(fit->parameters.c3 == Approx(physical_truth.c3).epsilon(1e-6));
  CHECK(fit->speed_error.max < 1e-6);
}
}  // namespace

TEST_CASE("the physical set point fit recovers c1, c2, c3 of (4.12)", "[setpoint][physical]") {
  auto fit = fit_physical_setpoint(physical_map());
  check_recovers_truth(fit);
}

TEST_CASE("the physical set point fit recovers c1, c2, c3 from operating points at their own inlet conditions", "[setpoint][physical]") {
  // points of (4.12) at three inlet pressures (and temperatures, which cancel in its left side,
  // rho c_p T_01 = p_01 c_p / R): one fit over all of them, since that left side carries each
  // point's inlet pressure
  std::vector<PhysicalSetpointSample> points;
  for (double p : {80e3, 95e3, 101.3e3})
    for (double t : {263.0, 293.0, 318.0})
      for (double w : {7000.0, 11000.0, 15000.0})
        for (double m : {0.04, 0.08, 0.12})
          if (const double pi = physical_pressure_ratio(w, m, p, t); pi > 1)
            points.push_back({pi, kg_per_s(m), rad_per_s(w), Pa(p), kelvin(t)});
  REQUIRE(points.size() > 40);
  auto fit = fit_physical_setpoint(points);
  check_recovers_truth(fit);
}

TEST_CASE("the physical set point fit of a map takes the map's reference conditions as the inlet", "[setpoint][physical]") {
  // the map of (4.12) drawn at 85 kPa: fitted as if at another inlet pressure, c1, c2, c3 would
  // all be off by 85 / p_ref
  CompressorMap map;
  map.source = "synthetic (4.12) at 85 kPa";
  map.reference = {Pa(85e3), kelvin(280.0)};
  for (double w : {7000.0, 10000.0, 13000.0})
    for (double m : {0.05, 0.08, 0.11}) {
      if (map.lines.empty() || map.lines.back().corrected_speed.value() != w) map.lines.push_back({rad_per_s(w), {}});
      map.lines.back().points.push_back({kg_per_s(m), physical_pressure_ratio(w, m, 85e3, 280.0), 0.7});
    }
  auto fit = fit_physical_setpoint(map);
  check_recovers_truth(fit);
  // and names a bad point by its line and place
  map.lines[1].points[2].corrected_mass_flow = kg_per_s(INFINITY);
  CHECK_THAT(fit_physical_setpoint(map).error().message,
             Catch::Contains("synthetic (4.12) at 85 kPa") && Catch::Contains("speed line 1, point 2 (counted from 0) is out of range"));
}

TEST_CASE("the physical set point fit names its bad points", "[setpoint][physical]") {
  std::vector<PhysicalSetpointSample> points{{1.5, kg_per_s(0.05), rad_per_s(9000.0), Pa(100e3), kelvin(298.0)},
                                             {1.8, kg_per_s(0.08), rad_per_s(12000.0), Pa(100e3), kelvin(298.0)}};
  auto r = fit_physical_setpoint(points, air<double>(), "the bench's points");
  REQUIRE_FALSE(r);
  CHECK(r.error().code == Errc::invalid_argument);
  CHECK_THAT(r.error().message, Catch::Contains("the bench's points") && Catch::Contains("too few points"));
  points.push_back({0.9, kg_per_s(0.1), rad_per_s(14000.0), Pa(100e3), kelvin(298.0)});
  r = fit_physical_setpoint(points, air<double>(), "the bench's points");
  REQUIRE_FALSE(r);
  CHECK_THAT(r.error().message, Catch::Contains("the bench's points") && Catch::Contains("point 2 (counted from 0) is out of range"));
  // an infinite value passes every "> 0"; the finiteness check refuses it
  points.back() = {2.0, kg_per_s(0.1), rad_per_s(INFINITY), Pa(100e3), kelvin(298.0)};
  CHECK_THAT(fit_physical_setpoint(points).error().message, Catch::Contains("point 2 (counted from 0) is out of range"));
  points.back() = {2.0, kg_per_s(0.1), rad_per_s(14000.0), Pa(100e3), kelvin(NAN)};
  CHECK_THAT(fit_physical_setpoint(points).error().message, Catch::Contains("point 2 (counted from 0) is out of range"));
}

TEMPLATE_TEST_CASE("the physical set point (4.13) inverts (4.12) at any inlet condition", "[setpoint][physical]", float,
                   double) {
  using T = TestType;
  PhysicalSetpoint<T> f1(physical_truth, rpm(250000.0));
  for (double p01 : {80e3, 100e3}) {
    for (double t01 : {263.0, 298.0, 318.0}) {
      const double w = 14000.0, m = 0.12;
      const double pi = physical_pressure_ratio(w, m, p01, t01);
      const auto out = f1.step({Pa(static_cast<T>(pi * p01)), kg_per_s(static_cast<T>(m)), Pa(static_cast<T>(p01)),
                                kelvin(static_cast<T>(t01))});
      CHECK(out.turbo_speed.value() == Approx(w).epsilon(std::is_same_v<T, float> ? 2e-4 : 1e-9));
    }
  }
}

TEMPLATE_TEST_CASE("the zero-slope set point is (4.16) with the inlet temperature correction", "[setpoint][zero_slope]",
                   float, double) {
  using T = TestType;
  // N_max = 200 krpm, Pi_max = 4, e = 2.29, T_ref = 298 K; request Pi = 2.5 at 308 K inlet
  ZeroSlopeSetpoint<T> f1({rpm(200000.0), 4.0, kelvin(298.0), 2.29}, rpm(230000.0));
  const auto out = f1.step({kPa(T(250)), kg_per_s(T(0.1)), kPa(T(100)), kelvin(T(308))});
  const double expected = 200000.0 * std::pow(1.5 / 3.0, 1.0 / 2.29) * std::sqrt(308.0 / 298.0);
  CHECK(to_rpm(out.turbo_speed) == Approx(expected).epsilon(1e-5));
  // no mass-flow dependence, and the ceiling
  CHECK(f1.step({kPa(T(250)), kg_per_s(T(0.3)), kPa(T(100)), kelvin(T(308))}).turbo_speed.value() == out.turbo_speed.value());
  CHECK(to_rpm(f1.step({kPa(T(900)), kg_per_s(T(0.1)), kPa(T(100)), kelvin(T(298))}).turbo_speed) ==
        Approx(230000.0).epsilon(1e-6));
  // the coefficients the step uses, as the block reports them: N_max and the ceiling in rad/s,
  // 1 / (Pi_max - 1), 1 / e, T_ref
  const auto k = f1.coefficients();
  const double rad_per_rpm = 2.0 * std::numbers::pi / 60.0;
  CHECK(k.max_map_speed == Approx(200000.0 * rad_per_rpm).epsilon(1e-7));
  CHECK(k.inv_pressure_ratio_span == Approx(1.0 / 3.0).epsilon(1e-7));
  CHECK(k.inv_exponent == Approx(1.0 / 2.29).epsilon(1e-7));
  CHECK(k.reference_temperature == Approx(298.0).epsilon(1e-7));
  CHECK(k.max_speed == Approx(230000.0 * rad_per_rpm).epsilon(1e-7));
}

TEST_CASE("the zero-slope exponent is recovered from points on (4.15)", "[setpoint][zero_slope]") {
  CompressorMap map;
  map.source = "synthetic (4.15)";
  for (int i = 1; i <= 6; ++i) {
    const double n = i / 6.0;
    CompressorSpeedLine line{rpm(150000.0 * n), {}};
    const double pi_z = 1.0 + 2.8 * std::pow(n, 2.29);
    line.points = {{kg_per_s(0.05), pi_z, 0.7}, {kg_per_s(0.10), pi_z - 0.1, 0.7}, {kg_per_s(0.15), pi_z - 0.3, 0.7}};
    map.lines.push_back(line);
  }
  auto e = estimate_zero_slope_exponent(map);
  REQUIRE(e);
  CHECK(e->parameters.exponent == Approx(2.29).epsilon(1e-6));
  CHECK(e->least_squares_exponent == Approx(2.29).epsilon(1e-6));
  CHECK(std::abs(e->worst_overestimate) < 1e-6);
  CHECK(e->parameters.max_pressure_ratio == Approx(3.8).epsilon(1e-12));
  // a tighter overestimate limit than the points allow lowers the exponent until it holds
  map.lines[0].points[0].pressure_ratio += 0.05;  // the lowest line sits above the law
  auto limited = estimate_zero_slope_exponent(map, 0.0);
  REQUIRE(limited);
  CHECK(limited->worst_overestimate <= 1e-9);
  CHECK(limited->parameters.exponent < limited->least_squares_exponent);
}

TEMPLATE_TEST_CASE("set points hold on non-finite input, stay within their ceiling and allocate nothing", "[setpoint]",
                   float, double) {
  using T = TestType;
  PhysicalSetpoint<T> physical(physical_truth, rpm(220000.0));
  ZeroSlopeSetpoint<T> zero_slope({rpm(200000.0), 4.0, kelvin(298.0), 2.29}, rpm(220000.0));
  const T ceiling = static_cast<T>(rpm(220000.0).value());
  const auto normal = SetpointInput<T>{kPa(T(180)), kg_per_s(T(0.1)), kPa(T(100)), kelvin(T(298))};
  const T held_p = physical.step(normal).turbo_speed.value();
  const T held_z = zero_slope.step(normal).turbo_speed.value();
  const auto hostile = test::hostile_values<T>();
  bool finite = true, within = true;
  std::size_t counted = 0;
  {
    spool::test::AllocationGuard guard;
    for (T a : hostile)
      for (T b : hostile) {
        const SetpointInput<T> in{Pa(a), kg_per_s(b), Pa(b), kelvin(a)};
        const T wp = physical.step(in).turbo_speed.value(), wz = zero_slope.step(in).turbo_speed.value();
        finite = finite && std::isfinite(wp) && std::isfinite(wz);
        within = within && wp >= T(0) && wp <= ceiling && wz >= T(0) && wz <= ceiling;
      }
    counted = guard.allocations();
  }
  CHECK(finite);
  CHECK(within);
  CHECK(counted == 0);
  physical.reset();
  zero_slope.reset();
  (void)physical.step(normal);
  (void)zero_slope.step(normal);
  const SetpointInput<T> nan_in{Pa(std::numeric_limits<T>::quiet_NaN()), kg_per_s(T(0.1)), kPa(T(100)), kelvin(T(298))};
  CHECK(physical.step(nan_in).turbo_speed.value() == held_p);
  CHECK(zero_slope.step(nan_in).turbo_speed.value() == held_z);
}

TEMPLATE_TEST_CASE("the map look-up set point (4.14) inverts the compressor model on its grid", "[setpoint][map]", float,
                   double) {
  using T = TestType;
  const auto model = test_support_model();
  // exact at the grid nodes: pick a node and check it against the model's flow
  auto f1 = make_map_setpoint<T, 32, 32>(model, {1.0, 3.6, 0.0, 0.31}, rpm(250000.0));
  REQUIRE(f1);
  const auto& tab = f1->table();
  int checked = 0;
  for (std::size_t i = 4; i < 32; i += 9)
    for (std::size_t j = 4; j < 32; j += 9) {
      const double pi = tab.breakpoints_x()[i], m = tab.breakpoints_y()[j];
      const double w = tab.values()[i][j];
      if (w <= 0 || w >= 1.29 * model.max_speed.value()) continue;  // outside the model's speed lines
      CHECK(model.corrected_mass_flow_at(w / model.max_speed.value(), pi) == Approx(m).epsilon(1e-5));
      ++checked;
    }
  CHECK(checked >= 4);
  // at reference inlet conditions the request goes straight to the table; at 318 K the speed scales by sqrt(318/298)
  const double pi = 2.2, m = 0.15;
  const T at_ref = f1->step({kPa(T(220)), kg_per_s(T(m)), kPa(T(100)), kelvin(T(298))}).turbo_speed.value();
  CHECK(at_ref == Approx(tab(static_cast<T>(pi), static_cast<T>(m))).epsilon(1e-6));
  const double m_corr = m * std::sqrt(318.0 / 298.0);
  const T hot = f1->step({kPa(T(220)), kg_per_s(T(m)), kPa(T(100)), kelvin(T(318))}).turbo_speed.value();
  CHECK(hot == Approx(tab(static_cast<T>(pi), static_cast<T>(m_corr)) * std::sqrt(318.0 / 298.0)).epsilon(1e-5));
  // hostile input holds and stays within the ceiling
  for (T x : test::hostile_values<T>()) {
    const T w = f1->step({Pa(x), kg_per_s(x), kPa(T(100)), kelvin(T(298))}).turbo_speed.value();
    REQUIRE(std::isfinite(w));
    REQUIRE(w >= T(0));
    REQUIRE(w <= static_cast<T>(rpm(250000.0).value()));
  }
  CHECK(make_map_setpoint<T, 4, 4>(model, {0.9, 3.6, 0.0, 0.3}, rpm(250000.0)).error().code == Errc::invalid_argument);
}

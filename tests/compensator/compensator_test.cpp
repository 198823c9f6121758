#include "spool/compensator/empirical_compensator.hpp"
#include "spool/compensator/fit_empirical_compensator.hpp"
#include "spool/compensator/fit_physical_compensator.hpp"
#include "spool/compensator/physical_compensator.hpp"

#include "compensator/test_compensators.hpp"
#include "reference/compensator_reference.hpp"
#include "support/allocation_guard.hpp"
#include "support/sequences.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <type_traits>

using namespace spool;
using namespace spool::units;
namespace ref = spool::reference;

static_assert(Compensator<EmpiricalCompensator<float>>);
static_assert(Compensator<EmpiricalCompensator<double>>);
static_assert(Compensator<PhysicalCompensator<float>>);
static_assert(Compensator<PhysicalCompensator<double, RestrictionTurbine<double>, 2>>);

namespace {
const EmpiricalCompensatorParameters empirical_truth = test::empirical_compensator;
auto physical_truth() { return test::physical_compensator(); }

template <class T>
CompensatorInput<T> operating_point(double air, double fuel = 0.0) {
  return {kg_per_s(static_cast<T>(air)), kg_per_s(static_cast<T>(fuel)), Pa(static_cast<T>(ref::compensator_p_amb)),
          kelvin(static_cast<T>(ref::compensator_t_amb))};
}

std::vector<EmpiricalCompensatorSample> empirical_samples(const std::vector<ref::CompensatorRow>& rows) {
  std::vector<EmpiricalCompensatorSample> s;
  for (const auto& r : rows) s.push_back({r.position, kg_per_s(r.air_flow), rad_per_s(r.speed)});
  return s;
}
std::vector<PhysicalCompensatorSample> physical_samples(const std::vector<ref::CompensatorRow>& rows) {
  std::vector<PhysicalCompensatorSample> s;
  for (const auto& r : rows)
    s.push_back({r.position, kg_per_s(r.air_flow), kg_per_s(r.fuel_flow), rad_per_s(r.speed), Pa(ref::compensator_p_amb),
                 kelvin(ref::compensator_t_amb), kelvin(r.t_em), Pa(r.p_t), Pa(r.p_em)});
  return s;
}

template <class Comp>
void check_round_trip(const Comp& comp, double tolerance, std::initializer_list<double> air_flows, double fuel_ratio) {
  using T = typename Comp::scalar;
  double worst = 0;
  for (double m : air_flows) {
    const auto op = operating_point<T>(m, m * fuel_ratio);
    for (int i = 0; i <= 200; ++i) {
      const T u = static_cast<T>(i / 200.0);
      const auto inv = comp.inverse(comp.speed(ratio(u), op), op);
      worst = std::max(worst, std::abs(static_cast<double>(inv.position.value()) - static_cast<double>(u)));
    }
  }
  INFO("worst |f^-1(f(u)) - u| = " << worst);
  CHECK(worst < tolerance);
}

template <class Comp>
void check_hostile(const Comp& comp) {
  using T = typename Comp::scalar;
  const auto hostile = test::hostile_values<T>();
  std::vector<T> values = hostile;
  for (T v : {T(0.05), T(0.1), T(2000), T(15000), T(1e5), T(298)}) values.push_back(v);
  bool finite = true, within = true;
  std::size_t counted = 0;
  {
    test::AllocationGuard guard;
    for (T w : values)
      for (T m : values)
        for (T amb : {values[0], values[2], values[values.size() - 1], values[values.size() - 3]}) {
          const CompensatorInput<T> op{kg_per_s(m), kg_per_s(m * T(0.068)), Pa(amb * T(335.6)), kelvin(amb)};
          const auto inv = comp.inverse(rad_per_s(w), op);
          const T u = inv.position.value();
          finite = finite && std::isfinite(u) && std::isfinite(inv.speed.value()) &&
                   std::isfinite(comp.speed(ratio(w), op).value());
          within = within && u >= T(0) && u <= T(1);
        }
    counted = guard.allocations();
  }
  CHECK(finite);
  CHECK(within);
  CHECK(counted == 0);
}
}  // namespace

TEMPLATE_TEST_CASE("the empirical compensator is (4.35) and its inverse (4.36)", "[compensator][empirical]", float, double) {
  using T = TestType;
  auto comp = design_empirical_compensator<T>(empirical_truth);
  REQUIRE(comp);
  const auto op = operating_point<T>(0.1);
  const double a = 9.0e4 * 0.1 + 1500.0, c = 4.0e4 * 0.1 + 900.0;
  const double eps = std::is_same_v<T, float> ? 1e-6 : 1e-14;
  CHECK(comp->speed(ratio(T(0.4)), op).value() == Approx(a * std::exp(-1.2 * 0.4) + c).epsilon(eps));
  const auto r = comp->range(op);
  CHECK(r.closed.value() == Approx(a + c).epsilon(eps));
  CHECK(r.open.value() == Approx(a * std::exp(-1.2) + c).epsilon(eps));
  // (4.36) by hand
  const double w = 9000.0;
  const auto inv = comp->inverse(rad_per_s(T(w)), op);
  CHECK(inv.position.value() == Approx(-std::log((w - c) / a) / 1.2).epsilon(std::is_same_v<T, float> ? 1e-5 : 1e-13));
  CHECK(inv.saturation == CompensatorSaturation::none);
  CHECK(inv.speed.value() == T(w));
  // out of range: clamped, and the speed reported is f_turb of the returned end
  const auto above = comp->inverse(rad_per_s(T(50000)), op);
  CHECK(above.position.value() == T(0));
  CHECK(above.saturation == CompensatorSaturation::closed);
  CHECK(above.speed.value() == Approx(a + c).epsilon(eps));
  const auto below = comp->inverse(rad_per_s(T(100)), op);
  CHECK(below.position.value() == T(1));
  CHECK(below.saturation == CompensatorSaturation::open);
  CHECK(below.speed.value() == Approx(a * std::exp(-1.2) + c).epsilon(eps));
  // the coefficients inverse() and speed() use, as the block reports them
  const auto k = comp->coefficients();
  CHECK(k.a1 == Approx(9.0e4).epsilon(eps));
  CHECK(k.a2 == Approx(1500.0).epsilon(eps));
  CHECK(k.b == Approx(1.2).epsilon(eps));
  CHECK(k.c1 == Approx(4.0e4).epsilon(eps));
  CHECK(k.c2 == Approx(900.0).epsilon(eps));
  CHECK(k.min_air_flow == Approx(0.03).epsilon(eps));
  CHECK(k.max_air_flow == Approx(0.2).epsilon(eps));
  CHECK(k.exp_minus_b == Approx(std::exp(-1.2)).epsilon(eps));
}

TEST_CASE("the empirical compensator round-trips over the whole travel", "[compensator][empirical]") {
  check_round_trip(*design_empirical_compensator<double>(empirical_truth), 1e-12, {0.03, 0.08, 0.14, 0.2}, 0.0);
  check_round_trip(*design_empirical_compensator<float>(empirical_truth), 1e-5, {0.03, 0.08, 0.14, 0.2}, 0.0);
}

TEMPLATE_TEST_CASE("the empirical compensator is finite and within the travel for any input, without allocating",
                   "[compensator][empirical][hostile]", float, double) {
  check_hostile(*design_empirical_compensator<TestType>(empirical_truth));
}

TEST_CASE("design_empirical_compensator names what is wrong", "[compensator][empirical]") {
  auto p = empirical_truth;
  p.b = -0.5;
  auto e = design_empirical_compensator<double>(p);
  REQUIRE_FALSE(e);
  CHECK_THAT(e.error().message, Catch::Contains("b = -0.5"));
  p = empirical_truth;
  p.a2 = -1e5;  // a(m) < 0 at the low end
  REQUIRE_FALSE(design_empirical_compensator<double>(p));
  p = empirical_truth;
  p.max_air_flow = kg_per_s(0.01);
  REQUIRE_FALSE(design_empirical_compensator<double>(p));
  p = empirical_truth;
  p.c1 = NAN;
  CHECK(design_empirical_compensator<double>(p).error().code == Errc::not_finite);
}

TEST_CASE("the empirical fit recovers (4.35) from exact data at loads that move the air flow", "[compensator][empirical][fit]") {
  // each wastegate setting at six loads; the air flow grows as the wastegate closes, so no two
  // settings share an air flow and step 1 must interpolate
  const auto truth = *design_empirical_compensator<double>(empirical_truth);
  std::vector<EmpiricalCompensatorSample> samples;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j < 6; ++j) {
      const double u = i / 10.0, m = (0.04 + 0.02 * j) * (1.0 + 0.25 * (1.0 - u));
      samples.push_back({u, kg_per_s(m), truth.speed(ratio(u), operating_point<double>(m))});
    }
  auto fit = fit_empirical_compensator(samples);
  REQUIRE(fit);
  CHECK(fit->per_flow.size() == 8);
  for (const auto& f : fit->per_flow) CHECK(f.b == Approx(1.2).epsilon(1e-6));
  const auto& p = fit->laws;
  CHECK(p.a1 == Approx(empirical_truth.a1).epsilon(1e-6));
  CHECK(p.a2 == Approx(empirical_truth.a2).epsilon(1e-6));
  CHECK(p.b == Approx(empirical_truth.b).epsilon(1e-6));
  CHECK(p.c1 == Approx(empirical_truth.c1).epsilon(1e-6));
  CHECK(p.c2 == Approx(empirical_truth.c2).epsilon(1e-6));
  CHECK(fit->error.max < 1e-6);
}

TEST_CASE("the empirical fit rejects data it cannot use, naming the problem", "[compensator][empirical][fit]") {
  std::vector<EmpiricalCompensatorSample> s{{0.0, kg_per_s(0.1), rad_per_s(10000.0)}, {0.5, kg_per_s(0.1), rad_per_s(8000.0)}};
  auto e = fit_empirical_compensator(s);
  REQUIRE_FALSE(e);
  CHECK_THAT(e.error().message, Catch::Contains("2 wastegate settings"));
  s.push_back({1.5, kg_per_s(0.1), rad_per_s(7000.0)});
  e = fit_empirical_compensator(s);
  REQUIRE_FALSE(e);
  CHECK_THAT(e.error().message, Catch::Contains("sample 2") && Catch::Contains("position"));
  s.back().position = 1.0;
  e = fit_empirical_compensator(s);
  REQUIRE_FALSE(e);
  CHECK_THAT(e.error().message, Catch::Contains("fewer than two distinct air flows"));
  s.push_back({0.0, kg_per_s(NAN), rad_per_s(7000.0)});
  CHECK_THAT(fit_empirical_compensator(s).error().message, Catch::Contains("sample 3") && Catch::Contains("air flow"));
}

TEST_CASE("the physical chain reproduces the SciPy steady states", "[compensator][physical]") {
  // tests/reference/generate_compensator_data.py solves the same chain with Brent's method
  auto comp = design_physical_compensator<double>(physical_truth());
  REQUIRE(comp);
  double worst_u = 0, worst_w = 0;
  for (const auto& r : ref::compensator_exact) {
    const auto op = CompensatorInput<double>{kg_per_s(r.air_flow), kg_per_s(r.fuel_flow), Pa(ref::compensator_p_amb),
                                             kelvin(ref::compensator_t_amb)};
    const auto e = comp->exhaust(op);
    CHECK(e.t_em == Approx(r.t_em).epsilon(1e-12));
    CHECK(e.p_t == Approx(r.p_t).epsilon(1e-12));
    worst_u = std::max(worst_u, std::abs(comp->unclamped_position(r.speed, e) - r.position));
    worst_w = std::max(worst_w, std::abs(comp->speed(ratio(r.position), op).value() / r.speed - 1.0));
  }
  INFO("worst position " << worst_u << ", worst relative speed " << worst_w);
  CHECK(worst_u < 1e-9);
  CHECK(worst_w < 1e-9);
}

TEMPLATE_TEST_CASE("the physical compensator round-trips over the whole travel", "[compensator][physical]", float, double) {
  using T = TestType;
  auto comp = design_physical_compensator<T>(physical_truth());
  REQUIRE(comp);
  check_round_trip(*comp, std::is_same_v<T, float> ? 1e-5 : 1e-12, {0.05, 0.09, 0.15}, 1.0 / 14.7);
}

TEMPLATE_TEST_CASE("the physical compensator is finite and within the travel for any input, without allocating",
                   "[compensator][physical][hostile]", float, double) {
  check_hostile(*design_physical_compensator<TestType>(physical_truth()));
}

TEST_CASE("the physical compensator saturates at the ends and reports f_turb there", "[compensator][physical]") {
  auto comp = *design_physical_compensator<double>(physical_truth());
  const auto op = operating_point<double>(0.1, 0.1 / 14.7);
  const auto r = comp.range(op);
  CHECK(r.open.value() < r.closed.value());
  const auto above = comp.inverse(rad_per_s(r.closed.value() * 1.1), op);
  CHECK(above.position.value() == 0.0);
  CHECK(above.saturation == CompensatorSaturation::closed);
  CHECK(above.speed.value() == Approx(r.closed.value()).epsilon(1e-12));
  const auto below = comp.inverse(rad_per_s(r.open.value() * 0.9), op);
  CHECK(below.position.value() == 1.0);
  CHECK(below.saturation == CompensatorSaturation::open);
  CHECK(below.speed.value() == Approx(r.open.value()).epsilon(1e-12));
  // and a wastegate area that shrinks somewhere is refused
  auto p = physical_truth();
  PhysicalCompensatorParameters<SquareRootTurbine<double>, 2> p2{p.zero_flow_temperature, p.temperature_flow_gain, p.heat_transfer,
                                                                 p.backpressure_constant,  p.pressure_ratio_gain,   p.pressure_ratio_exponent,
                                                                 p.turbine, {{4e-4, -3e-4}, exhaust<double>()}, p.max_speed};
  auto bad = design_physical_compensator<double>(p2);
  REQUIRE_FALSE(bad);
  CHECK_THAT(bad.error().message, Catch::Contains("wastegate area must increase"));
}

TEST_CASE("the physical fit recovers the chain's parameters from exact data", "[compensator][physical][fit]") {
  const SquareRootTurbine<double> turbine{ref::compensator_k0, ref::compensator_k1};  // from the turbine map
  auto fit = fit_physical_compensator(physical_samples(ref::compensator_exact), turbine, rpm(260000.0));
  REQUIRE(fit);
  const auto& p = fit->parameters;
  CHECK(p.zero_flow_temperature.value() == Approx(ref::compensator_t0).epsilon(1e-6));
  CHECK(p.temperature_flow_gain == Approx(ref::compensator_k_t).epsilon(1e-6));
  CHECK(p.heat_transfer == Approx(ref::compensator_h_a).epsilon(1e-6));
  CHECK(p.backpressure_constant == Approx(ref::compensator_c_exh).epsilon(1e-9));
  CHECK(p.pressure_ratio_gain == Approx(ref::compensator_c_pi).epsilon(1e-6));
  CHECK(p.pressure_ratio_exponent == Approx(ref::compensator_k_pi).epsilon(1e-6));
  CHECK(p.wastegate.area_coefficients[0] == Approx(ref::compensator_a_max).epsilon(1e-9));
  CHECK(fit->error.max < 1e-6);
}

TEST_CASE("on noisy engine-like data both compensators place the wastegate within 0.03 of travel on average",
          "[compensator][fit][figures]") {
  // the figure of section 4.4 (Figs. 4.14 and 4.19): mean |f^-1(N_t, operating point) - u| over
  // the steady states; docs/compensator/compensators.md shows both side by side
  auto empirical = fit_empirical_compensator(empirical_samples(ref::compensator_noisy));
  REQUIRE(empirical);
  const SquareRootTurbine<double> turbine{ref::compensator_k0, ref::compensator_k1};
  auto physical = fit_physical_compensator(physical_samples(ref::compensator_noisy), turbine, rpm(260000.0));
  REQUIRE(physical);
  std::printf("compensator position error on the noisy data (mean, max): empirical %.4f %.4f (laws only %.4f %.4f), "
              "physical %.4f %.4f\n",
              empirical->error.mean, empirical->error.max, empirical->laws_error.mean, empirical->laws_error.max,
              physical->error.mean, physical->error.max);
  const auto& e = empirical->parameters;
  std::printf("empirical a1 %.6g a2 %.6g b %.6g c1 %.6g c2 %.6g\n", e.a1, e.a2, e.b, e.c1, e.c2);
  CHECK(empirical->error.mean < 0.03);
  CHECK(physical->error.mean < 0.03);
}

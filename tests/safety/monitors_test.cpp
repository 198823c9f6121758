// The monitors and protections of safety/, each against the counts and levels its definition
// gives (sensor_monitors.hpp, actuator_monitor.hpp, protections.hpp), worked out by hand; each
// in float and in double (the levels and counts are chosen away from the rounding of either).
#include "spool/safety/actuator_monitor.hpp"
#include "spool/safety/protections.hpp"
#include "spool/safety/sensor_monitors.hpp"

#include "cascade/test_controller.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace spool;
using namespace spool::test;

namespace {
constexpr double no_value = std::numeric_limits<double>::quiet_NaN();

template <class T>
TurboSpeedMonitor<T> speed_monitor() {
  const auto burst = design_cusum<T>({5.0, 0.05, CusumResidual::direct, 0.0, false}).value();
  return TurboSpeedMonitor<T>({T(300), 20, T(0.5), 200, T(5000), T(1500), burst});
}
template <class T>
std::uint32_t speed_faults(TurboSpeedMonitor<T>& m, double n, double p) {
  return m.step({units::rad_per_s(T(n)), units::Pa(T(p))}).faults;
}
template <class T>
typename TurboSpeedMonitor<T>::output speed_step(TurboSpeedMonitor<T>& m, double n, double p) {
  return m.step({units::rad_per_s(T(n)), units::Pa(T(p))});
}
}  // namespace

TEMPLATE_TEST_CASE("the turbo speed monitor finds a dropout after its debounce, at once healed", "[safety][monitor]", float, double) {
  using T = TestType;
  auto m = speed_monitor<T>();
  for (int k = 0; k < 19; ++k) REQUIRE(speed_faults<T>(m, 0.0, 150e3) == 0);
  CHECK(speed_faults<T>(m, 0.0, 150e3) == FaultStatus::turbo_speed_dropout);  // the 20th sample
  CHECK(speed_faults<T>(m, 10000.0, 150e3) == 0);
  // each failing reading is suspect at once, before the debounce: a jump, a dropout, no reading
  CHECK_FALSE(speed_step<T>(m, 10100.0, 150e3).suspect);
  CHECK(speed_step<T>(m, 12000.0, 150e3).suspect);
  CHECK(speed_step<T>(m, 0.0, 150e3).suspect);
  CHECK(speed_step<T>(m, no_value, 150e3).suspect);
  m.reset();
  for (int k = 0; k < 19; ++k) REQUIRE(speed_faults<T>(m, no_value, 150e3) == 0);  // no reading is a dropout too
  CHECK(speed_faults<T>(m, no_value, 150e3) == FaultStatus::turbo_speed_dropout);
  CHECK(speed_faults<T>(m, 299.0, 150e3) == FaultStatus::turbo_speed_dropout);
}

TEMPLATE_TEST_CASE("the turbo speed monitor calls a reading stuck only when the boost pressure moves under it", "[safety][monitor]", float, double) {
  using T = TestType;
  auto m = speed_monitor<T>();
  // a steady turbo at a steady boost: unchanged readings are no fault however long
  for (int k = 0; k < 1000; ++k) REQUIRE(speed_faults<T>(m, 10000.0 + 0.2 * (k % 2), 150e3) == 0);
  // the boost pressure leaves by 5 kPa or less: still none; by more: stuck (the 200 samples have passed)
  CHECK(speed_faults<T>(m, 10000.0, 155e3) == 0);
  CHECK(speed_faults<T>(m, 10000.0, 155.1e3) == FaultStatus::turbo_speed_stuck);
  CHECK(speed_faults<T>(m, 10000.0, 150e3) == FaultStatus::turbo_speed_stuck);  // stays until the reading moves
  CHECK(speed_faults<T>(m, 10001.0, 150e3) == 0);
  // the count starts again from the new value: the pressure moving before 200 samples is no fault
  for (int k = 0; k < 199; ++k) REQUIRE(speed_faults<T>(m, 10001.0, 150e3 + 100.0 * k) == 0);
  CHECK(speed_faults<T>(m, 10001.0, 170e3) == FaultStatus::turbo_speed_stuck);  // the 200th sample after it
}

TEMPLATE_TEST_CASE("the turbo speed monitor's CUSUM alarms on a burst of jumps, not on single ones", "[safety][monitor][cusum]", float, double) {
  using T = TestType;
  auto m = speed_monitor<T>();
  // a one-sample spike every 50 samples is two jumps, +1.9, and -2.5 between: never adds up to 5
  for (int k = 0; k < 2000; ++k) REQUIRE(speed_faults<T>(m, k % 50 == 0 ? 12000.0 : 10000.0, 150e3) == 0);
  // a burst: each sample a jump of 2000 rad/s; T = 0.95 j after j jumps, >= 5 at j = 6
  m.reset();
  REQUIRE(speed_faults<T>(m, 10000.0, 150e3) == 0);  // the first reading has nothing to jump from
  for (int j = 1; j <= 5; ++j) REQUIRE(speed_faults<T>(m, j % 2 ? 12000.0 : 10000.0, 150e3) == 0);
  CHECK(speed_faults<T>(m, 10000.0, 150e3) == FaultStatus::turbo_speed_noise);
  // not latched: the statistic falls below the threshold with the first quiet sample
  CHECK(speed_faults<T>(m, 10000.0, 150e3) == 0);
}

TEMPLATE_TEST_CASE("the boost pressure monitor finds readings outside the sensor's range after its debounce", "[safety][monitor]",
                   float, double) {
  using T = TestType;
  BoostPressureMonitor<T> m({T(20e3), T(330e3), 20});
  auto at = [&](double p) { return m.step({units::Pa(T(p))}); };
  for (double p : {no_value, 0.0, 19.9e3, 330.1e3, std::numeric_limits<double>::infinity()}) {
    m.reset();
    for (int k = 0; k < 19; ++k) {
      const auto y = at(p);
      REQUIRE((y.faults == 0 && y.suspect));
    }
    CHECK(at(p).faults == FaultStatus::boost_pressure_range);
    CHECK(at(150e3).faults == 0);
  }
  for (double p : {20e3, 330e3, 101e3}) CHECK_FALSE(at(p).suspect);
}

TEMPLATE_TEST_CASE("the plausibility monitor weighs the turbo speed against the compressor model f1(p_ic, m_a)", "[safety][monitor][cusum]",
                   float, double) {
  using T = TestType;
  // e_0 = 0.05; tol_low 0.1, tol_high 0.2 of the ceiling; thresholds 30 tol (alarm after 30
  // samples at twice the tolerance)
  auto monitor = [] {
    const auto low = design_cusum<T>({3.0, 0.1, CusumResidual::direct, 0.0, false}).value();
    const auto high = design_cusum<T>({6.0, 0.2, CusumResidual::direct, 0.0, false}).value();
    return PlausibilityMonitor<ZeroSlopeSetpoint<T>>({zero_slope<T>(), T(1.0 / ceiling), T(0.05), T(1.25), T(0.02), low, high});
  };
  // (4.16) at 200 kPa from 100 kPa and 298 K: 20000 sqrt(1 / 2); a healthy pair reads e_0 above it
  const double f1 = zero_slope_speed(200e3, 100e3, 298.0) + 0.05 * ceiling;
  auto step = [](auto& m, double n, double p = 200e3, double flow = 0.1) {
    return m.step({units::rad_per_s(T(n)), units::Pa(T(p)), units::kg_per_s(T(flow)), units::kPa(T(100)), units::kelvin(T(298))});
  };
  {
    auto m = monitor();
    const auto y = step(m, f1);
    CHECK(y.residual == Approx(0.05));
    for (int k = 0; k < 1000; ++k) REQUIRE(step(m, f1 - 0.09 * ceiling).faults == 0);  // inside the tolerances
    for (int k = 0; k < 1000; ++k) REQUIRE(step(m, f1 + 0.19 * ceiling).faults == 0);
  }
  {
    // e - e_0 = -0.27: the low statistic grows by 0.17 per sample, 3 / 0.17 = 17.6: the alarm at the 18th
    auto m = monitor();
    for (int k = 0; k < 17; ++k) REQUIRE(step(m, f1 - 0.27 * ceiling).faults == 0);
    const auto y = step(m, f1 - 0.27 * ceiling);
    CHECK(y.faults == FaultStatus::turbo_speed_implausible);
    CHECK(y.residual == Approx(0.05 - 0.27));
  }
  {
    // e - e_0 = +0.43: the high statistic grows by 0.23 per sample, 6 / 0.23 = 26.1: the alarm at the 27th
    auto m = monitor();
    for (int k = 0; k < 26; ++k) REQUIRE(step(m, f1 + 0.43 * ceiling).faults == 0);
    CHECK(step(m, f1 + 0.43 * ceiling).faults == FaultStatus::boost_pressure_implausible);
  }
  {
    // below the pressure ratio 1.25 or the flow 0.02 kg/s the pair is not compared
    auto m = monitor();
    for (int k = 0; k < 1000; ++k) {
      REQUIRE(step(m, 0.5 * f1, 120e3).faults == 0);
      REQUIRE(std::isnan(step(m, 0.5 * f1, 200e3, 0.01).residual));
    }
  }
}

TEMPLATE_TEST_CASE("the actuator monitor finds a reading outside the stops, a valve that does not follow, and a spent I2t budget",
                   "[safety][monitor]", float, double) {
  using T = TestType;
  // stops learned at 0.1 and 0.9; margin 0.15 of the travel; 20 samples; band 0.15, push 0.15 from idle 0.5
  // for 400 samples; 10 A stalled at full duty, 4 A continuous, 60 A^2 s, 1 ms
  const ActuatorMonitor<T> fresh({T(0.15), 20, T(0.15), T(0.15), 400, T(0.5), T(2), T(10), T(16), T(60), T(1e-3)});
  auto step = [](auto& m, double raw, double set_point, double duty, double current = no_value) {
    return m.step({T(raw), T(0.1), T(0.9), units::ratio(T(set_point)), T(duty), T(current)});
  };
  {
    auto m = fresh;
    for (int k = 0; k < 1000; ++k) REQUIRE(step(m, -0.01, 0.0, 0.5).faults == 0);  // y = -0.1375: inside the margin
    for (int k = 0; k < 19; ++k) REQUIRE(step(m, -0.03, 0.0, 0.5).faults == 0);   // y = -0.1625
    CHECK(step(m, -0.03, 0.0, 0.5).faults == FaultStatus::wastegate_outside_stops);
    m.reset();
    for (int k = 0; k < 19; ++k) REQUIRE(step(m, no_value, 0.0, 0.5).faults == 0);
    CHECK(step(m, no_value, 0.0, 0.5).faults & FaultStatus::wastegate_outside_stops);
  }
  {
    // asked for 0.8, stuck at 0.2 (raw 0.26), driven with 0.95: no movement at the 400th sample;
    // i = 10 A * 0.9 = 9 A, E grows by (81 - 16) * 1e-3 per sample: 60 A^2 s at the 924th
    auto m = fresh;
    for (int k = 0; k < 399; ++k) REQUIRE(step(m, 0.26, 0.8, 0.95).faults == 0);
    CHECK(step(m, 0.26, 0.8, 0.95).faults == FaultStatus::wastegate_no_movement);
    for (int k = 400; k < 923; ++k) REQUIRE_FALSE(step(m, 0.26, 0.8, 0.95).faults & FaultStatus::wastegate_overload);
    const auto y = step(m, 0.26, 0.8, 0.95);
    CHECK(y.faults == (FaultStatus::wastegate_no_movement | FaultStatus::wastegate_overload));
    CHECK(y.heat == T(60));
    // idle, it cools at 16 A^2 per s: the budget is back below the limit at once, empty after 3.75 s
    CHECK(step(m, 0.74, 0.8, 0.5).faults == 0);
    for (int k = 0; k < 3750; ++k) (void)step(m, 0.74, 0.8, 0.5);
    CHECK(step(m, 0.74, 0.8, 0.5).heat == T(0));
  }
  {
    // a measured current is used instead of the estimate: 3 A stays in the continuous budget
    auto m = fresh;
    for (int k = 0; k < 100000; ++k) REQUIRE(step(m, 0.74, 0.8, 1.0, 3.0).heat == T(0));
    // a non-finite duty counts as full duty: 10 A
    CHECK(step(m, 0.74, 0.8, no_value).heat == Approx((100.0 - 16.0) * 1e-3));
  }
}

TEMPLATE_TEST_CASE("the overspeed protection opens after its debounce and closes below its hysteresis", "[safety][protection]", float,
                   double) {
  using T = TestType;
  OverspeedProtection<T> p({T(20000), T(19500), 5});
  auto at = [&](double n) { return p.step({units::rad_per_s(T(n))}).active; };
  for (int k = 0; k < 4; ++k) REQUIRE_FALSE(at(20001.0));
  CHECK(at(20001.0));
  CHECK(at(19600.0));
  CHECK(at(no_value));  // a missing reading neither trips nor releases it
  CHECK_FALSE(at(19499.0));
  for (int k = 0; k < 100; ++k) REQUIRE_FALSE(at(no_value));
}

TEMPLATE_TEST_CASE("the overboost protection latches until the request falls to its release level", "[safety][protection]", float,
                   double) {
  using T = TestType;
  OverboostProtection<T> p({T(200e3), T(150e3), 200});
  auto at = [&](double boost, double request) { return p.step({units::Pa(T(boost)), units::Pa(T(request))}).active; };
  for (int k = 0; k < 199; ++k) REQUIRE_FALSE(at(210e3, 180e3));
  CHECK(at(210e3, 180e3));
  CHECK(at(100e3, 180e3));  // the boost has fallen, the request has not
  CHECK(at(100e3, 150.1e3));
  CHECK_FALSE(at(100e3, 150e3));
  // an excursion shorter than the debounce does not trip
  for (int k = 0; k < 10; ++k) {
    for (int j = 0; j < 199; ++j) REQUIRE_FALSE(at(210e3, 180e3));
    REQUIRE_FALSE(at(190e3, 180e3));
  }
}

namespace {
CompressorMap three_line_map() {
  CompressorMap m;
  m.source = "three lines";
  auto line = [](double speed, double w_top, double pi_top) {
    return CompressorSpeedLine{units::rad_per_s(speed),
                               {{units::kg_per_s(0.8 * w_top), 0.97 * pi_top, 0.6},
                                {units::kg_per_s(w_top), pi_top, 0.7},
                                {units::kg_per_s(1.5 * w_top), 0.8 * pi_top, 0.65}}};
  };
  m.lines = {line(10000.0, 0.05, 1.5), line(15000.0, 0.10, 2.0), line(20000.0, 0.15, 2.6)};
  return m;
}
}  // namespace

TEMPLATE_TEST_CASE("the surge limiter cuts the requested pressure ratio to the zero-slope line at the corrected flow",
                   "[safety][protection][surge]", float, double) {
  using T = TestType;
  // breakpoints 0, 0.05, 0.1, 0.15 kg/s: Pi_zs 1, 1.5, 2.0, 2.6; margin 0.1
  const auto s = design_surge_limiter<T, 4>(three_line_map(), 0.1).value();
  auto limit = [&](double request, double flow, double p01 = 100e3, double t01 = 298.0) {
    auto copy = s;
    return copy.step({units::Pa(T(request)), units::kg_per_s(T(flow)), units::Pa(T(p01)), units::kelvin(T(t01))});
  };
  // W = 0.075: Pi_zs = 1.75, limit 1 + 0.9 * 0.75 = 1.675
  CHECK(limit(200e3, 0.075).boost_pressure_request.value() == Approx(167.5e3));
  CHECK(limit(200e3, 0.075).limited);
  CHECK(limit(150e3, 0.075).boost_pressure_request.value() == T(150e3));
  CHECK_FALSE(limit(150e3, 0.075).limited);
  // at 80 kPa and 298 K the same corrected flow is 0.06 kg/s: 80 kPa * 1.675
  CHECK(limit(200e3, 0.06, 80e3).boost_pressure_request.value() == Approx(134e3));
  // at 331.1 K (= 298 * 1.1111) the corrected flow is m * sqrt(331.1 / 298): 0.0711... * 1.054 = 0.075
  CHECK(limit(200e3, 0.075 / std::sqrt(331.1 / 298.0), 100e3, 331.1).boost_pressure_request.value() == Approx(167.5e3));
  // beyond the highest line the ratio is held: 1 + 0.9 * 1.6
  CHECK(limit(400e3, 0.3).boost_pressure_request.value() == Approx(244e3));
  // a non-finite flow or ambient pressure: the request is passed on
  CHECK(limit(200e3, no_value).boost_pressure_request.value() == T(200e3));
  CHECK(limit(200e3, 0.075, no_value).boost_pressure_request.value() == T(200e3));
  // a default-constructed limiter limits nothing
  SurgeLimiter<T, 4> none;
  CHECK(none.step({units::kPa(T(400)), units::kg_per_s(T(0.01)), units::kPa(T(100)), units::kelvin(T(298))}).boost_pressure_request.value() ==
        T(400e3));

  auto bad = [](CompressorMap m, double margin, const char* says) {
    const auto r = design_surge_limiter<T, 4>(m, margin);
    REQUIRE_FALSE(r);
    CHECK_THAT(r.error().message, Catch::Contains(says) && Catch::Contains("three lines"));
  };
  bad(three_line_map(), 1.0, "margin must lie in [0, 1)");
  bad(three_line_map(), -0.1, "margin must lie in [0, 1)");
  auto one = three_line_map();
  one.lines.resize(1);
  bad(one, 0.1, "at least two speed lines");
  auto falling = three_line_map();
  falling.lines[2].points[1].corrected_mass_flow = units::kg_per_s(0.09);
  bad(falling, 0.1, "does not rise with the speed (speed line at 20000");
  auto infinite = three_line_map();
  infinite.lines[1].points[1].pressure_ratio = INFINITY;
  bad(infinite, 0.1, "not finite");
}

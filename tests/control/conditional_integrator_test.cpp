#include "spool/control/conditional_integrator.hpp"

#include "support/allocation_guard.hpp"
#include "support/sequences.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace spool;
using namespace spool::units;

namespace {
template <class T>
ConditionalIntegrator<T> make(std::uint32_t hold = 3) {
  // K_I = 50 rad/s per kPa per s, i.e. 0.05 rad/s per Pa per s; Ts = 10 ms; correction within +-2000 rad/s
  return design_conditional_integrator<T>({.sample_time = ms(10.0), .integral_gain = 0.05, .hold_samples = hold,
                                           .position_tolerance = 0.01, .output_min = -2000.0, .output_max = 2000.0})
      .value();
}
template <class T>
typename ConditionalIntegrator<T>::input at(double ref_kPa, double meas_kPa, double position) {
  return {kPa(static_cast<T>(ref_kPa)), kPa(static_cast<T>(meas_kPa)), ratio(static_cast<T>(position))};
}
}  // namespace

TEMPLATE_TEST_CASE("away from the limits it integrates K_I Ts e per sample", "[conditional_integrator]", float, double) {
  using T = TestType;
  auto ci = make<T>();
  // e = 2 kPa = 2000 Pa: 0.05 * 0.01 * 2000 = 1 rad/s per sample
  for (int k = 1; k <= 20; ++k) {
    const auto out = ci.step(at<T>(150, 148, 0.4));
    CHECK_FALSE(out.blocked);
    CHECK(out.correction.value() == Approx(k).epsilon(1e-5));
  }
}

TEMPLATE_TEST_CASE("(4.26): closed wastegate and too little boost freezes, then resets after the hold",
                   "[conditional_integrator]", float, double) {
  using T = TestType;
  auto ci = make<T>(3);
  for (int k = 0; k < 10; ++k) (void)ci.step(at<T>(150, 148, 0.4));  // builds 10 rad/s
  auto out = ci.step(at<T>(150, 140, 0.0));
  CHECK(out.blocked);
  CHECK(out.correction.value() == Approx(10.0).epsilon(1e-5));  // frozen, 1 of 3
  out = ci.step(at<T>(150, 140, 0.005));
  CHECK(out.correction.value() == Approx(10.0).epsilon(1e-5));  // frozen, 2 of 3 (within the tolerance)
  out = ci.step(at<T>(150, 140, 0.0));
  CHECK(out.correction.value() == 0);  // held for 3 samples: reset
  out = ci.step(at<T>(150, 140, 0.0));
  CHECK(out.correction.value() == 0);  // stays reset while blocked
  out = ci.step(at<T>(150, 149, 0.3));  // free again: integrates from zero
  CHECK_FALSE(out.blocked);
  CHECK(out.correction.value() == Approx(0.5).epsilon(1e-5));
}

TEMPLATE_TEST_CASE("(4.26): open wastegate and too much boost is blocked too; the other directions are not",
                   "[conditional_integrator]", float, double) {
  using T = TestType;
  auto ci = make<T>(2);
  CHECK(ci.step(at<T>(150, 160, 1.0)).blocked);
  CHECK_FALSE(ci.step(at<T>(150, 140, 1.0)).blocked);  // open but boost too low: the loop can close it
  CHECK_FALSE(ci.step(at<T>(150, 160, 0.0)).blocked);  // closed but boost too high: the loop can open it
}

TEMPLATE_TEST_CASE("an interrupted condition does not reset", "[conditional_integrator]", float, double) {
  using T = TestType;
  auto ci = make<T>(3);
  for (int k = 0; k < 5; ++k) (void)ci.step(at<T>(150, 148, 0.4));  // 5 rad/s
  (void)ci.step(at<T>(150, 140, 0.0));
  (void)ci.step(at<T>(150, 140, 0.0));
  (void)ci.step(at<T>(150, 150, 0.2));  // e = 0 and free: count restarts, nothing added
  (void)ci.step(at<T>(150, 140, 0.0));
  const auto out = ci.step(at<T>(150, 140, 0.0));
  CHECK(out.correction.value() == Approx(5.0).epsilon(1e-5));
}

TEMPLATE_TEST_CASE("the correction stays within its limits and holds on non-finite input", "[conditional_integrator]",
                   float, double) {
  using T = TestType;
  auto ci = make<T>();
  for (int k = 0; k < 100000; ++k) (void)ci.step(at<T>(300, 100, 0.5));
  CHECK(ci.step(at<T>(300, 100, 0.5)).correction.value() == T(2000));
  for (T x : test::hostile_values<T>()) {
    for (T y : test::hostile_values<T>()) {
      const auto out = ci.step({Pa(x), Pa(y), ratio(x)});
      REQUIRE(std::isfinite(out.correction.value()));
      REQUIRE(std::abs(out.correction.value()) <= T(2000));
    }
  }
}

TEMPLATE_TEST_CASE("the conditional integrator step allocates nothing", "[conditional_integrator][allocation]", float,
                   double) {
  using T = TestType;
  auto ci = make<T>();
  const auto u = test::uniform_sequence(1000, 0.0, 1.0);
  T sink = 0;
  spool::test::AllocationGuard guard;
  for (double x : u) sink += ci.step(at<T>(150, 150 + 10 * (x - 0.5), x)).correction.value();
  const auto counted = guard.allocations();
  CHECK(counted == 0);
  CHECK(std::isfinite(sink));
}

TEST_CASE("float and double conditional integrators agree within 1e-5", "[conditional_integrator]") {
  auto cd = make<double>();
  auto cf = make<float>();
  const auto u = test::uniform_sequence(3000, 0.0, 1.0, 5);
  double worst = 0;
  // the same sequence for both: the inputs as float represents them
  for (double x0 : u) {
    const float x = static_cast<float>(x0);
    const float m = static_cast<float>(150e3 + 4e3 * (x - 0.45));  // Pa
    const double yd = cd.step({Pa(150e3), Pa(double(m)), ratio(double(x))}).correction.value();
    const double yf = cf.step({Pa(150e3f), Pa(m), ratio(x)}).correction.value();
    worst = std::max(worst, std::abs(yf - yd) / std::max(1.0, std::abs(yd)));
  }
  CHECK(worst < 1e-5);
}

TEST_CASE("design_conditional_integrator names what is wrong", "[conditional_integrator][design]") {
  using O = ConditionalIntegratorOptions;
  CHECK(design_conditional_integrator<float>(O{.sample_time = ms(0.0), .integral_gain = 1}).error().code == Errc::invalid_argument);
  CHECK(design_conditional_integrator<float>(O{.sample_time = ms(10.0), .integral_gain = NAN}).error().code == Errc::not_finite);
  CHECK(design_conditional_integrator<float>(O{.sample_time = ms(10.0), .integral_gain = 1, .hold_samples = 0}).error().code ==
        Errc::invalid_argument);
  CHECK(design_conditional_integrator<float>(O{.sample_time = ms(10.0), .integral_gain = 1, .position_tolerance = 0.6})
            .error().code == Errc::invalid_argument);
  CHECK(design_conditional_integrator<float>(O{.sample_time = ms(10.0), .integral_gain = 1, .output_min = 1, .output_max = 0})
            .error().code == Errc::invalid_argument);
}

TEMPLATE_TEST_CASE("held, it stands still; the reset of (4.26) still acts", "[conditional_integrator][hold]", float, double) {
  using T = TestType;
  auto ci = make<T>(3);
  for (int k = 0; k < 5; ++k) (void)ci.step(at<T>(150, 148, 0.4));  // 5 rad/s
  auto held = at<T>(150, 140, 0.4);
  for (int k = 0; k < 10; ++k) CHECK(ci.step_held(held).correction.value() == Approx(5).epsilon(1e-5));
  held.wastegate_position = ratio(T(0));  // shut with too little boost: blocked, reset after 3
  for (int k = 0; k < 3; ++k) (void)ci.step_held(held);
  CHECK(ci.step_held(held).correction.value() == T(0));
}

#include "spool/control/pid.hpp"

#include "reference/linear_core_reference.hpp"
#include "support/allocation_guard.hpp"
#include "support/sequences.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace spool;
using namespace spool::units;

namespace {
template <class T>
Pid<T> make(const reference::PidCase& c, double lo = -1e9, double hi = 1e9, bool on_measurement = false) {
  return design_pid<T>({c.Kp, c.Ti, c.Td}, {.sample_time = seconds(c.Ts), .mu = c.mu, .output_min = lo,
                                            .output_max = hi, .derivative_on_measurement = on_measurement})
      .value();
}
double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}
}  // namespace

TEST_CASE("the PID output sequence matches lfilter of (4.46) within 1e-12", "[pid]") {
  // Reference: scipy.signal.lfilter of Kp (1 + Ts/(Ti(1 - q)) + Td (1 - q)/((mu Td + Ts) - mu Td q)),
  // q = z^-1, on the error sequence (tests/reference/generate_linear_core.py). Limits far away.
  for (const auto& c : reference::pid_cases()) {
    INFO("Kp=" << c.Kp << " Ti=" << c.Ti << " Td=" << c.Td << " mu=" << c.mu << " Ts=" << c.Ts);
    auto pid = make<double>(c);
    const double scale = max_abs(c.output);
    double worst = 0;
    for (std::size_t k = 0; k < c.error.size(); ++k) {
      const double u = pid.step({ratio(c.error[k]), ratio(0.0)}).u.value();
      worst = std::max(worst, std::abs(u - c.output[k]) / scale);
    }
    CHECK(worst < 1e-12);
  }
}

TEST_CASE("the float PID follows the double one within 1e-5", "[pid]") {
  for (const auto& c : reference::pid_cases()) {
    auto pd = make<double>(c);
    auto pf = make<float>(c);
    const double scale = max_abs(c.output);
    double worst = 0;
    for (double e : c.error) {
      const double ud = pd.step({ratio(e), ratio(0.0)}).u.value();
      const double uf = pf.step({ratio(static_cast<float>(e)), ratio(0.0f)}).u.value();
      worst = std::max(worst, std::abs(uf - ud) / scale);
    }
    CHECK(worst < 1e-5);
  }
}

TEMPLATE_TEST_CASE("back-calculation holds the integrator at u_max - P while saturated", "[pid][antiwindup]", float,
                   double) {
  using T = TestType;
  // PI, Kp = 0.5, Ti = 0.1 s, Ts = 0.01 s (ki = 0.05), limits [0, 1]; error 4 saturates at 1.
  auto pid = design_pid<T>({0.5, 0.1, 0.0}, {.sample_time = seconds(0.01), .output_min = 0.0, .output_max = 1.0}).value();
  for (int k = 0; k < 500; ++k) {
    const auto out = pid.step({ratio(T(4)), ratio(T(0))});
    REQUIRE(out.u.value() == T(1));
  }
  // kb = 1: I = u - P = 1 - 2 = -1, clamped to the output range [0, 1]: 0. No wind-up.
  CHECK(pid.integrator() == Approx(0.0).margin(1e-6));
  // the error reverses to -0.2: v = P + I + ki e = -0.1 + 0 - 0.01 < 0: the output leaves the limit at once
  const auto out = pid.step({ratio(T(-0.2)), ratio(T(0))});
  CHECK(out.u.value() == T(0));
  CHECK(out.unsaturated.value() == Approx(-0.11).epsilon(1e-5));
}

TEMPLATE_TEST_CASE("without saturation the integrator sums Kp Ts / Ti e, with it the clamp holds",
                   "[pid][antiwindup]", float, double) {
  using T = TestType;
  auto pid = design_pid<T>({1.0, 0.2, 0.0}, {.sample_time = seconds(0.01), .output_min = -2.0, .output_max = 2.0}).value();
  // small error: I grows by Kp Ts / Ti e = 0.05 e per sample, exactly
  for (int k = 1; k <= 10; ++k) {
    (void)pid.step({ratio(T(0.5)), ratio(T(0))});
    CHECK(pid.integrator() == Approx(0.025 * k).epsilon(1e-5));
  }
  for (int k = 0; k < 100000; ++k) (void)pid.step({ratio(T(1e3)), ratio(T(0))});
  CHECK(pid.integrator() <= T(2));
  CHECK(pid.integrator() >= T(-2));
}

TEMPLATE_TEST_CASE("track() substitutes the caller's saturation into the integrator (Fig. 4.20)", "[pid][antiwindup]",
                   float, double) {
  using T = TestType;
  // PID with wide own limits; the caller can only apply [0, 0.6] (e.g. the compensator's range)
  auto pid = design_pid<T>({2.0, 0.5, 0.05}, {.sample_time = seconds(0.01), .mu = 0.1, .output_min = -10.0,
                                              .output_max = 10.0})
                 .value();
  (void)pid.step({ratio(T(0.1)), ratio(T(0))});
  const auto out = pid.step({ratio(T(0.4)), ratio(T(0))});
  const T v = out.u.value();
  REQUIRE(v > T(0.6));
  const T before = pid.integrator();
  pid.track(ratio(T(0.6)));
  // kb = 1: the whole difference between what was applied and what was asked leaves the integrator
  CHECK(pid.integrator() == Approx(before + (T(0.6) - v)).epsilon(1e-5));
  // a non-finite report is ignored
  pid.track(ratio(std::numeric_limits<T>::quiet_NaN()));
  CHECK(pid.integrator() == Approx(before + (T(0.6) - v)).epsilon(1e-5));
}

TEMPLATE_TEST_CASE("a controller without integral action keeps no integrator, saturated or not", "[pid][antiwindup]", float,
                   double) {
  using T = TestType;
  // P only, Kp = 1, limits [0.1, 0.9]: a saturating error must leave no offset behind
  auto p = design_pid<T>({1.0, INFINITY, 0.0}, {.sample_time = seconds(0.01), .output_min = 0.1, .output_max = 0.9}).value();
  CHECK(p.integrator() == T(0));
  CHECK(p.step({ratio(T(4)), ratio(T(0))}).u.value() == T(0.9));
  p.track(ratio(T(0.5)));
  CHECK(p.integrator() == T(0));
  CHECK(p.step({ratio(T(0.5)), ratio(T(0))}).u.value() == Approx(0.5).epsilon(1e-6));  // exactly Kp e
  CHECK(p.step({ratio(T(0.3)), ratio(T(0))}).u.value() == Approx(0.3).epsilon(1e-6));
}

TEMPLATE_TEST_CASE("derivative on measurement gives no kick on a set-point jump", "[pid]", float, double) {
  using T = TestType;
  const PidParameters p{1.0, INFINITY, 0.1};  // PD, no integral
  auto on_error = design_pid<T>(p, {.sample_time = seconds(0.01), .mu = 0.1, .output_min = -100, .output_max = 100}).value();
  auto on_meas = design_pid<T>(p, {.sample_time = seconds(0.01), .mu = 0.1, .output_min = -100, .output_max = 100,
                                   .derivative_on_measurement = true})
                     .value();
  (void)on_error.step({ratio(T(0)), ratio(T(0))});
  (void)on_meas.step({ratio(T(0)), ratio(T(0))});
  const T jump_e = on_error.step({ratio(T(1)), ratio(T(0))}).u.value();
  const T jump_m = on_meas.step({ratio(T(1)), ratio(T(0))}).u.value();
  CHECK(jump_m == Approx(1.0).epsilon(1e-6));  // P only
  // D on the error: Kp Td / (mu Td + Ts) = 0.1 / 0.02 = 5 on top of P
  CHECK(jump_e == Approx(6.0).epsilon(1e-6));
}

TEMPLATE_TEST_CASE("the PID step allocates nothing", "[pid][allocation]", float, double) {
  using T = TestType;
  auto pid = design_pid<T>({1.2, 0.4, 0.05}, {.sample_time = seconds(0.01), .output_min = 0.0, .output_max = 1.0}).value();
  const auto e = test::uniform_sequence(1000, -1.0, 1.0);
  T sink = 0;
  spool::test::AllocationGuard guard;
  for (double x : e) {
    sink += pid.step({ratio(static_cast<T>(x)), ratio(T(0))}).u.value();
    pid.track(ratio(T(0.5)));
  }
  const auto counted = guard.allocations();
  CHECK(counted == 0);
  CHECK(std::isfinite(sink));
}

TEMPLATE_TEST_CASE("the PID output is finite and within its limits for hostile input", "[pid][robustness]", float,
                   double) {
  using T = TestType;
  auto pid = design_pid<T>({1.2, 0.4, 0.05}, {.sample_time = seconds(0.01), .output_min = -0.5, .output_max = 0.5}).value();
  const auto hostile = test::hostile_values<T>();
  for (T r : hostile)
    for (T y : hostile) {
      const auto out = pid.step({ratio(r), ratio(y)});
      REQUIRE(std::isfinite(out.u.value()));
      REQUIRE(out.u.value() >= T(-0.5));
      REQUIRE(out.u.value() <= T(0.5));
      pid.track(ratio(y));
    }
  // and it still controls afterwards
  pid.reset();
  for (int k = 0; k < 50; ++k) (void)pid.step({ratio(T(0.1)), ratio(T(0))});
  CHECK(pid.step({ratio(T(0.1)), ratio(T(0))}).u.value() > T(0));
}

TEST_CASE("design_pid names what is wrong", "[pid][design]") {
  const PidOptions ok{.sample_time = seconds(0.01)};
  CHECK(design_pid<float>({1, 0, 0}, ok).error().code == Errc::invalid_argument);
  CHECK(design_pid<float>({1, -1, 0}, ok).error().code == Errc::invalid_argument);
  CHECK(design_pid<float>({1, 1, -0.1}, ok).error().code == Errc::invalid_argument);
  CHECK(design_pid<float>({NAN, 1, 0}, ok).error().code == Errc::not_finite);
  CHECK(design_pid<float>({1, NAN, 0}, ok).error().code == Errc::not_finite);
  CHECK(design_pid<float>({1, 1, 0}, {.sample_time = seconds(0.0)}).error().code == Errc::invalid_argument);
  CHECK(design_pid<float>({1, 1, 0}, {.sample_time = seconds(0.01), .mu = -1}).error().code == Errc::invalid_argument);
  CHECK(design_pid<float>({1, 1, 0}, {.sample_time = seconds(0.01), .output_min = 1, .output_max = 1}).error().code ==
        Errc::invalid_argument);
  CHECK(design_pid<float>({1, 1, 0}, {.sample_time = seconds(0.01), .back_calculation_gain = 0}).error().code ==
        Errc::invalid_argument);
  CHECK(design_pid<float>({1, INFINITY, 0}, ok).has_value());  // no integral action is allowed
}

TEST_CASE("a held sample keeps the integrator; P acts", "[pid][hold]") {
  // Kp = 2, Ti = 0.5 s, Ts = 10 ms: each unit of error adds 0.04 to I
  auto pid = design_pid<double>({2.0, 0.5, 0.0}, {.sample_time = ms(10.0), .mu = 0.1, .output_min = -100.0, .output_max = 100.0}).value();
  for (int k = 0; k < 5; ++k) (void)pid.step({ratio(1.0), ratio(0.0)});
  CHECK(pid.integrator() == Approx(0.2));
  for (int k = 0; k < 5; ++k) {
    const auto y = pid.step_held({ratio(3.0), ratio(0.0)});
    CHECK(y.u.value() == Approx(2.0 * 3.0 + 0.2));
  }
  CHECK(pid.integrator() == Approx(0.2));
  CHECK(pid.step({ratio(3.0), ratio(0.0)}).u.value() == Approx(6.0 + 0.2 + 0.12));
}

TEST_CASE("shift() moves the integrator within its range and ignores a non-finite shift", "[pid]") {
  // Kp = 2, Ti = 0.5 s, Ts = 10 ms: each unit of error adds 0.04 to I; I is kept in [-10, 10]
  auto pid = design_pid<double>({2.0, 0.5, 0.0}, {.sample_time = ms(10.0), .mu = 0.1, .output_min = -10.0, .output_max = 10.0}).value();
  (void)pid.step({ratio(1.0), ratio(0.0)});
  CHECK(pid.integrator() == Approx(0.04));
  pid.shift(ratio(3.0));
  CHECK(pid.integrator() == Approx(3.04));
  // the next output carries the shift: P + I + ki e
  CHECK(pid.step({ratio(1.0), ratio(0.0)}).u.value() == Approx(2.0 + 3.04 + 0.04));
  pid.shift(ratio(NAN));
  CHECK(pid.integrator() == Approx(3.08));
  pid.shift(ratio(100.0));
  CHECK(pid.integrator() == Approx(10.0));
  pid.shift(ratio(-INFINITY));
  CHECK(pid.integrator() == Approx(10.0));
}

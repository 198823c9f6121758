#include "spool/detect/cusum.hpp"

#include "support/allocation_guard.hpp"
#include "support/sequences.hpp"

#include <catch2/catch.hpp>

#include <random>
#include <vector>

using namespace spool;

namespace {
// A position-derivative trace: moving at `speed` with bounded noise until `stop`, then at rest
// with noise. Noise bounds below keep |d| > 0.2 while moving and < 0.05 at rest.
std::vector<double> derivative_trace(std::size_t n, std::size_t stop, double speed, double noise, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-noise, noise);
  std::vector<double> d(n);
  for (std::size_t k = 0; k < n; ++k) d[k] = (k < stop ? speed : 0.0) + u(gen);
  return d;
}
}  // namespace

TEMPLATE_TEST_CASE("(4.57) with a direct residual accumulates, floors at zero and alarms at the threshold", "[cusum]",
                   float, double) {
  using T = TestType;
  auto c = design_cusum<T>({.threshold = 3.0, .drift = 0.5}).value();
  CHECK(c.coefficients().threshold == Approx(3.0));
  CHECK(c.coefficients().drift == Approx(0.5));
  CHECK(c.coefficients().residual == CusumResidual::direct);
  // T = max(0, T + r - 0.5): r = 1, 1, -2, 1, 1, 1, 1 gives 0.5, 1, 0, 0.5, 1, 1.5, 2 ... then 3 alarms
  const T r[] = {1, 1, -2, 1, 1, 1, 1, 1, 1};
  const T expected[] = {0.5, 1.0, 0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0};
  for (int k = 0; k < 9; ++k) {
    const auto out = c.step({r[k]});
    CHECK(out.statistic == Approx(expected[k]));
    CHECK(out.alarm == (k == 8));
  }
}

TEMPLATE_TEST_CASE("the end-stop test alarms exactly threshold samples after a clean stop", "[cusum]", float, double) {
  using T = TestType;
  const std::size_t stop = 700, h = 40;
  const auto d = derivative_trace(1500, stop, 0.5, 0.04, 1);  // moving: |d| >= 0.46; at rest: |d| <= 0.04
  auto c = design_cusum<T>({.threshold = double(h), .residual = CusumResidual::below_threshold, .signal_threshold = 0.1}).value();
  std::size_t alarm_at = 0;
  for (std::size_t k = 0; k < d.size() && alarm_at == 0; ++k)
    if (c.step({static_cast<T>(d[k])}).alarm) alarm_at = k;
  // at rest from sample `stop` on: the statistic reaches h at sample stop + h - 1
  CHECK(alarm_at == stop + h - 1);
}

TEST_CASE("on noisy traces the end-stop test alarms within the expected samples and never before the stop", "[cusum]") {
  // Noise reaches across the signal threshold now and then (at rest |d| < 0.12 of a 0.1 threshold):
  // each crossing costs two samples (r = -1 instead of +1); 200 traces with known stop times.
  const std::size_t h = 30;
  // the statistic grows by 0.9 on a rest sample and falls by 1.1 on a crossing (probability 1/6):
  // 0.567 a sample on average, so the alarm comes about h / 0.567 = 53 samples after the stop
  const double expected_rate = 5.0 / 6.0 * 0.9 - 1.0 / 6.0 * 1.1;
  double total_delay = 0;
  for (unsigned seed = 1; seed <= 200; ++seed) {
    const std::size_t stop = 300 + 7 * seed;
    const auto d = derivative_trace(stop + 400, stop, 0.4, 0.12, seed);
    auto c = design_cusum<double>({.threshold = double(h), .drift = 0.1, .residual = CusumResidual::below_threshold,
                                   .signal_threshold = 0.1})
                 .value();
    std::size_t alarm_at = 0;
    for (std::size_t k = 0; k < d.size() && alarm_at == 0; ++k)
      if (c.step({d[k]}).alarm) alarm_at = k;
    INFO("seed " << seed << " stop " << stop << " alarm " << alarm_at);
    REQUIRE(alarm_at >= stop + h - 1);  // no alarm before the stop: it needs h net rest samples
    // within twice the expected delay (below)
    CHECK(alarm_at + 1 - stop <= static_cast<std::size_t>(2 * h / expected_rate));
    total_delay += static_cast<double>(alarm_at + 1 - stop);
  }
  CHECK(total_delay / 200.0 == Approx(h / expected_rate).epsilon(0.1));
}

TEMPLATE_TEST_CASE("the CUSUM block is bounded, holds on NaN and allocates nothing", "[cusum][allocation]", float, double) {
  using T = TestType;
  auto direct = design_cusum<T>({.threshold = 10.0, .latch = false}).value();
  auto test = design_cusum<T>({.threshold = 10.0, .residual = CusumResidual::below_threshold, .signal_threshold = 0.5}).value();
  bool ok = true;
  std::size_t counted = 0;
  const auto hostile = test::hostile_values<T>();
  {
    spool::test::AllocationGuard guard;
    for (int rep = 0; rep < 100; ++rep)
      for (T x : hostile) {
        const auto a = direct.step({x});
        const auto b = test.step({x});
        ok = ok && std::isfinite(a.statistic) && a.statistic >= T(0) && a.statistic <= T(10) &&
             std::isfinite(b.statistic) && b.statistic >= T(0) && b.statistic <= T(10);
      }
    counted = guard.allocations();
  }
  CHECK(ok);
  CHECK(counted == 0);
  // without latching the alarm clears when the statistic falls
  direct.reset();
  for (int k = 0; k < 10; ++k) (void)direct.step({T(1)});
  CHECK(direct.step({T(1)}).alarm);
  CHECK_FALSE(direct.step({T(-1)}).alarm);
  // a NaN residual is ignored in direct mode
  CHECK(direct.step({std::numeric_limits<T>::quiet_NaN()}).statistic == T(9));
}

TEST_CASE("design_cusum names what is wrong", "[cusum][design]") {
  CHECK(design_cusum<float>({.threshold = 0.0}).error().code == Errc::invalid_argument);
  CHECK(design_cusum<float>({.threshold = NAN}).error().code == Errc::not_finite);
  CHECK(design_cusum<float>({.threshold = 5.0, .drift = -1.0}).error().code == Errc::invalid_argument);
  CHECK(design_cusum<float>({.threshold = 5.0, .residual = CusumResidual::below_threshold}).error().code ==
        Errc::invalid_argument);
  CHECK(design_cusum<float>({.threshold = 5.0, .drift = 1.0, .residual = CusumResidual::below_threshold,
                             .signal_threshold = 0.1})
            .error()
            .code == Errc::invalid_argument);
}

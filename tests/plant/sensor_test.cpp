// The plant's sensor model against closed forms: the first-order lag's step and ramp
// responses, sample-and-hold at the sampling period, the noise's moments, quantisation,
// limits and hostile input, and no allocation per update.
#include "spool/plant/sensor.hpp"

#include "support/allocation_guard.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

using spool::plant::Sensor;
using spool::plant::SensorParameters;

TEST_CASE("the sensing element's lag is exact for a step and for a ramp", "[plant][sensor]") {
  SensorParameters p;
  p.time_constant = 0.01;
  p.sample_time = 0.0;  // a reading at every update
  Sensor s(p);
  s.reset(0.0);
  // step to 1 at t = 0 (held from the first update on): y(t) = 1 - exp(-t / tau) ... the update
  // takes the signal as linear between its two values, so a step is a ramp over the first interval;
  // from then on the value is constant and the response is exp-decaying towards 1
  const double dt = 1e-3, tau = 0.01;
  s.update(1.0, dt);
  // after the first interval (ramp 0 -> 1 over dt): y = 1 - tau / dt (1 - exp(-dt / tau))
  const double y1 = 1.0 - tau / dt * (1.0 - std::exp(-dt / tau));
  CHECK(s.reading() == Approx(y1).epsilon(1e-12));
  for (int k = 2; k <= 50; ++k) {
    s.update(1.0, dt);
    CHECK(s.reading() == Approx(1.0 - (1.0 - y1) * std::exp(-(k - 1) * dt / tau)).epsilon(1e-12));
  }
  // a ramp x = r t from rest: y(t) = r (t - tau (1 - exp(-t / tau)))
  Sensor ramp(p);
  ramp.reset(0.0);
  const double r = 3.0;
  for (int k = 1; k <= 40; ++k) {
    ramp.update(r * k * 2.5e-3, 2.5e-3);  // a step length other than the first sensor's
    const double t = k * 2.5e-3;
    CHECK(ramp.reading() == Approx(r * (t - tau * (1.0 - std::exp(-t / tau)))).epsilon(1e-12));
  }
}

TEST_CASE("the reading is taken every sample time and held in between", "[plant][sensor]") {
  SensorParameters p;
  p.sample_time = 0.01;
  Sensor s(p);
  s.reset(0.0);
  std::vector<double> readings;
  for (int k = 1; k <= 100; ++k) {
    s.update(static_cast<double>(k), 1e-3);  // the signal is k at the end of step k
    readings.push_back(s.reading());
  }
  // samples at steps 10, 20, ...: the value then, held for ten steps
  for (int k = 1; k <= 100; ++k) CHECK(readings[static_cast<std::size_t>(k - 1)] == Approx(10.0 * (k / 10)));
  // a plant step longer than the period samples at every step
  Sensor fast(p);
  fast.reset(0.0);
  fast.update(5.0, 0.02);
  CHECK(fast.reading() == 5.0);
  fast.update(7.0, 0.02);
  CHECK(fast.reading() == 7.0);
}

TEST_CASE("the noise has the requested moments and each seed its own sequence", "[plant][sensor]") {
  SensorParameters p;
  p.sample_time = 0.0;
  p.noise = 0.5;
  Sensor a(p, 7), b(p, 7), c(p, 8);
  a.reset(2.0);
  b.reset(2.0);
  c.reset(2.0);
  const int n = 40000;
  double sum = 0.0, sum2 = 0.0, sum4 = 0.0;
  bool same = true, different = false;
  for (int k = 0; k < n; ++k) {
    a.update(2.0, 1e-3);
    b.update(2.0, 1e-3);
    c.update(2.0, 1e-3);
    const double e = a.reading() - 2.0;
    sum += e;
    sum2 += e * e;
    sum4 += e * e * e * e;
    same = same && a.reading() == b.reading();
    different = different || a.reading() != c.reading();
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  // N(0, 0.25): the mean within 4 standard errors (0.5 / sqrt(n) = 0.0025), the variance within
  // 4 of its (sqrt(2 / n) 0.25 = 0.0018), the kurtosis E[e^4] / var^2 = 3 within 0.1
  CHECK(std::abs(mean) < 0.01);
  CHECK(var == Approx(0.25).margin(0.0071));
  CHECK(sum4 / n / (var * var) == Approx(3.0).margin(0.1));
  CHECK(same);
  CHECK(different);
}

TEST_CASE("gain, offset, quantisation and the range shape the reading; bad input is held", "[plant][sensor]") {
  SensorParameters p;
  p.sample_time = 0.0;
  p.gain = 0.72;
  p.offset = 0.12;
  p.resolution = 1.0 / 4095.0;
  p.reading_min = 0.0;
  p.reading_max = 1.0;
  Sensor s(p);
  s.reset(0.5);
  CHECK(s.reading() == Approx(std::round((0.12 + 0.36) * 4095.0) / 4095.0).epsilon(1e-15));
  s.update(2.0, 1e-3);
  CHECK(s.reading() == 1.0);  // 1.56 limited to the range
  s.update(-1.0, 1e-3);
  CHECK(s.reading() == 0.0);
  s.update(0.25, 1e-3);
  const double held = s.reading();
  s.update(std::numeric_limits<double>::quiet_NaN(), 1e-3);
  CHECK(s.reading() == held);
  s.update(std::numeric_limits<double>::infinity(), 1e-3);
  CHECK(s.reading() == held);
  s.update(0.3, std::numeric_limits<double>::quiet_NaN());  // no time passes
  CHECK(s.reading() == held);
}

TEST_CASE("a sensor update does not allocate", "[plant][sensor][allocation]") {
  SensorParameters p;
  p.time_constant = 0.005;
  p.noise = 0.1;
  Sensor s(p, 3);
  s.reset(1.0);
  std::size_t allocations = 0;
  {
    spool::test::AllocationGuard guard;
    for (int k = 0; k < 1000; ++k) s.update(std::sin(k * 0.01), 1e-3);
    allocations = guard.allocations();
  }
  CHECK(allocations == 0);
  CHECK(std::isfinite(s.reading()));
}

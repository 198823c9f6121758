#include "spool/ident/fit_metric.hpp"
#include "spool/ident/process_models.hpp"
#include "spool/ident/superposition.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

using namespace spool;

namespace {

// A pseudo-random binary input: holds each level for a random 10..60 samples.
std::vector<double> prbs(std::size_t n, double lo, double hi, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_int_distribution<int> hold(10, 60);
  std::vector<double> u(n);
  double level = lo;
  for (std::size_t k = 0; k < n;) {
    const auto h = static_cast<std::size_t>(hold(gen));
    for (std::size_t j = 0; j < h && k < n; ++j) u[k++] = level;
    level = level == lo ? hi : lo;
  }
  return u;
}

// Exact ZOH simulation of K e^(-sL)/(Ts+1) with an integer delay, plus white noise.
std::vector<double> first_order(const std::vector<double>& u, double K, double T, int d, double ts, double offset,
                                double noise, unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> v(0.0, noise);
  const double a = std::exp(-ts / T);
  double x = 0;
  std::vector<double> y(u.size());
  for (std::size_t k = 0; k < u.size(); ++k) {
    y[k] = x + offset + v(gen);
    x = a * x + K * (1 - a) * u[k >= static_cast<std::size_t>(d) ? k - static_cast<std::size_t>(d) : 0];
  }
  return y;
}

}  // namespace

TEST_CASE("the fit metric (3.39) equals the numpy reference", "[ident][fit]") {
  // /usr/bin/python3 -c "import numpy as np; y=np.array([1,2,3,4,5.]); yh=np.array([1.1,1.9,3.2,3.8,5.1]);
  //   print(repr(100*(1-np.linalg.norm(y-yh)/np.linalg.norm(y-y.mean()))))"   -> 89.51191151829848
  auto f = fit_percent({1, 2, 3, 4, 5}, {1.1, 1.9, 3.2, 3.8, 5.1});
  REQUIRE(f);
  CHECK(*f == Approx(89.51191151829848).epsilon(1e-14));
  CHECK(*fit_percent({1, 2, 3}, {1, 2, 3}) == 100.0);
  CHECK(*fit_percent({1, 2, 3}, {2, 2, 2}) == Approx(0.0).margin(1e-14));
  CHECK(fit_percent({1, 1, 1}, {1, 2, 3}).error().code == Errc::invalid_argument);
  CHECK(fit_percent({1, 2}, {1}).error().code == Errc::size_mismatch);
}

TEST_CASE("a first-order-plus-delay model is recovered from noisy data: K and T within 2 %, L within a sample",
          "[ident][fopdt]") {
  // wastegate position to turbo speed, normalised: K = 2, T = 0.35 s, L = 0.05 s at Ts = 10 ms; noise 2 % of K
  const double ts = 0.01;
  const auto u = prbs(3000, 0.2, 0.6, 3);
  const auto y = first_order(u, 2.0, 0.35, 5, ts, 0.3, 0.04, 4);
  auto id = identify_first_order(u, y, units::seconds(ts), 20);
  REQUIRE(id);
  CHECK(id->model.K == Approx(2.0).epsilon(0.02));
  CHECK(id->model.T == Approx(0.35).epsilon(0.02));
  CHECK(std::abs(id->delay_samples - 5) <= 1);
  CHECK(id->offset == Approx(0.3).margin(0.02));
  // output-error minimisation: the identified model fits the data at least as well as the true one
  const auto truth = first_order(u, 2.0, 0.35, 5, ts, 0.3, 0.0, 4);
  CHECK(id->fit_percent >= *fit_percent(y, truth) - 0.1);
}

TEST_CASE("a step response gives the same model", "[ident][fopdt]") {
  // turbo speed to boost pressure: K = 1.5, T = 0.08 s, L = 0.02 s at Ts = 5 ms, a step of 0.4 at sample 100
  const double ts = 0.005;
  std::vector<double> u(1000, 0.0);
  for (std::size_t k = 100; k < u.size(); ++k) u[k] = 0.4;
  const auto y = first_order(u, 1.5, 0.08, 4, ts, 1.0, 0.005, 9);
  auto id = identify_step_response(y, units::seconds(ts), 100, 0.4, 15);
  REQUIRE(id);
  CHECK(id->model.K == Approx(1.5).epsilon(0.02));
  CHECK(id->model.T == Approx(0.08).epsilon(0.02));
  CHECK(std::abs(id->delay_samples - 4) <= 1);
}

TEST_CASE("the two-time-constant model (5.3) is recovered", "[ident][two_time_constants]") {
  // (1 + 0.35 s)(1 + 0.08 s): simulated exactly by ZOH, Ts = 10 ms, noise 1 %
  const double ts = 0.01;
  const auto u = prbs(4000, 0.0, 1.0, 5);
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << -1 / 0.35, 0, 1 / 0.08, -1 / 0.08;
  B << 0.8 / 0.35, 0;
  const auto fg = zoh(A, B, units::seconds(ts)).value();
  std::mt19937 gen(6);
  std::normal_distribution<double> v(0.0, 0.008);
  Eigen::Vector2d x(0, 0);
  std::vector<double> y(u.size());
  for (std::size_t k = 0; k < u.size(); ++k) {
    y[k] = x(1) + 0.1 + v(gen);
    x = fg.F * x + fg.G * u[k];
  }
  auto id = identify_two_time_constants(u, y, units::seconds(ts));
  REQUIRE(id);
  CHECK(id->model.K == Approx(0.8).epsilon(0.02));
  CHECK(id->model.T1 == Approx(0.35).epsilon(0.02));
  CHECK(id->model.T2 == Approx(0.08).epsilon(0.05));
}

TEST_CASE("the two-time-constant model of one step from rest keeps the sign of its gain", "[ident][two_time_constants]") {
  // a wastegate opening by 0.07 at t = 0.1 s lowers the boost, K = -2.9e5 Pa per unit of travel,
  // through three lags (1 + 0.5 s)(1 + 0.1 s)(1 + 0.03 s) that (5.3) only approximates; Ts = 10 ms,
  // from rest at 170 kPa. The gain is the product of the lags' static gains whatever their fit.
  const double ts = 0.01;
  std::vector<double> u(500, 0.0);
  for (std::size_t k = 10; k < u.size(); ++k) u[k] = 0.07;
  Eigen::MatrixXd A(3, 3), B(3, 1);
  A << -1 / 0.5, 0, 0, 1 / 0.1, -1 / 0.1, 0, 0, 1 / 0.03, -1 / 0.03;
  B << -2.9e5 / 0.5, 0, 0;
  const auto fg = zoh(A, B, units::seconds(ts)).value();
  Eigen::Vector3d x(0, 0, 0);
  std::vector<double> y(u.size());
  for (std::size_t k = 0; k < u.size(); ++k) {
    y[k] = x(2) + 170e3;
    x = fg.F * x + fg.G * u[k];
  }
  auto id = identify_two_time_constants(u, y, units::seconds(ts));
  REQUIRE(id);
  CHECK(id->model.K == Approx(-2.9e5).epsilon(0.02));
  CHECK(id->model.T1 + id->model.T2 == Approx(0.63).epsilon(0.1));
}

TEST_CASE("the integrating motor (3.38) is identified from square pulses and cross-validated", "[ident][motor]") {
  // K = 16 travel/s, T = 20 ms, L = 2 ms at 1 kHz; position noise 0.1 % of travel
  const double ts = 1e-3, K = 16.0, T = 0.02;
  const int d = 2;
  auto pulses = [](std::size_t n, std::initializer_list<std::pair<std::size_t, double>> p) {
    std::vector<double> u(n, 0.0);
    std::size_t k = 50;
    for (auto [len, amp] : p) {
      for (std::size_t j = 0; j < len && k < n; ++j) u[k++] = amp;
      k += 80;  // rest between pulses: the motor coasts to a stop
    }
    return u;
  };
  auto motor = [&](const std::vector<double>& u, unsigned seed) {
    std::mt19937 gen(seed);
    std::normal_distribution<double> v(0.0, 0.001);
    const double e = std::exp(-ts / T);
    double speed = 0, pos = 0.3;
    std::vector<double> y(u.size());
    for (std::size_t k = 0; k < u.size(); ++k) {
      y[k] = pos + v(gen);
      const double uk = u[k >= static_cast<std::size_t>(d) ? k - d : 0];
      const double next_pos = pos + T * (1 - e) * speed + K * (ts - T * (1 - e)) * uk;
      speed = e * speed + K * (1 - e) * uk;
      pos = next_pos;
    }
    return y;
  };
  const auto u_est = pulses(1200, {{30, 0.2}, {30, -0.2}, {20, 0.3}, {20, -0.3}, {40, 0.1}, {40, -0.1}});
  const auto u_val = pulses(1200, {{25, -0.15}, {45, 0.1}, {15, 0.35}, {35, -0.2}, {30, 0.05}});
  auto id = identify_integrating_motor(u_est, motor(u_est, 1), units::seconds(ts), 6);
  REQUIRE(id);
  CHECK(id->model.K == Approx(K).epsilon(0.02));
  CHECK(id->model.T == Approx(T).epsilon(0.02));
  CHECK(std::abs(id->delay_samples - d) <= 1);
  auto fit = validate_integrating_motor(id->model, u_val, motor(u_val, 2), units::seconds(ts));
  REQUIRE(fit);
  CHECK(*fit > 90.0);  // the thesis' motor model fitted its validation data by 91.71 %
}

TEST_CASE("the superposition test tells linear from nonlinear step responses (Fig. 4.10)", "[ident][superposition]") {
  const double ts = 0.01;
  std::vector<StepExperiment> linear, nonlinear;
  for (double step : {0.1, 0.2, 0.4}) {
    std::vector<double> u(400, 0.0);
    for (std::size_t k = 50; k < u.size(); ++k) u[k] = step;
    linear.push_back({first_order(u, 2.0, 0.35, 3, ts, 0.5, 0.0, 1), step});
    // a static nonlinearity before the same dynamics, like the wastegate-to-speed map: 1 - exp(-4 u)
    std::vector<double> v(u.size());
    for (std::size_t k = 0; k < u.size(); ++k) v[k] = 1 - std::exp(-4 * u[k]);
    nonlinear.push_back({first_order(v, 2.0, 0.35, 3, ts, 0.5, 0.0, 1), step});
  }
  auto a = superposition_test(linear, 50);
  REQUIRE(a);
  CHECK(a->linear);
  CHECK(a->max_deviation < 1e-12);
  CHECK(a->static_gain[0] == Approx(2.0).epsilon(1e-3));
  auto b = superposition_test(nonlinear, 50);
  REQUIRE(b);
  CHECK_FALSE(b->linear);
  CHECK(b->static_gain[0] > b->static_gain[2]);  // the gain falls with the step, as in Fig. 4.10
}

TEST_CASE("identification names what is wrong", "[ident][design]") {
  const std::vector<double> u(100, 1.0), y(100, 0.0);
  CHECK(identify_first_order(u, y, units::seconds(0.01)).error().code == Errc::invalid_argument);  // no excitation
  CHECK(identify_first_order(u, std::vector<double>(99, 0.0), units::seconds(0.01)).error().code == Errc::size_mismatch);
  auto un = prbs(100, 0, 1, 1);
  un[5] = NAN;
  CHECK(identify_first_order(un, y, units::seconds(0.01)).error().code == Errc::not_finite);
  CHECK(identify_first_order(prbs(100, 0, 1, 1), y, units::seconds(0.0)).error().code == Errc::invalid_argument);
  CHECK(identify_first_order(prbs(30, 0, 1, 1), std::vector<double>(30, 0.0), units::seconds(0.01), 20).error().code ==
        Errc::invalid_argument);  // too few samples for the delay cap
  CHECK(identify_step_response(y, units::seconds(0.01), 200, 1.0).error().code == Errc::invalid_argument);
  CHECK(superposition_test({{y, 1.0}}, 10).error().code == Errc::invalid_argument);
  CHECK(superposition_test({{y, 1.0}, {y, 0.0}}, 10).error().code == Errc::invalid_argument);
}

// ROS2 against analytic solutions: its order on a nonlinear problem (with a fresh and with a
// frozen Jacobian, since it is a W-method), and its damping of a stiff mode at steps far
// beyond the explicit stability limit.
#include "spool/sim/rosenbrock.hpp"

#include "support/allocation_guard.hpp"

#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>

using spool::sim::Ros2;

namespace {
// x' = -x^2, x(0) = 1: x(t) = 1 / (1 + t)
double riccati_error(double h, int jacobian_interval) {
  Ros2<1> ros(Eigen::Matrix<double, 1, 1>::Ones(), jacobian_interval);
  Eigen::Matrix<double, 1, 1> x;
  x << 1.0;
  const auto f = [](const Eigen::Matrix<double, 1, 1>& s) -> Eigen::Matrix<double, 1, 1> { return -s.cwiseProduct(s); };
  const int n = static_cast<int>(std::lround(1.0 / h));
  for (int k = 0; k < n; ++k) ros.step(x, h, f);
  return std::abs(x[0] - 0.5);
}
}  // namespace

TEST_CASE("ROS2 is of order 2, with the Jacobian fresh at every step or frozen at the first", "[sim][rosenbrock]") {
  for (int interval : {1, 1000000}) {
    const double e1 = riccati_error(0.02, interval), e2 = riccati_error(0.01, interval), e3 = riccati_error(0.005, interval);
    std::printf("ROS2 on x' = -x^2, Jacobian every %d steps: errors %.3e %.3e %.3e, ratios %.2f %.2f\n", interval, e1, e2, e3,
                e1 / e2, e2 / e3);
    CHECK(e1 / e2 == Approx(4.0).margin(0.4));
    CHECK(e2 / e3 == Approx(4.0).margin(0.4));
  }
}

TEST_CASE("ROS2 damps a stiff mode at 10 times its explicit stability limit and follows the slow one", "[sim][rosenbrock]") {
  // A = V diag(-1, -1e4) V^-1, V = [1 1; 0 1]: x(t) = V diag(e^-t, e^-1e4t) V^-1 x0
  Eigen::Matrix2d V, D, A;
  V << 1, 1, 0, 1;
  D << -1, 0, 0, -1e4;
  A = V * D * V.inverse();
  const Eigen::Vector2d x0(2.0, 1.0);  // V^-1 x0 = (1, 1): both modes
  Ros2<2> ros(Eigen::Vector2d::Ones(), 5);
  Eigen::Vector2d x = x0;
  const auto f = [&A](const Eigen::Vector2d& s) -> Eigen::Vector2d { return A * s; };
  const double h = 1e-3;  // h |lambda| = 10; explicit RK4 is stable only to 2.8
  double worst = 0;
  for (int k = 1; k <= 1000; ++k) {
    ros.step(x, h, f);
    const double t = k * h;
    Eigen::Matrix2d E = Eigen::Matrix2d::Zero();
    E(0, 0) = std::exp(-t);
    E(1, 1) = std::exp(-1e4 * t);
    const Eigen::Vector2d exact = V * E * V.inverse() * x0;
    if (k >= 10) worst = std::max(worst, (x - exact).cwiseAbs().maxCoeff());  // after the fast mode's 10 steps
  }
  std::printf("ROS2, h |lambda_fast| = 10: largest error after 10 steps %.2e\n", worst);
  CHECK(worst < 1e-6);
  CHECK(std::abs(x[0] - std::exp(-1.0)) < 1e-6);
}

TEST_CASE("a ROS2 step allocates nothing", "[sim][rosenbrock][allocation]") {
  Ros2<8> ros(Eigen::Matrix<double, 8, 1>::Ones(), 3);
  Eigen::Matrix<double, 8, 1> x = Eigen::Matrix<double, 8, 1>::Ones();
  Eigen::Matrix<double, 8, 8> A = -Eigen::Matrix<double, 8, 8>::Identity();
  A(0, 7) = 0.5;
  const auto f = [&A](const Eigen::Matrix<double, 8, 1>& s) -> Eigen::Matrix<double, 8, 1> { return A * s; };
  ros.step(x, 1e-3, f);
  std::size_t counted = 0;
  {
    spool::test::AllocationGuard guard;
    for (int k = 0; k < 10; ++k) ros.step(x, 1e-3, f);
    counted = guard.allocations();
  }
  CHECK(counted == 0);
}

TEST_CASE("ROS2's step_from with f at the start given is one step of the scheme written out", "[sim][rosenbrock]") {
  // x' = A x + b t_input: the forward-difference Jacobian of a linear field is A to rounding, so
  // one step is the header's formulas with W = I - g h A, k1 = W^-1 (f0 + g h f_t),
  // k2 = W^-1 (f(x + h k1) - 2 k1 - g h f_t), x+ = x + 3/2 h k1 + 1/2 h k2
  using V2 = Eigen::Vector2d;
  Eigen::Matrix2d A;
  A << -2.0, 1.0, 0.5, -3e3;
  const V2 b(1.0, -2.0);
  const double h = 1e-3, u0 = 0.25, u1 = 0.5, g = Ros2<2>::gamma;
  const auto f_start = [&](const V2& s) -> V2 { return A * s + b * u0; };
  const auto f_end = [&](const V2& s) -> V2 { return A * s + b * u1; };
  const V2 f_t = b * ((u1 - u0) / h), x0(1.0, -0.5);
  const Eigen::Matrix2d W_inv = (Eigen::Matrix2d::Identity() - g * h * A).inverse();
  const V2 k1 = W_inv * (f_start(x0) + g * h * f_t);
  const V2 k2 = W_inv * (f_end(x0 + h * k1) - 2.0 * k1 - g * h * f_t);
  const V2 expected = x0 + 1.5 * h * k1 + 0.5 * h * k2;
  Ros2<2> ros(V2::Ones());
  V2 x = x0;
  ros.step_from(x, h, f_start(x0), f_start, f_end, f_t);
  CHECK(x[0] == Approx(expected[0]).epsilon(1e-12));
  CHECK(x[1] == Approx(expected[1]).epsilon(1e-12));
  CHECK((x - x0).norm() > 1e-4);  // the step moved the state: the check is not of x0 against itself
}

TEST_CASE("ROS2's step_from with f at the start given is the step to the bit, with one evaluation fewer",
          "[sim][rosenbrock]") {
  // a nonlinear system whose input moves over the step (f_start and f_end differ, f_t is not 0),
  // with Jacobian refreshes every third step
  using V3 = Eigen::Matrix<double, 3, 1>;
  int calls = 0;
  const auto field = [&calls](const V3& s, double u) -> V3 {
    ++calls;
    return V3(-s[0] * s[1] + u, s[0] - 2e3 * s[1], std::sin(s[2]) - s[0] * s[0]);
  };
  Ros2<3> a(V3::Ones(), 3), b(V3::Ones(), 3);
  V3 xa(1.0, 0.5, -0.25), xb = xa;
  int calls_a = 0, calls_b = 0;
  for (int k = 0; k < 10; ++k) {
    const double u0 = 0.1 * k, u1 = 0.1 * (k + 1);
    const auto f_start = [&](const V3& s) { return field(s, u0); };
    const auto f_end = [&](const V3& s) { return field(s, u1); };
    const V3 f_t(0.1 / 1e-3, 0.0, 0.0);
    calls = 0;
    a.step(xa, 1e-3, f_start, f_end, f_t);
    calls_a += calls;
    const V3 f0 = f_start(xb);
    calls = 0;
    b.step_from(xb, 1e-3, f0, f_start, f_end, f_t);
    calls_b += calls;
    for (int i = 0; i < 3; ++i) CHECK(std::bit_cast<std::uint64_t>(xa[i]) == std::bit_cast<std::uint64_t>(xb[i]));
  }
  // step: f at the start and at the end per step, 3 more per refresh (4 refreshes in 10 steps)
  CHECK(calls_a == 10 * 2 + 4 * 3);
  CHECK(calls_b == 10 * 1 + 4 * 3);
}

// The two-rate closed-loop runner against the closed form of a sampled integrator loop, its
// trace layout, and its checks of the rates.
#include "spool/sim/closed_loop.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <span>
#include <vector>

namespace {
// x' = u, advanced exactly over each plant step; the measurement is x
struct Integrator {
  double x = 0.0, t = 0.0;
  long steps = 0;
  [[nodiscard]] double measurements() const noexcept { return x; }
  [[nodiscard]] double time() const noexcept { return t; }
  void advance(double u, double dt) noexcept {
    x += u * dt;
    t += dt;
    ++steps;
  }
};
}  // namespace

TEST_CASE("the controller samples every period and its command is held over the plant's steps", "[sim][closed_loop]") {
  Integrator plant;
  const double K = 20.0, r = 1.0, Ts = 0.01;
  long calls = 0;
  auto controller = [&](double y, double) {
    ++calls;
    return K * (r - y);
  };
  spool::sim::ClosedLoopOptions o;
  o.controller_period = spool::units::ms(10.0);
  o.plant_step = spool::units::ms(2.5);
  o.record_every = 2;
  const auto tr = spool::sim::run_closed_loop(plant, controller, spool::units::seconds(0.5), o, {"x", "u"},
                                              [](double, const Integrator& p, const double& u, std::span<double> row) {
                                                row[0] = p.x;
                                                row[1] = u;
                                              })
                      .value();
  CHECK(calls == 50);
  CHECK(plant.steps == 200);
  // x_k = r (1 - (1 - K Ts)^k) at the samples; a row every two plant steps, and one at the start
  REQUIRE(tr.rows() == 101);
  REQUIRE(tr.columns() == 3);
  CHECK(tr.names[0] == "t");
  for (std::size_t i = 0; i < tr.rows(); i += 2) {
    const double k = static_cast<double>(i / 2);
    CHECK(tr.at(i, 0) == Approx(k * Ts).margin(1e-12));
    CHECK(tr.at(i, 1) == Approx(r * (1.0 - std::pow(1.0 - K * Ts, k))).margin(1e-12));
  }
  // halfway through a period the plant has integrated half of the held command
  CHECK(tr.at(1, 1) == Approx(0.5 * K * Ts * r).margin(1e-12));
  CHECK(tr.at(1, 2) == Approx(K * r));
  CHECK(tr.column("x").size() == 101);
  CHECK(tr.column("none").empty());
}

TEST_CASE("the runner rejects rates that do not fit and records nothing when asked", "[sim][closed_loop]") {
  Integrator plant;
  auto controller = [](double, double) { return 1.0; };
  auto probe = [](double, const Integrator&, const double&, std::span<double>) {};
  spool::sim::ClosedLoopOptions o;
  o.controller_period = spool::units::ms(1.0);
  o.plant_step = spool::units::ms(0.3);
  auto bad = spool::sim::run_closed_loop(plant, controller, spool::units::seconds(1.0), o, {}, probe);
  REQUIRE_FALSE(bad);
  CHECK(bad.error().message.find("whole number of plant steps") != std::string::npos);
  o.plant_step = spool::units::ms(0.0);
  CHECK_FALSE(spool::sim::run_closed_loop(plant, controller, spool::units::seconds(1.0), o, {}, probe));
  o.plant_step = spool::units::ms(0.5);
  CHECK_FALSE(spool::sim::run_closed_loop(plant, controller, spool::units::seconds(-1.0), o, {}, probe));
  o.record_every = 0;
  const auto none = spool::sim::run_closed_loop(plant, controller, spool::units::seconds(0.1), o, {"x"}, probe).value();
  CHECK(none.rows() == 0);
  CHECK(plant.x == Approx(0.1));
}

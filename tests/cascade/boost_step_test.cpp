#include "spool/sim/boost_step.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

using namespace spool;

namespace {
// A trace of p_ic(t) for t in [0, end] every ms.
template <class Response>
sim::Trace trace(double end, Response p) {
  sim::Trace tr;
  tr.names = {"t", "boost", "turbo_speed", "wastegate"};
  for (long k = 0; k <= std::lround(end / 1e-3); ++k) {
    const double t = static_cast<double>(k) * 1e-3;
    tr.values.insert(tr.values.end(), {t, p(t), 1e4, 0.0});
  }
  return tr;
}
}  // namespace

TEST_CASE("the step figures of a first-order response are its closed forms", "[sim][boost_step][metrics]") {
  // p = 150 + 50 (1 - e^(-(t - 1) / 0.2)) kPa: t90 = 0.2 ln 10, within 2 % from 0.2 ln 50
  const double tau = 0.2;
  const auto tr = trace(4.0, [&](double t) { return t < 1.0 ? 150e3 : 150e3 + 50e3 * (1 - std::exp(-(t - 1.0) / tau)); });
  const auto m = sim::boost_step_metrics(tr, 1.0, 150e3, 200e3);
  CHECK(m.rise_time_90 == Approx(tau * std::log(10.0)).margin(1e-3));
  CHECK(m.settling_time == Approx(tau * std::log(50.0)).margin(1e-3));
  CHECK(m.overshoot == 0.0);
  // the mean over the last 0.5 s: 50e3 tau / 0.5 (e^(-2.5 / tau) - e^(-3 / tau))
  CHECK(m.steady_state_error == Approx(50e3 * tau / 0.5 * (std::exp(-2.5 / tau) - std::exp(-3.0 / tau))).epsilon(0.01));
  CHECK(m.boost_peak == Approx(200e3 - 50e3 * std::exp(-3.0 / tau)));
  CHECK_FALSE(m.oscillating());
}

TEST_CASE("the overshoot of an underdamped second-order response is exp(-pi zeta / sqrt(1 - zeta^2))", "[sim][boost_step][metrics]") {
  const double zeta = 0.3, wn = 12.0, wd = wn * std::sqrt(1 - zeta * zeta), phi = std::acos(zeta);
  const auto tr = trace(4.0, [&](double t) {
    if (t < 0.5) return 150e3;
    const double s = t - 0.5;
    return 150e3 + 50e3 * (1 - std::exp(-zeta * wn * s) * std::sin(wd * s + phi) / std::sqrt(1 - zeta * zeta));
  });
  const auto m = sim::boost_step_metrics(tr, 0.5, 150e3, 200e3);
  CHECK(m.overshoot == Approx(std::exp(-std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta))).margin(1e-3));
  // the envelope enters the 2 % band at ln(1 / (0.02 sqrt(1 - zeta^2))) / (zeta wn); the last exit
  // is within a half period before that
  const double envelope = std::log(1 / (0.02 * std::sqrt(1 - zeta * zeta))) / (zeta * wn);
  CHECK(m.settling_time <= envelope);
  CHECK(m.settling_time >= envelope - std::numbers::pi / wd);
}

TEST_CASE("a response that keeps oscillating is reported as such and never settles", "[sim][boost_step][metrics]") {
  const auto tr = trace(4.0, [&](double t) { return t < 0.5 ? 150e3 : 200e3 + 3e3 * std::sin(2 * std::numbers::pi * 3 * t); });
  const auto m = sim::boost_step_metrics(tr, 0.5, 150e3, 200e3);
  CHECK(m.oscillating());
  CHECK(m.oscillation == Approx(3e3 / 50e3).epsilon(0.01));
  CHECK(std::isnan(m.settling_time));
}

TEST_CASE("run_boost_step names bad experiments", "[sim][boost_step]") {
  const plant::MeanValueEngine engine;
  sim::BoostStepOptions o;
  o.boost_after = o.boost_before;
  // a zero step is refused before anything runs
  auto r = sim::run_physical_limit(engine, WastegateServo<double>{}, 0.2, o);
  REQUIRE_FALSE(r);
  CHECK_THAT(r.error().message, Catch::Contains("rising step"));
}

namespace {
// The servo of the experiments, designed for the plant's own actuator.
WastegateServo<double> plant_servo(const sim::BoostStepOptions& o) {
  const auto& a = o.plant.actuator;
  return design_wastegate_servo<double>(ActuatorMotor{a.gain, units::seconds(a.time_constant), units::seconds(a.delay)}, {}).value();
}
double boost_at(const sim::Trace& tr, double t) {
  const auto ts = tr.column("t"), p = tr.column("boost");
  for (std::size_t i = 0; i < ts.size(); ++i)
    if (ts[i] >= t - 1e-9) return p[i];
  return NAN;
}
}  // namespace

TEST_CASE("the physical limit starts from the first request, whatever position it is given to start its search", "[sim][boost_step][limit]") {
  const plant::MeanValueEngine engine;
  sim::BoostStepOptions o;
  o.engine_speed_rpm = 3000;
  o.air_per_rev = 0;  // wide open
  o.boost_before = 120e3;
  o.boost_after = 160e3;
  const auto servo = plant_servo(o);
  std::vector<double> t90;
  for (double guess : {0.0, 0.1, 0.35, 0.7, 1.0}) {
    CAPTURE(guess);
    auto r = sim::run_physical_limit(engine, servo, guess, o);
    REQUIRE(r);
    // the last row before the request steps (recorded at the step instant, the position still
    // held): p_ic is the first request, to 0.2 % of the step
    CHECK(boost_at(r->trace, r->step_time) == Approx(120e3).margin(80.0));
    // the trace ends where p_ic first reaches the target, the valve within 2 % of its travel of
    // the seat by then (the servo lands it softly, against the exhaust force)
    const auto p = r->trace.column("boost"), x = r->trace.column("wastegate");
    CHECK(p.back() >= 160e3);
    CHECK(p[p.size() - 2] < 160e3);
    CHECK(std::abs(x.back()) < 0.02);
    t90.push_back(r->metrics.rise_time_90);
  }
  // the same step whatever the guess: 80 Pa at the start is a fraction of a millisecond of the
  // rise (40 kPa in about 0.23 s)
  for (double t : t90) CHECK(t == Approx(t90.front()).margin(2e-3));
}

TEST_CASE("the physical limit names a first request no held position gives, and bad options", "[sim][boost_step][limit]") {
  const plant::MeanValueEngine engine;
  sim::BoostStepOptions o;
  o.engine_speed_rpm = 3000;
  o.air_per_rev = 0;
  const auto servo = plant_servo(o);
  // above what the shut wastegate gives at 3000 rpm, and below what the open one gives
  o.boost_before = 400e3;
  o.boost_after = 420e3;
  auto r = sim::run_physical_limit(engine, servo, 0.2, o);
  REQUIRE_FALSE(r);
  CHECK(r.error().code == Errc::not_converged);
  CHECK_THAT(r.error().message, Catch::Contains("no held wastegate position gives 400.0 kPa") && Catch::Contains("(shut: "));
  o.boost_before = 90e3;
  o.boost_after = 160e3;
  r = sim::run_physical_limit(engine, servo, 0.2, o);
  REQUIRE_FALSE(r);
  CHECK_THAT(r.error().message, Catch::Contains("no held wastegate position gives 90.0 kPa") && Catch::Contains("(open: "));
  o.boost_before = 120e3;
  r = sim::run_physical_limit(engine, servo, 1.5, o);
  REQUIRE_FALSE(r);
  CHECK_THAT(r.error().message, Catch::Contains("starting position must be in [0, 1]"));
  o.settle = 0.0;
  r = sim::run_physical_limit(engine, servo, 0.2, o);
  REQUIRE_FALSE(r);
  CHECK_THAT(r.error().message, Catch::Contains("settling time"));
  // the rig's own error keeps its code
  o.settle = 5.0;
  o.throttle_period = units::ms(0.1);
  r = sim::run_physical_limit(engine, servo, 0.2, o);
  REQUIRE_FALSE(r);
  CHECK(r.error().code == Errc::invalid_argument);
  CHECK_THAT(r.error().message, Catch::Contains("throttle period"));
}

namespace {
// A controller that leaves the wastegate where it is (its motor idle, the valve at the open stop
// where the experiment starts it) and whose servo counts as running from the start: the
// experiment's own parts, its throttle loop among them, run as with a boost controller.
struct IdleWastegate {
  using scalar = double;
  struct Output {
    double duty = 0.5;
    units::Ratio<double> wastegate_request = units::Ratio<double>::from_value(1.0);
    ServoMode servo_mode = ServoMode::running;
  };
  struct Servo {
    [[nodiscard]] ServoMode mode() const noexcept { return ServoMode::running; }
  };
  [[nodiscard]] Output step(const EcuSignals<double>&) const noexcept { return {}; }
  [[nodiscard]] Servo servo() const noexcept { return {}; }
};
}  // namespace

TEST_CASE("the boost step says whether the throttle's loop held the air mass when the request stepped",
          "[sim][boost_step]") {
  const plant::MeanValueEngine engine;
  sim::BoostStepOptions o;
  o.engine_speed_rpm = 3000;
  o.air_per_rev = 0.8e-3;  // below what the engine draws unboosted: the loop's throttle can hold it
  o.boost_before = 110e3;
  o.boost_after = 130e3;
  o.after = 1.5;
  auto held = sim::run_boost_step(engine, IdleWastegate{}, o);
  REQUIRE(held);
  CHECK(held->air_per_rev_at_step == Approx(o.air_per_rev).epsilon(0.02));
  CHECK(sim::air_mass_held(*held, o));
  // 1.6 g/rev at 2000 rpm with the wastegate open is beyond the engine: the throttle opens in vain
  o.engine_speed_rpm = 2000;
  o.air_per_rev = 1.6e-3;
  auto unheld = sim::run_boost_step(engine, IdleWastegate{}, o);
  REQUIRE(unheld);
  CHECK(unheld->air_per_rev_at_step < 0.9 * o.air_per_rev);
  CHECK_FALSE(sim::air_mass_held(*unheld, o));
  CHECK_FALSE(sim::air_mass_held(sim::BoostStepResult{}, o));  // no step recorded: NaN is not held
  o.air_per_rev = 0;  // wide open there is nothing to hold
  CHECK(sim::air_mass_held(*unheld, o));
}

TEST_CASE("the experiment's signals: two air-flow requests, one while the throttle holds the air mass, two wide open",
          "[sim][boost_step][signals]") {
  plant::EngineMeasurements m{};
  m.air_flow = 0.09;
  m.boost_pressure = 150e3;
  m.ambient_pressure = 100e3;
  m.ambient_temperature = 298.0;
  m.turbo_speed = 12000.0;
  m.wastegate_position = 0.4;
  sim::BoostStepOptions o;
  o.engine_speed_rpm = 3000.0;
  constexpr double afr = 14.7;

  // held: both are the held air mass times the revolutions per second, 1.59 g * 50 /s
  o.air_per_rev = 1.59e-3;
  auto s = sim::detail::ecu_signals<double>(m, 200e3, o, afr);
  CHECK(s.air_flow_request.value() == Approx(1.59e-3 * 50.0).epsilon(1e-12));
  CHECK(s.air_flow_achievable.value() == s.air_flow_request.value());
  CHECK(s.air_flow.value() == 0.09);

  // wide open: the meter's flow now, and that flow filled to the requested boost
  o.air_per_rev = 0;
  s = sim::detail::ecu_signals<double>(m, 200e3, o, afr);
  CHECK(s.air_flow_achievable.value() == 0.09);
  CHECK(s.air_flow_request.value() == Approx(0.09 * 200.0 / 150.0).epsilon(1e-12));
  auto f = sim::detail::ecu_signals<float>(m, 200e3, o, afr);
  CHECK(static_cast<double>(f.air_flow_request.value()) == Approx(0.12).epsilon(1e-6));

  // a boost reading below ambient counts as ambient; a non-finite one leaves the flow as it is
  m.boost_pressure = 20e3;
  CHECK(sim::detail::ecu_signals<double>(m, 200e3, o, afr).air_flow_request.value() == Approx(0.09 * 2.0).epsilon(1e-12));
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    m.boost_pressure = bad;
    CHECK(sim::detail::ecu_signals<double>(m, 200e3, o, afr).air_flow_request.value() == 0.09);
  }
}

#include "spool/servo/wastegate_servo.hpp"
#include "spool/plant/electric_actuator.hpp"
#include "spool/plant/vacuum_actuator.hpp"
#include "spool/sim/servo_loop.hpp"
#include "spool/sim/step_response.hpp"
#include "spool/spectral/spectrum.hpp"

#include "support/allocation_guard.hpp"
#include "support/sequences.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

using namespace spool;
using namespace spool::units;

static_assert(assert_block<WastegateServo<float>>());
static_assert(assert_block<WastegateServo<double>>());
static_assert(std::is_trivially_copyable_v<WastegateServo<float>>);

namespace {
constexpr double Ts = 1e-3;
const plant::ElectricActuatorParameters motor_params{};
const ActuatorMotor motor{motor_params.gain, seconds(motor_params.time_constant), seconds(motor_params.delay)};

plant::ExhaustPulsation electric_exhaust(double rpm_ = 3000.0) { return plant::electric_actuator_exhaust(rpm_); }

template <class T = double>
WastegateServo<T> servo(WastegateServoOptions o = {}) {
  auto s = design_wastegate_servo<T>(motor, o);
  REQUIRE(s);
  return *s;
}

/// Search, then hold `r` from t = 0 after the search is done.
struct Rig {
  plant::ElectricActuator act;
  WastegateServo<double> srv;
  explicit Rig(WastegateServoOptions o = {}, plant::ElectricActuatorParameters p = motor_params, std::uint32_t seed = 3)
      : act(p, electric_exhaust(), seed), srv(servo(o)) {
    act.set_position(0.3);
  }
  sim::ServoTrace run(const std::function<double(double)>& r, double duration) { return sim::run_servo(srv, act, r, duration, Ts); }
  /// Runs the search to its end (or 10 s); returns the time it took.
  double search() {
    sim::run_search(srv, act, Ts);
    return act.time();
  }
  /// After the search: holds `from` for 0.5 s, then steps to `to`; the trace of the step
  /// (the actuator counts the stop contacts of the step only).
  sim::ServoTrace step(double from, double to, double duration = 1.0) {
    search();
    run([from](double) { return from; }, 0.5);
    act.clear_impacts();
    return run([to](double) { return to; }, duration);
  }
};
}  // namespace

TEST_CASE("the servo's LQ gains are the closed form of (4.52)-(4.53) for the motor (4.47)", "[actuator][servo][design]") {
  // For A = [-a 0; 1 0], B = [b; 0], Q = diag(q1, q2), R = 1 the CARE gives, element by element,
  // p12 = sqrt(q2) / b, p11 = (-a + sqrt(a^2 + b^2 (q1 + 2 p12))) / b^2, so l2 = sqrt(q2), l1 = b p11.
  WastegateServoOptions o;
  WastegateServoDesign d;
  auto s = design_wastegate_servo<double>(motor, o, &d);
  REQUIRE(s);
  const double a = 1.0 / motor_params.time_constant, b = motor_params.gain / motor_params.time_constant;
  const double p12 = std::sqrt(o.q_position) / b;
  const double p11 = (-a + std::sqrt(a * a + b * b * (o.q_speed + 2 * p12))) / (b * b);
  CHECK(d.lq.K(0, 1) == Approx(std::sqrt(o.q_position)).epsilon(1e-10));
  CHECK(d.lq.K(0, 0) == Approx(b * p11).epsilon(1e-10));
  CHECK(s->coefficients().l2 == Approx(std::sqrt(o.q_position)).epsilon(1e-12));
  // ZOH (4.49) of the motor in closed form: F11 = e^(-Ts/T), F21 = T (1 - F11), G1 = K (1 - F11),
  // G2 = K (Ts - T (1 - F11))
  const double Tm = motor_params.time_constant, f11 = std::exp(-Ts / Tm);
  CHECK(s->coefficients().f11 == Approx(f11).epsilon(1e-12));
  CHECK(s->coefficients().f21 == Approx(Tm * (1 - f11)).epsilon(1e-12));
  CHECK(s->coefficients().g1 == Approx(motor_params.gain * (1 - f11)).epsilon(1e-12));
  CHECK(s->coefficients().g2 == Approx(motor_params.gain * (Ts - Tm * (1 - f11))).epsilon(1e-10));
  for (const auto& p : d.kalman.estimator_poles) CHECK(std::abs(p) < 1.0);
}

TEST_CASE("design_wastegate_servo names bad parameters", "[actuator][servo][design]") {
  CHECK_THAT(design_wastegate_servo<double>({-1.0, ms(20.0), ms(2.0)}, {}).error().message, Catch::Contains("gain K"));
  CHECK_THAT(design_wastegate_servo<double>({16.0, ms(0.0), ms(2.0)}, {}).error().message, Catch::Contains("time constant"));
  WastegateServoOptions o;
  o.pwm_idle = 1.2;
  CHECK_THAT(design_wastegate_servo<double>(motor, o).error().message, Catch::Contains("pwm_idle"));
  o = {};
  o.search.sweep_pwm = 0.0;
  CHECK_THAT(design_wastegate_servo<double>(motor, o).error().message, Catch::Contains("sweep PWM"));
  o = {};
  o.seal_landed = 2 * o.seal_zone;
  CHECK_THAT(design_wastegate_servo<double>(motor, o).error().message, Catch::Contains("landed distance"));
  o = {};
  o.soft_landing_speed = 0.0;
  CHECK_THAT(design_wastegate_servo<double>(motor, o).error().message, Catch::Contains("soft-landing speed"));
  o = {};
  o.soft_landing_min_speed = -0.1;  // the step takes a profile's square root only above it
  CHECK_THAT(design_wastegate_servo<double>(motor, o).error().message, Catch::Contains("soft_landing_min_speed >= 0"));
}

TEST_CASE("the end-stop search holds its options in samples and its CUSUM the rest test", "[actuator][servo][search]") {
  EndStopSearchOptions o;  // 1 ms samples, 120 samples at rest to confirm
  o.timeout = units::seconds(2.5);
  const auto search = design_end_stop_search<float>(o).value();
  const auto& k = search.coefficients();
  CHECK(k.ts == Approx(1e-3));
  CHECK(k.timeout_samples == 2500);
  CHECK(k.sweep_pwm == Approx(0.06));
  CHECK(k.min_movement == Approx(0.02));
  CHECK(k.min_span == Approx(0.2));
  const auto& cusum = k.cusum.coefficients();
  CHECK(cusum.threshold == Approx(120.0));
  CHECK(cusum.drift == Approx(0.2));
  CHECK(cusum.signal_threshold == Approx(0.08));
  CHECK(cusum.residual == CusumResidual::below_threshold);
  CHECK(cusum.latch);
}

TEST_CASE("the start-up search finds both end stops within 1 % of travel in under 5 s", "[actuator][servo][search]") {
  for (std::uint32_t seed : {3u, 4u, 5u}) {
    Rig rig({}, motor_params, seed);
    const double t = rig.search();
    REQUIRE(rig.srv.mode() == ServoMode::running);
    const double span = motor_params.raw_open - motor_params.raw_closed;
    const double e_closed = std::abs(rig.srv.raw_closed() - motor_params.raw_closed) / span;
    const double e_open = std::abs(rig.srv.raw_open() - motor_params.raw_open) / span;
    std::printf("end-stop search (seed %u): %.3f s, closed stop off by %.3f %%, open stop by %.3f %% of travel\n", seed, t,
                100 * e_closed, 100 * e_open);
    CHECK(t < 5.0);
    CHECK(e_closed < 0.01);
    CHECK(e_open < 0.01);
  }
}

TEST_CASE("each search fault ends in its fault state with the safe output", "[actuator][servo][search][faults]") {
  SECTION("an actuator that does not move") {
    Rig rig;
    rig.act.restrict_travel(0.3, 0.3);
    rig.search();
    CHECK(rig.srv.mode() == ServoMode::fault);
    CHECK(rig.srv.search().state() == EndStopSearchState::fault_no_movement);
  }
  SECTION("stops too close together") {
    Rig rig;
    rig.act.restrict_travel(0.25, 0.4);
    rig.search();
    CHECK(rig.srv.mode() == ServoMode::fault);
    CHECK(rig.srv.search().state() == EndStopSearchState::fault_stops_too_close);
  }
  SECTION("no confirmation before the timeout (a sensor too noisy to see the rest)") {
    auto p = motor_params;
    p.sensor_noise = 0.02;
    Rig rig({}, p);
    rig.search();
    CHECK(rig.srv.mode() == ServoMode::fault);
    CHECK(rig.srv.search().state() == EndStopSearchState::fault_timeout);
    CHECK(rig.act.time() == Approx(8.0).margin(0.01));
  }
  Rig any;
  any.act.restrict_travel(0.3, 0.3);
  any.search();
  const auto tr = any.run([](double) { return 0.9; }, 0.5);
  for (double d : tr.duty) CHECK(d == 0.5);
  for (auto m : tr.mode) CHECK(m == ServoMode::fault);
}

namespace {
double peak_to_peak(const std::vector<double>& v, std::size_t from) {
  const auto [lo, hi] = std::minmax_element(v.begin() + static_cast<std::ptrdiff_t>(from), v.end());
  return *hi - *lo;
}
/// Step figures with the settling band at +-2 % of travel (not of the step).
sim::StepMetrics metrics(const sim::ServoTrace& tr, double from, double to) {
  return sim::analyse_step(tr.t, tr.position, tr.t.front(), from, to, 0.02 / std::abs(to - from)).value();
}
}  // namespace

TEST_CASE("a full-travel step settles within 2 % in at most 1.6 times the full-PWM travel time, overshoot <= 5 %",
          "[actuator][servo][step]") {
  for (auto [from, to] : {std::pair{0.0, 1.0}, std::pair{1.0, 0.0}}) {
    Rig rig;
    const auto tr = rig.step(from, to);
    const auto m = metrics(tr, from, to);
    const double bound = sim::full_pwm_travel_time(motor_params, electric_exhaust(), to > from);
    std::printf("full-travel step %.0f -> %.0f: settled (2 %%) in %.1f ms, overshoot %.2f %%; full-PWM travel %.1f ms, "
                "bound 1.6 x = %.1f ms\n",
                from, to, 1e3 * m.settling_time, 100 * m.overshoot, 1e3 * bound, 1.6e3 * bound);
    CHECK(m.settling_time <= 1.6 * bound);
    CHECK(m.overshoot <= 0.05);
  }
}

TEST_CASE("a 10 % step settles within 2 % of travel in under 80 ms, and there is no limit cycle at rest", "[actuator][servo][step]") {
  for (auto [from, to] : {std::pair{0.4, 0.5}, std::pair{0.5, 0.4}, std::pair{0.05, 0.15}, std::pair{0.9, 0.8}}) {
    Rig rig;
    const auto tr = rig.step(from, to, 3.0);
    const auto m = metrics(tr, from, to);
    // at rest: the last 2 s of true valve position; a limit cycle would show as a periodic
    // motion well above the sensor's quantum (1/4096 of its range, 0.034 % of travel)
    const double rest = peak_to_peak(tr.position, 1000);
    std::printf("10 %% step %.2f -> %.2f: settled (2 %%) in %.1f ms, overshoot %.2f %%, at rest %.4f %% peak to peak\n", from,
                to, 1e3 * m.settling_time, 100 * m.overshoot, 100 * rest);
    CHECK(m.settling_time < 0.080);
    CHECK(rest < 0.002);
  }
}

TEST_CASE("under pulsating exhaust force the servo holds within 1 % while the vacuum actuator moves by more than 5 %",
          "[actuator][servo][pulsation]") {
  for (double rpm_ : {2000.0, 3000.0}) {
    plant::ElectricActuator act(motor_params, electric_exhaust(rpm_), 11);
    act.set_position(0.3);
    auto srv = servo();
    sim::run_search(srv, act, Ts);
    sim::run_servo(srv, act, [](double) { return 0.45; }, 1.0, Ts);
    const auto tr = sim::run_servo(srv, act, [](double) { return 0.45; }, 4.0, Ts);
    double worst = 0;
    for (double x : tr.position) worst = std::max(worst, std::abs(x - 0.45));

    plant::VacuumActuator vac({}, plant::vacuum_actuator_exhaust(rpm_));
    std::vector<double> xv, xm, xe;
    for (int k = 0; k < 5000; ++k) {
      vac.step(0.5, Ts);
      if (k >= 1000) {
        xv.push_back(vac.position());
        xm.push_back(vac.measured_position());
      }
    }
    for (double raw : tr.measured) xe.push_back((raw - srv.raw_closed()) / (srv.raw_open() - srv.raw_closed()));  // as the sensor sees it
    const double vac_motion = peak_to_peak(xv, 0);
    // spectra of the measured positions (both sensors noisy): Welch, 1 Hz resolution, at the engine orders
    WelchOptions wo;
    wo.segment_length = 1000;
    const auto sv = welch(xm, Hz(1000.0), wo).value(), se = welch(xe, Hz(1000.0), wo).value();
    std::printf("pulsation at %.0f rpm: servo within %.3f %% of travel, vacuum moves %.2f %% peak to peak\n", rpm_, 100 * worst,
                100 * vac_motion);
    CHECK(worst < 0.01);
    CHECK(vac_motion > 0.05);
    const auto orders = engine_order_frequencies(rpm(rpm_), 4).value();
    for (double f : {orders.camshaft.value(), orders.crankshaft.value(), orders.firing.value()}) {
      const auto k = static_cast<std::size_t>(std::lround(f));
      const double db = 10 * std::log10(se.power[k] / sv.power[k]);
      // the vacuum actuator's peak stands out of its own neighbourhood
      const double around = 0.5 * (sv.power[k - 4] + sv.power[k + 4]);
      std::printf("  %6.1f Hz: vacuum %.3g, electric %.3g (%.1f dB), vacuum peak %.1f dB above its neighbourhood\n", f, sv.power[k],
                  se.power[k], db, 10 * std::log10(sv.power[k] / around));
      CHECK(db <= -10.0);
      CHECK(sv.power[k] > 10 * around);
    }
  }
}

// The speed at which the valve meets a stop is a random variable under sensor noise and
// pulsations (their phase at the landing): the criterion is on its mean over eight seeds. The
// window is 2 s: with soft landing the valve creeps the last 2 % onto the seat, in about 0.6 s.
TEST_CASE("soft landing cuts the mean speed at which the valve first meets either stop at least threefold",
          "[actuator][servo][soft_landing]") {
  for (auto [from, to] : {std::pair{0.0, 1.0}, std::pair{1.0, 0.0}}) {
    double mean[2] = {0, 0};
    long landed[2] = {0, 0};
    for (int soft = 0; soft <= 1; ++soft) {
      WastegateServoOptions o;
      o.soft_landing = soft == 1;
      for (std::uint32_t seed = 1; seed <= 8; ++seed) {
        Rig rig(o, motor_params, seed);
        rig.step(from, to, 2.0);
        mean[soft] += rig.act.first_impact_speed() / 8;
        landed[soft] += rig.act.impacts() > 0 ? 1 : 0;
      }
    }
    std::printf("soft landing %.0f -> %.0f: first contact at %.3f travel/s (mean of 8), without %.3f (%.1f times)\n", from, to,
                mean[1], mean[0], mean[0] / mean[1]);
    CHECK(landed[1] == 8);  // it does reach the stop
    CHECK(mean[0] >= 3 * mean[1]);
  }
}

TEST_CASE("sealing presses only while commanded closed, and never beyond its hold limit", "[actuator][servo][sealing]") {
  WastegateServoOptions o;
  o.seal_max_hold = seconds(0.5);
  o.seal_ramp = seconds(0.1);
  Rig rig(o);
  rig.search();
  rig.run([](double) { return 0.3; }, 0.5);
  // closed for 1 s, then 0.3, then closed again
  const auto tr = rig.run([](double) { return 0.0; }, 1.0);
  const auto open_tr = rig.run([](double) { return 0.3; }, 0.5);
  const auto again = rig.run([](double) { return 0.0; }, 0.3);
  long sealing = 0, backed_off = 0;
  for (auto s : tr.status) {
    sealing += (s & ServoStatus::sealing) ? 1 : 0;
    backed_off += (s & ServoStatus::seal_backed_off) ? 1 : 0;
  }
  INFO("sealing samples " << sealing << ", backed-off samples " << backed_off);
  CHECK(sealing > 0);
  CHECK(sealing <= 500);
  CHECK(backed_off > 0);
  // pressing shut: once the seal PWM has ramped in, the valve sits in its seat
  double highest_while_sealing = -1;
  long sealed_for = 0;
  for (std::size_t k = 0; k < tr.status.size(); ++k)
    if ((tr.status[k] & ServoStatus::sealing) && ++sealed_for > 100)
      highest_while_sealing = std::max(highest_while_sealing, tr.position[k]);
  CHECK(highest_while_sealing > -1);
  CHECK(highest_while_sealing <= 1e-3);  // seated: the pulsations lift it by microns at most
  for (auto s : open_tr.status) CHECK_FALSE(s & (ServoStatus::sealing | ServoStatus::seal_backed_off));
  long again_sealing = 0;
  for (auto s : again.status) again_sealing += (s & ServoStatus::sealing) ? 1 : 0;
  CHECK(again_sealing > 0);  // re-armed once the set point left the closed position
}

TEMPLATE_TEST_CASE("the servo's step is finite, within the PWM limits and allocation-free for any input",
                   "[actuator][servo][hostile]", float, double) {
  using T = TestType;
  auto s = servo<T>();
  const auto hostile = test::hostile_values<T>();
  bool ok = true;
  std::size_t counted = 0;
  {
    test::AllocationGuard guard;
    for (int pass = 0; pass < 2; ++pass) {
      if (pass == 1) s.reset(T(0.12), T(0.84));  // running, with known stops
      for (T r : hostile)
        for (T y : hostile)
          for (int k = 0; k < 3; ++k) {
            const auto out = s.step({ratio(r), y});
            ok = ok && std::isfinite(out.duty) && out.duty >= T(0) && out.duty <= T(1) && std::isfinite(out.position.value()) &&
                 std::isfinite(out.speed);
          }
    }
    counted = guard.allocations();
  }
  CHECK(ok);
  CHECK(counted == 0);
}

TEST_CASE("a raised Coulomb friction holds the valve against a weaker drive and gives way to a stronger one",
          "[actuator][faults]") {
  plant::ElectricActuator act;  // no exhaust force
  act.set_position(0.5);
  const auto& p = act.parameters();
  act.set_coulomb_friction(0.8 * p.gain / (2.0 * p.time_constant));  // 320 travel/s^2
  CHECK(p.coulomb == Approx(320.0));
  // (3.38) from rest the motor's acceleration is K u / T, u = duty - 0.5: 16 * 0.25 / 0.02 = 200,
  // below the friction: stiction holds the valve
  for (int k = 0; k < 200; ++k) act.step(0.75, 1e-3);
  CHECK(act.position() == 0.5);
  // full duty, 400: it moves, towards the steady speed (K u - v) / T = a_c, v = 1.6 travel/s
  for (int k = 0; k < 100; ++k) act.step(1.0, 1e-3);
  CHECK(act.position() > 0.6);
  CHECK(act.position() < 0.5 + 1.6 * 0.1);
  act.set_coulomb_friction(std::numeric_limits<double>::quiet_NaN());  // ignored
  CHECK(p.coulomb == Approx(320.0));
}

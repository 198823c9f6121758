// The supervised controller (safety/supervised_boost_controller.hpp) on the thesis' cascade of
// the cascade tests, with the electric actuator model behind its servo: healthy, it is the
// cascade to the bit; each fault selects its fallback, bumplessly, and hands back after the
// recovery time; any input gives outputs within the limits, without allocating.
#include "spool/plant/electric_actuator.hpp"
#include "spool/safety/supervised_boost_controller.hpp"

#include "cascade/test_controller.hpp"
#include "safety/test_supervisor.hpp"
#include "support/allocation_guard.hpp"
#include "support/sequences.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

using namespace spool;
using namespace spool::test;

namespace {
static_assert(assert_block<Supervised<float>>());
static_assert(std::is_trivially_copyable_v<Supervised<float>>);

// 150 kPa from 100 kPa at 0.08 kg/s: f1 = 20000 sqrt(0.5 / 2) = 10000 rad/s, a plausible pair
constexpr double p_request = 150e3, p_boost = 150e3, n_turbo = 10000.0;

/// The servo's start-up search on the actuator model, which must end running, on the signals
/// `at(raw position reading)` (by default the plausible pair of the zero-slope set point above).
template <class C, class At>
void start(C& c, plant::ElectricActuator& actuator, At at) {
  REQUIRE(finish_search(c, actuator, at));
}
template <class C>
void start(C& c, plant::ElectricActuator& actuator) {
  start(c, actuator, [](double raw) { return signals<typename C::scalar>(p_request, p_boost, n_turbo, raw); });
}

template <class T>
bool same_bits(T a, T b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}
}  // namespace

TEMPLATE_TEST_CASE("healthy, the supervised controller is the cascade to the bit", "[safety][supervisor]", float, double) {
  using T = TestType;
  auto s = supervised<T>();
  auto bare = thesis_controller<T>();
  plant::ElectricActuator actuator;
  const auto req = test::uniform_sequence(6000, 140e3, 160e3, 3);
  double boost = req[0];
  bool same = true;
  for (std::size_t k = 0; k < req.size(); ++k) {
    // requests step every 0.5 s; the readings follow them with a lag of 0.1 s, as a loop's would
    const double r = req[k / 500 * 500];
    boost += (r - boost) * 0.01;
    auto in = signals<T>(r, boost, zero_slope_speed(boost, 100e3, 298.0), actuator.sensor());
    const auto y = s.step(in);
    const auto b = bare.step(in);
    same = same && same_bits(y.duty, b.duty) && same_bits(y.wastegate_request.value(), b.wastegate_request.value()) &&
           same_bits(y.turbo_speed_reference.value(), b.turbo_speed_reference.value()) && y.servo_status == b.servo_status;
    REQUIRE(y.status == 0);
    actuator.step(static_cast<double>(y.duty), 1e-3);
  }
  CHECK(same);
  CHECK(s.servo().mode() == ServoMode::running);
}

TEMPLATE_TEST_CASE("without a turbo speed the boost pressure alone drives the wastegate, bumplessly both ways",
                   "[safety][supervisor][fallback]", float, double) {
  using T = TestType;
  auto s = supervised<T>();
  plant::ElectricActuator actuator;
  start(s, actuator);
  // the air-mass meter reads 0.09 kg/s against the request's 0.08: f_turb and its inverse must
  // be evaluated where the cascade's compensator is (the request, by default) for the switch
  // to be bumpless and the PI's position to be the one worked out below
  auto surged = [](EcuSignals<T> in) {
    in.air_flow = units::MassFlow<T>::from_value(T(0.09));
    return in;
  };
  auto step = [&](double n, double p, double request = p_request) {
    const auto y = s.step(surged(signals<T>(request, p, n, actuator.sensor())));
    actuator.step(static_cast<double>(y.duty), 1e-3);
    return y;
  };
  for (int k = 0; k < 2000; ++k) REQUIRE(step(n_turbo, p_boost).status == 0);
  auto last = step(n_turbo, p_boost);
  // the sensor drops out: while the fault is debounced the loops get the last good reading
  // (the same steps as a copy given that reading), 20 samples later the boost-pressure PI drives
  auto copy = s;
  auto copy_actuator = actuator;
  int k = 0;
  for (;; ++k) {
    const auto c = copy.step(surged(signals<T>(p_request, p_boost, n_turbo, copy_actuator.sensor())));
    copy_actuator.step(static_cast<double>(c.duty), 1e-3);
    const auto y = step(0.0, p_boost);
    if (!(y.status & FaultStatus::fallback_boost_feedback)) REQUIRE((same_bits(y.duty, c.duty) && y.status == 0));
    if (y.status & FaultStatus::fallback_boost_feedback) {
      CHECK(y.status == (FaultStatus::turbo_speed_dropout | FaultStatus::fallback_boost_feedback));
      CHECK(y.wastegate_request.value() == Approx(last.wastegate_request.value()).margin(1e-5));  // no error: no move
      break;
    }
    REQUIRE(k < 30);
    last = y;
  }
  CHECK(k == 19);
  // a boost error moves the wastegate the way the PID's negative gain says: closing raises the boost
  // a boost deficit e for n slow steps moves the virtual speed f1 + trim by the PI's
  // Kp e (1 + n Ts / Ti), from f_turb of where the cascade left the wastegate; the IMC rule for
  // K_p / ((T_t s + 1)(T_p s + 1)) with Tc = 0.5 s: Ti = T_p + T_t = 0.6 s, Kp = Ti / (K_p Tc)
  const double ti = 0.1 + 0.5, kp = ti / (15.0 * 0.5), e = 2e3;
  const CompensatorInput<T> op{units::MassFlow<T>::from_value(T(0.08)), units::MassFlow<T>::from_value(T(0.08 / 14.7)),
                               units::Pressure<T>::from_value(T(100e3)), units::Temperature<T>::from_value(T(298))};
  const auto& f_turb = s.controller().speed_loop().compensator();
  const double w0 = static_cast<double>(f_turb.speed(last.wastegate_request, op).value());
  T u{};
  for (int j = 0; j < 200; ++j) u = step(0.0, p_boost - e).wastegate_request.value();
  const auto expected = f_turb.inverse(units::AngularVelocity<T>::from_value(static_cast<T>(w0 + kp * e * (1 + 20 * 0.01 / ti))), op);
  REQUIRE(expected.saturation == CompensatorSaturation::none);
  CHECK(u == Approx(expected.position.value()).epsilon(1e-4));
  CHECK(u < last.wastegate_request.value());  // a deficit closes it
  for (int j = 0; j < 500; ++j) (void)step(0.0, p_boost);
  const auto held = step(0.0, p_boost);
  // the sensor is back: the fallback holds for the 2 s of recovery, then the cascade takes over where it was
  for (int j = 0; j < 1999; ++j) REQUIRE(step(n_turbo, p_boost).status == FaultStatus::fallback_boost_feedback);
  const auto back = step(n_turbo, p_boost);
  CHECK(back.status == 0);
  CHECK(std::abs(back.wastegate_request.value() - held.wastegate_request.value()) < T(2e-3));
}

TEMPLATE_TEST_CASE("without a boost pressure the set point feeds the speed loop forward, the correction dropped",
                   "[safety][supervisor][fallback]", float, double) {
  using T = TestType;
  auto s = supervised<T>();
  plant::ElectricActuator actuator;
  start(s, actuator);
  int k_ = 0;
  auto step = [&](double p) {  // a live sensor's reading is never exactly constant
    const auto y = s.step(signals<T>(p_request, p, n_turbo + (k_++ % 2), actuator.sensor()));
    actuator.step(static_cast<double>(y.duty), 1e-3);
    return y;
  };
  // a boost error builds a correction
  for (int k = 0; k < 3000; ++k) REQUIRE(step(p_boost - 5e3).status == 0);
  const auto before = step(p_boost - 5e3);
  REQUIRE(before.turbo_speed_correction.value() > T(0));
  // the sensor reads below its range (an open circuit): F_boost would act on a 145 kPa error;
  // while the fault is debounced the loops keep the last good reading (the same steps as a copy
  // given it), then the set point drives alone
  auto copy = s;
  auto copy_actuator = actuator;
  int copy_k = k_;
  bool feedforward = true, substituted = true;
  for (int k = 0; k < 2000; ++k) {
    if (k < 19) {
      const auto c = copy.step(signals<T>(p_request, p_boost - 5e3, n_turbo + (copy_k++ % 2), copy_actuator.sensor()));
      copy_actuator.step(static_cast<double>(c.duty), 1e-3);
      const auto y = step(5e3);
      substituted = substituted && y.status == 0 && same_bits(y.duty, c.duty) &&
                    same_bits(y.turbo_speed_reference.value(), c.turbo_speed_reference.value());
      continue;
    }
    const auto y = step(5e3);
    if (k >= 29)  // from the first run of the slow loops after the 20th sample (every 10th)
      feedforward = feedforward && y.status == (FaultStatus::boost_pressure_range | FaultStatus::fallback_feedforward) &&
                    y.turbo_speed_correction.value() == T(0) &&
                    y.turbo_speed_reference.value() == y.turbo_speed_feedforward.value();
  }
  CHECK(substituted);
  CHECK(feedforward);
  // back, and after the recovery time F_boost acts on again
  for (int k = 0; k < 1999; ++k) {
    const auto y = step(p_boost - 5e3);
    REQUIRE((y.status == FaultStatus::fallback_feedforward && y.turbo_speed_correction.value() == T(0)));
  }
  for (int k = 0; k < 100; ++k) REQUIRE(step(p_boost - 5e3).status == 0);
  CHECK(step(p_boost - 5e3).turbo_speed_correction.value() > T(0));
  // a reading above the range may be a real overboost: the safe state, not the feed-forward
  typename Supervised<T>::output y{};
  for (int k = 0; k < 20; ++k) y = step(400e3);
  CHECK(y.status == (FaultStatus::boost_pressure_range | FaultStatus::overboost | FaultStatus::safe_state));
  CHECK(y.wastegate_request.value() == T(1));
}

TEMPLATE_TEST_CASE("a faulty actuator trips the servo to its fault state, latched: the safe state", "[safety][supervisor][actuator]",
                   float, double) {
  using T = TestType;
  auto s = supervised<T>();
  plant::ElectricActuator actuator;
  start(s, actuator);
  const T fault_duty = s.servo().coefficients().fault_duty;
  // a turbo speed below the reference: the cascade closes the wastegate from open
  typename Supervised<T>::output before{};
  for (int k = 0; k < 3000; ++k) {
    before = s.step(signals<T>(p_request, p_boost, 9000.0 + (k % 2), actuator.sensor()));
    actuator.step(static_cast<double>(before.duty), 1e-3);
  }
  REQUIRE(before.status == 0);
  REQUIRE(before.wastegate_request.value() < T(0.9));
  for (int k = 0; k < 19; ++k) {
    const auto y = s.step(signals<T>(p_request, p_boost, 9000.0, 5.0));  // far beyond the open stop
    REQUIRE_FALSE(y.status & FaultStatus::safe_state);
  }
  const auto tripped = s.step(signals<T>(p_request, p_boost, 9000.0, 5.0));
  CHECK(tripped.status == (FaultStatus::wastegate_outside_stops | FaultStatus::safe_state));
  CHECK(tripped.servo_mode == ServoMode::fault);
  CHECK((tripped.servo_status & ServoStatus::fault_tripped) != 0);
  CHECK(tripped.duty == fault_duty);
  CHECK(tripped.wastegate_request.value() == T(1));
  // the reading comes back: the fault stays until reset()
  for (int k = 0; k < 5000; ++k) {
    const auto y = s.step(signals<T>(p_request, p_boost, n_turbo, actuator.sensor()));
    REQUIRE(y.status == (FaultStatus::wastegate_outside_stops | FaultStatus::safe_state));
    REQUIRE(y.duty == fault_duty);
  }
  s.reset();
  CHECK(s.servo().mode() == ServoMode::searching);
  CHECK(s.step(signals<T>(p_request, p_boost, n_turbo, actuator.sensor())).status == 0);
}

TEMPLATE_TEST_CASE("both sensors lost, overspeed and overboost each open the wastegate", "[safety][supervisor][protection]", float,
                   double) {
  using T = TestType;
  plant::ElectricActuator actuator;
  auto fresh = supervised<T>();
  start(fresh, actuator);
  const auto at_start = actuator;
  auto run = [&](double n, double p, double request, int steps) {
    auto s = fresh;
    actuator = at_start;
    typename Supervised<T>::output y{};
    for (int k = 0; k < steps; ++k) {
      y = s.step(signals<T>(request, p, n, actuator.sensor()));
      actuator.step(static_cast<double>(y.duty), 1e-3);
    }
    return y;
  };
  {
    const auto y = run(0.0, NAN, p_request, 100);
    CHECK(y.status == (FaultStatus::turbo_speed_dropout | FaultStatus::boost_pressure_range | FaultStatus::safe_state));
    CHECK(y.wastegate_request.value() == T(1));
    CHECK(y.servo_mode == ServoMode::running);  // the servo holds the valve open
  }
  {
    // the turbo speed rises by 400 rad/s per sample (a jump the shaft can make) from 18000 to
    // 19500: above 19000 from the 4th sample, for 5 samples at the 8th
    auto s = fresh;
    actuator = at_start;
    for (int k = 0; k < 8; ++k) {
      const auto y = s.step(signals<T>(p_request, p_boost, std::min(18000.0 + 400.0 * k, 19500.0), actuator.sensor()));
      actuator.step(static_cast<double>(y.duty), 1e-3);
      if (k < 7) REQUIRE_FALSE(y.status & FaultStatus::overspeed);
      else {
        CHECK((y.status & (FaultStatus::overspeed | FaultStatus::safe_state)) == (FaultStatus::overspeed | FaultStatus::safe_state));
        CHECK(y.wastegate_request.value() == T(1));
      }
    }
  }
  {
    // 260 kPa > 250 for 200 samples at a plausible speed; latched while the request stays above
    // 200 kPa; the request is cut to the surge margin: at 0.08 kg/s Pi_zs = 1.5 + 0.6 * 0.6 = 1.86,
    // 100 kPa * (1 + 0.95 * 0.86) = 181.7 kPa
    const double n = zero_slope_speed(260e3, 100e3, 298.0);
    const auto y = run(n, 260e3, 240e3, 200);
    CHECK(y.status == (FaultStatus::overboost | FaultStatus::surge_limited | FaultStatus::safe_state));
    CHECK(y.wastegate_request.value() == T(1));
    CHECK(y.limited_boost_request.value() == Approx(181.7e3));
    CHECK(run(n, 260e3, 240e3, 199).status == FaultStatus::surge_limited);
  }
  {
    // without the surge limit a request above the overboost release level (200 kPa) is cut to it
    auto o = options();
    o.surge_limit = false;
    auto s = supervised<T>(o);
    const auto y = s.step(signals<T>(240e3, 150e3, n_turbo, 0.5));
    CHECK(y.status == FaultStatus::request_limited);
    CHECK(y.limited_boost_request.value() == T(200e3));
  }
}

namespace {
// every pair of readings is f1's own at the measured flow, so that the plausibility check passes
template <class T>
EcuSignals<T> at_cut(double p_ref, double m_request, double p, double raw, double m_measured = 0.1) {
  auto s = signals<T>(p_ref, p, physical_speed(p, m_measured), raw);
  s.air_flow = units::MassFlow<T>::from_value(T(m_measured));
  s.air_flow_request = units::MassFlow<T>::from_value(T(m_request));
  s.air_flow_achievable = units::MassFlow<T>::from_value(T(m_measured));
  return s;
}

/// The physical cascade (f_turb at `Flow`) supervised, the request cut to 200 kPa (and, with
/// `surge`, to the surge margin of map_for_tests()), its servo running on `actuator`.
template <class T, CompensatorAirFlow Flow>
auto supervised_physical(plant::ElectricActuator& actuator, bool surge = false) {
  auto o = options();  // overboost release 200 kPa
  o.surge_limit = surge;
  using S = SupervisedBoostController<PhysicalController<T, Flow>>;
  auto c =
      design_supervised_boost_controller<S>(physical_controller<T, Flow>(), map_for_tests(), plant_models, o).value();
  start(c, actuator, [](double raw) { return at_cut<T>(150e3, 0.1, 150e3, raw); });
  return c;
}

/// f1's turbo speed on the last of ten steps that run the slow loops at the given request, with
/// p_ic at `p`, and the request the supervisor gave the loops; every step's status must be `status`.
struct Served {
  double feedforward, limited_request;
};
template <class S>
Served serve(S& c, plant::ElectricActuator& a, double p_ref, double m_request, double p, double m_measured,
             std::uint32_t status) {
  Served r{NAN, NAN};
  for (int j = 0; j < 10; ++j) {
    const auto y = c.step(at_cut<typename S::scalar>(p_ref, m_request, p, a.sensor(), m_measured));
    a.step(static_cast<double>(y.duty), 1e-3);
    CHECK(y.status == status);
    r.limited_request = static_cast<double>(y.limited_boost_request.value());
    if (c.controller().slow_loops_ran()) r.feedforward = static_cast<double>(y.turbo_speed_feedforward.value());
  }
  return r;
}

/// The wastegate request of the boost-feedback fallback 30 steps after the request steps from a
/// served one (180 kPa at 0.12 kg/s, at which the fallback was entered) to a cut one.
template <class S>
double fallback_after_cut(S c, plant::ElectricActuator a, double p_ref, double m_request) {
  using T = typename S::scalar;
  auto dropped = [&](double p, double m) {
    auto s = at_cut<T>(p, m, 190e3, a.sensor());
    s.turbo_speed = units::AngularVelocity<T>::from_value(T(0));
    return s;
  };
  for (int j = 0; j < 40; ++j) a.step(static_cast<double>(c.step(dropped(180e3, 0.12)).duty), 1e-3);
  T u{};
  for (int j = 0; j < 30; ++j) {
    const auto y = c.step(dropped(p_ref, m_request));
    a.step(static_cast<double>(y.duty), 1e-3);
    REQUIRE((y.status & FaultStatus::fallback_boost_feedback));
    REQUIRE((y.status & FaultStatus::request_limited));
    u = y.wastegate_request.value();
  }
  return static_cast<double>(u);
}

/// Two requests whose flows cut to the same 0.1 kg/s at 200 kPa (300 kPa at 0.15, 400 kPa at
/// 0.2) move the fallback's wastegate alike; one that cuts to 0.1667 kg/s (240 kPa at 0.2) does not.
template <class S>
void check_fallback_reads_the_cut_flow(const S& c, const plant::ElectricActuator& a) {
  using T = typename S::scalar;
  const double same_flow = fallback_after_cut(c, a, 300e3, 0.15);
  CHECK(fallback_after_cut(c, a, 400e3, 0.2) == Approx(same_flow).epsilon(std::is_same_v<T, float> ? 1e-5 : 1e-12));
  CHECK(std::abs(fallback_after_cut(c, a, 240e3, 0.2) - same_flow) > 1e-3);
}
}  // namespace

TEMPLATE_TEST_CASE("a request cut to the overboost release level cuts the air-flow request f1 reads in proportion",
                   "[safety][supervisor][air_flow]", float, double) {
  using T = TestType;
  plant::ElectricActuator actuator;
  auto c = supervised_physical<T, CompensatorAirFlow::achievable>(actuator);
  const auto running = c;
  const auto running_actuator = actuator;
  const double tolerance = std::is_same_v<T, float> ? 1e-5 : 1e-12;
  auto feedforward = [&](double p_ref, double m_request, std::uint32_t status) {
    return serve(c, actuator, p_ref, m_request, 190e3, 0.1, status).feedforward;
  };
  // 400 kPa cut to 200 kPa: f1 at 200 kPa and 0.3 * 200 / 400 = 0.15 kg/s, neither at the
  // request's 0.3 nor at the measured and achievable 0.1
  const double cut = feedforward(400e3, 0.3, FaultStatus::request_limited);
  CHECK(cut == Approx(physical_speed(200e3, 0.15)).epsilon(tolerance));
  CHECK(std::abs(cut - physical_speed(200e3, 0.3)) > 0.1 * cut);   // 9 101 against 11 188 rad/s
  CHECK(std::abs(cut - physical_speed(200e3, 0.1)) > 0.02 * cut);  // and against 8 854
  // a request the supervisor serves keeps its flow
  CHECK(feedforward(180e3, 0.12, 0) == Approx(physical_speed(180e3, 0.12)).epsilon(tolerance));

  // the surge margin's cut too: at a measured 0.08 kg/s the limit is 181.7 kPa (below the
  // overboost release level; the test above on the thesis' cascade), so 300 kPa at 0.3 kg/s
  // gives f1 at the limit and 0.3 p_lim / 300 kPa
  {
    plant::ElectricActuator surge_actuator;
    auto surge = supervised_physical<T, CompensatorAirFlow::achievable>(surge_actuator, true);
    const auto [ff, p_lim] = serve(surge, surge_actuator, 300e3, 0.3, 175e3, 0.08, FaultStatus::surge_limited);
    REQUIRE(p_lim == Approx(181.7e3).epsilon(1e-3));
    CHECK(ff == Approx(physical_speed(p_lim, 0.3 * p_lim / 300e3)).epsilon(tolerance));
    CHECK(std::abs(ff - physical_speed(p_lim, 0.3)) > 0.1 * ff);
  }

  // the boost-feedback fallback's f1 reads the cut flow too, entered at a served request and then
  // given a cut one
  check_fallback_reads_the_cut_flow(running, running_actuator);
  // with f_turb at the request, the fallback's f_turb and its inverse read the cut flow as well,
  // as the cascade's do (uncut, the two requests' f_turb would read 0.15 and 0.2)
  plant::ElectricActuator requested_actuator;
  const auto requested = supervised_physical<T, CompensatorAirFlow::requested>(requested_actuator);
  check_fallback_reads_the_cut_flow(requested, requested_actuator);
}

TEMPLATE_TEST_CASE("the supervised controller stays within its limits for any input, without allocating",
                   "[safety][supervisor][hostile][alloc]", float, double) {
  using T = TestType;
  auto s = supervised<T>();
  plant::ElectricActuator actuator;
  start(s, actuator);
  const auto hostile = test::hostile_values<T>();
  const auto running = s;
  const auto running_actuator = actuator;
#ifdef NDEBUG
  constexpr std::size_t n = 1000000;
#else
  constexpr std::size_t n = 100000;  // the sanitizer build
#endif
  const auto random = test::uniform_sequence(4096, -2.0, 3.0, 17);
  test::AllocationGuard guard;
  bool in_limits = true;
  std::size_t running_steps = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const auto r = [&](std::size_t i) { return random[(k * 7 + i) % random.size()]; };
    // the position from the actuator model, so that the servo finds its stops and runs
    auto in = signals<T>(100e3 + 1e5 * r(0), 1e5 * (1 + r(1)), 1e4 * r(2), actuator.sensor());
    const T h = hostile[(k / 8) % hostile.size()];  // every signal meets every hostile value
    switch (k % 8) {
      case 0: in.boost_pressure = units::Pressure<T>::from_value(h); break;
      case 1: in.turbo_speed = units::AngularVelocity<T>::from_value(h); break;
      case 2: in.air_flow = units::MassFlow<T>::from_value(h); break;
      case 3: in.wastegate_raw_position = h; break;
      case 4: in.boost_pressure_request = units::Pressure<T>::from_value(h); break;
      case 5: in.ambient_pressure = units::Pressure<T>::from_value(h); break;
      case 6: in.air_flow_achievable = units::MassFlow<T>::from_value(h); break;
      default: in.air_flow_request = units::MassFlow<T>::from_value(h); break;
    }
    const auto y = s.step(in);
    actuator.step(static_cast<double>(y.duty), 1e-3);
    running_steps += y.servo_mode == ServoMode::running;
    const T u = y.wastegate_request.value(), w = y.turbo_speed_reference.value();
    in_limits = in_limits && std::isfinite(y.duty) && y.duty >= T(0) && y.duty <= T(1) && std::isfinite(u) && u >= T(0) && u <= T(1) &&
                std::isfinite(w) && w >= T(0) && w <= T(ceiling);
    // every 1000 steps from the running start again (a hostile input may rightly trip the
    // servo for good), every 20000 through the start-up search, on hostile readings
    if (k % 20000 == 19999) s.reset();
    else if (k % 1000 == 999) {
      s = running;
      actuator = running_actuator;
    }
  }
  CHECK(guard.allocations() == 0);
  CHECK(in_limits);
  INFO("steps with the servo running: " << running_steps << " of " << n);
  CHECK(running_steps > n / 2);  // the servo runs (and its monitor watches) most of the time
}

TEST_CASE("design_supervised_boost_controller names every bad calibration", "[safety][design]") {
  auto bad = [](auto change, const char* says) {
    SupervisorOptions o = options();
    change(o);
    const auto r = design_supervised_boost_controller<Supervised<double>>(thesis_controller<double>(), map_for_tests(), plant_models, o);
    REQUIRE_FALSE(r);
    CHECK_THAT(r.error().message, Catch::StartsWith("design_supervised_boost_controller: ") && Catch::Contains(says));
  };
  using O = SupervisorOptions;
  bad([](O& o) { o.fast_period = units::seconds(0.0); }, "fast period must be positive");
  bad([](O& o) { o.recovery_time = units::seconds(-1.0); }, "recovery_time must be positive");
  bad([](O& o) { o.dropout_time = units::seconds(NAN); }, "dropout_time is not finite");
  bad([](O& o) { o.stuck_time = units::seconds(0.0); }, "stuck_time must be positive");
  bad([](O& o) { o.dropout_speed = units::rad_per_s(0.0); }, "dropout_speed must be positive");
  bad([](O& o) { o.stuck_band = units::rad_per_s(NAN); }, "stuck_band is not finite");
  bad([](O& o) { o.burst_jump = units::rad_per_s(0.0); }, "burst_jump and burst_jumps must be positive");
  bad([](O& o) { o.burst_drift = 1.0; }, "burst_drift must lie in (0, 1)");
  bad([](O& o) { o.boost_min = units::kPa(400.0); }, "boost_min must be below boost_max");
  bad([](O& o) { o.boost_max = units::kPa(240.0); }, "boost_max must be above overboost_limit");
  bad([](O& o) { o.implausible_low = 0.0; }, "implausibility tolerances must be positive");
  bad([](O& o) { o.implausible_high = INFINITY; }, "implausible_high is not finite");
  bad([](O& o) { o.min_pressure_ratio = 0.9; }, "min_pressure_ratio must be at least 1");
  bad([](O& o) { o.stop_margin = -0.1; }, "stop_margin must not be negative");
  bad([](O& o) { o.tracking_band = 0.0; }, "tracking_band and push_duty must be positive");
  bad([](O& o) { o.stall_current = 3.0; }, "stall current must exceed the continuous current");
  bad([](O& o) { o.heat_budget = 0.0; }, "heat_budget must be positive");
  bad([](O& o) { o.overspeed_limit = units::rad_per_s(0.0); }, "overspeed_limit (the turbo's hard speed limit) must be set");
  bad([](O& o) { o.overspeed_hysteresis = units::rad_per_s(20000.0); }, "overspeed_hysteresis must be below the limit");
  bad([](O& o) { o.overboost_limit = units::kPa(0.0); }, "overboost_limit must be set");
  bad([](O& o) { o.overboost_release = units::kPa(260.0); }, "overboost_release must be set, positive and below overboost_limit");
  bad([](O& o) { o.surge_margin = 1.0; }, "surge_margin must lie in [0, 1)");
  bad([](O& o) { o.fallback_time_constant = units::seconds(0.0); }, "the boost-feedback fallback: ");
  bad([](O& o) { o.overboost_time = units::seconds(1e9); }, "overboost_time is too long");
  // the map and the boost path are checked too
  const auto o = options();
  auto one_line = map_for_tests();
  one_line.lines.resize(1);
  auto r = design_supervised_boost_controller<Supervised<double>>(thesis_controller<double>(), one_line, plant_models, o);
  REQUIRE_FALSE(r);
  CHECK_THAT(r.error().message, Catch::Contains("test map: at least two speed lines"));
  auto nan_models = plant_models;
  nan_models.boost.T = NAN;
  r = design_supervised_boost_controller<Supervised<double>>(thesis_controller<double>(), map_for_tests(), nan_models, o);
  REQUIRE_FALSE(r);
  CHECK_THAT(r.error().message, Catch::Contains("boost and speed models are not finite"));
  // and without a surge limit the map is not needed
  auto no_surge = o;
  no_surge.surge_limit = false;
  CHECK(design_supervised_boost_controller<Supervised<double>>(thesis_controller<double>(), one_line, plant_models, no_surge));
}

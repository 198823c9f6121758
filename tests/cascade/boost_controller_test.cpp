#include "spool/cascade/baseline_controller.hpp"
#include "spool/cascade/boost_controller.hpp"
#include "spool/cascade/design_boost_controller.hpp"
#include "spool/compensator/empirical_compensator.hpp"
#include "spool/compensator/physical_compensator.hpp"
#include "spool/plant/electric_actuator.hpp"
#include "spool/setpoint/map_setpoint.hpp"
#include "spool/setpoint/physical_setpoint.hpp"
#include "spool/setpoint/zero_slope_setpoint.hpp"

#include "cascade/test_controller.hpp"
#include "compensator/test_compensators.hpp"
#include "support/allocation_guard.hpp"
#include "support/sequences.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <tuple>
#include <type_traits>
#include <utility>

using namespace spool;
using namespace spool::test;

namespace {
template <class T> using Imc = Pid<T, units::si::pressure, units::si::angular_velocity>;

/// The servo's start-up search on the actuator model, which must end running.
template <class C>
void start(C& c, plant::ElectricActuator& actuator) {
  using T = typename C::scalar;
  REQUIRE(finish_search(c, actuator, [](double raw) { return signals<T>(180e3, 120e3, 8000.0, raw); }));
}

// Swapping a method is a change of one type; each composition is a block and a plain value.
static_assert(assert_block<ThesisController<float>>());
static_assert(assert_block<BoostController<PhysicalSetpoint<double>, Imc<double>, PhysicalCompensator<double>>>());
static_assert(assert_block<BoostController<MapSetpoint<float, 8, 8>, Imc<float>, EmpiricalCompensator<float>>>());
static_assert(std::is_trivially_copyable_v<ThesisController<float>>);
static_assert(std::is_trivially_copyable_v<BoostController<PhysicalSetpoint<double>, Imc<double>, EmpiricalCompensator<double>>>);
// (With PhysicalCompensator it is not: its wastegate orifice keeps a Gas<T>, whose R is a quantity.)
static_assert(std::is_trivially_copyable_v<BaselineController<float, 4, 5>>);
static_assert(assert_block<BaselineController<double, 4, 5>>());

using IntegratorLoop = BoostLoop<ZeroSlopeSetpoint<double>, ConditionalIntegrator<double>>;

/// A boost loop's input: the request at 0.1 kg/s, 100 kPa and 298 K ambient.
template <class Loop>
typename Loop::input loop_input(double p_ref, double p, double u_wg, double n_t) {
  using T = typename Loop::scalar;
  typename Loop::input in{};
  in.request = {units::Pressure<T>::from_value(T(p_ref)), units::MassFlow<T>::from_value(T(0.1)),
                units::Pressure<T>::from_value(T(100e3)), units::Temperature<T>::from_value(T(298))};
  in.boost_pressure = units::Pressure<T>::from_value(T(p));
  in.wastegate_position = units::Ratio<T>::from_value(T(u_wg));
  in.turbo_speed = units::AngularVelocity<T>::from_value(T(n_t));
  return in;
}

}  // namespace

TEST_CASE("the boost loop adds F_boost to the set point and limits the sum to the overspeed ceiling", "[cascade][boost_loop]") {
  const double ki = 0.05, ts = 0.01;
  auto f_boost = design_conditional_integrator<double>({units::seconds(ts), ki, 5, 0.005, -4000.0, 4000.0}).value();
  BoostLoop<ZeroSlopeSetpoint<double>, ConditionalIntegrator<double>> loop(zero_slope<double>(), f_boost, units::rad_per_s(ceiling));
  // two samples at 180 kPa requested, 170 kPa measured, the wastegate half open: K_I Ts e each
  double correction = 0;
  for (int k = 0; k < 2; ++k) {
    const auto y = loop.step(loop_input<IntegratorLoop>(180e3, 170e3, 0.5, 10000.0));
    correction += ki * ts * 10e3;
    CHECK(y.feedforward.value() == Approx(zero_slope_speed(180e3, 100e3, 298.0)).epsilon(1e-12));
    CHECK(y.correction.value() == Approx(correction).epsilon(1e-12));
    CHECK(y.turbo_speed_reference.value() == Approx(zero_slope_speed(180e3, 100e3, 298.0) + correction).epsilon(1e-12));
    CHECK_FALSE(y.at_ceiling);
  }
  // a request the ceiling cuts: the reference is the ceiling
  const auto y = loop.step(loop_input<IntegratorLoop>(290e3, 170e3, 0.5, 10000.0));
  CHECK(y.turbo_speed_reference.value() == ceiling);
  CHECK(y.at_ceiling);
}

TEST_CASE("F_boost integrates only while the speed loop has settled near its reference", "[cascade][boost_loop]") {
  const double ki = 0.05, ts = 0.01, band = 200.0;
  auto f_boost = design_conditional_integrator<double>({units::seconds(ts), ki, 5, 0.005, -4000.0, 4000.0}).value();
  BoostLoop<ZeroSlopeSetpoint<double>, ConditionalIntegrator<double>> loop(zero_slope<double>(), f_boost, units::rad_per_s(ceiling),
                                                                          units::rad_per_s(band));
  const double ff = zero_slope_speed(180e3, 100e3, 298.0);
  // the turbo 1000 rad/s short of its reference: held
  for (int k = 0; k < 5; ++k) CHECK(loop.step(loop_input<IntegratorLoop>(180e3, 170e3, 0.5, ff - 1000.0)).correction.value() == 0.0);
  // within the band: integrates
  CHECK(loop.step(loop_input<IntegratorLoop>(180e3, 170e3, 0.5, ff - 100.0)).correction.value() == Approx(ki * ts * 10e3));
  // the reset of (4.26) still acts while held: the wastegate shut and the boost short for 5 samples
  for (int k = 0; k < 5; ++k) (void)loop.step(loop_input<IntegratorLoop>(180e3, 170e3, 0.0, ff - 1000.0));
  CHECK(loop.step(loop_input<IntegratorLoop>(180e3, 170e3, 0.0, ff - 1000.0)).correction.value() == 0.0);
}

TEST_CASE("an IMC F_boost at the ceiling does not wind up", "[cascade][boost_loop][imc]") {
  // PI: Kp = 0.1 rad/s per Pa, Ti = 0.5 s; a request far above what the ceiling allows for 2 s
  auto pid = design_pid<double, units::si::pressure, units::si::angular_velocity>(
                 {0.1, 0.5, 0.0}, PidOptions{units::ms(10.0), 0.1, -4000.0, 4000.0, false, 1.0})
                 .value();
  BoostLoop<ZeroSlopeSetpoint<double>, Imc<double>> loop(zero_slope<double>(), pid, units::rad_per_s(ceiling));
  using In = BoostLoop<ZeroSlopeSetpoint<double>, Imc<double>>::input;
  auto in = [](double p_ref, double p) {
    In x{};
    x.request = {units::kPa(p_ref / 1e3), units::kg_per_s(0.1), units::kPa(100.0), units::kelvin(298.0)};
    x.boost_pressure = units::kPa(p / 1e3);
    x.turbo_speed = units::rad_per_s(0.0);
    return x;
  };
  for (int k = 0; k < 200; ++k) CHECK(loop.step(in(270e3, 200e3)).turbo_speed_reference.value() == ceiling);
  // told what was applied (ceiling - ff < 0), the integrator is back-calculated below it, not
  // wound up to the +4000 of its own limit
  CHECK(loop.correction().integrator() <= ceiling - zero_slope_speed(270e3, 100e3, 298.0));
  const auto y = loop.step(in(200e3, 200e3));
  CHECK(y.turbo_speed_reference.value() < ceiling);
}

namespace {
// The rise phase in the outer loop: the zero-slope set point, an IMC PI F_boost (Kp 0.05 rad/s
// per Pa, Ti 0.5 s, 10 ms) with K_p = 20 Pa per rad/s, T_h = 50 ms, a 10 kPa threshold, 5 samples.
using RiseFBoost = WithRisePhase<Imc<double>>;
using RiseLoop = BoostLoop<ZeroSlopeSetpoint<double>, RiseFBoost>;
constexpr double rise_ts = 0.01, rise_kp = 20.0, rise_horizon = 0.05;
Imc<double> rise_pid() {
  return design_pid<double, units::si::pressure, units::si::angular_velocity>(
             {0.05, 0.5, 0.0}, PidOptions{units::seconds(rise_ts), 0.1, -4000.0, 4000.0, false, 1.0})
      .value();
}
RiseLoop rise_loop(double horizon = rise_horizon) {
  return RiseLoop(zero_slope<double>(),
                  RiseFBoost(rise_pid(), {rise_kp, units::seconds(horizon), units::kPa(10.0), units::seconds(rise_ts), 5}),
                  units::rad_per_s(ceiling));
}
RiseLoop::input rise_input(double p_ref, double p) { return loop_input<RiseLoop>(p_ref, p, 0.0, 10000.0); }
Imc<double>::input pid_input(double p_ref, double p) {
  Imc<double>::input x{};
  x.reference = units::Pressure<double>::from_value(p_ref);
  x.measurement = units::Pressure<double>::from_value(p);
  return x;
}
}  // namespace

static_assert(assert_block<RiseFBoost>() && assert_block<WithRisePhase<Imc<float>>>() &&
              assert_block<WithRisePhase<ConditionalIntegrator<float>>>());
static_assert(std::is_trivially_copyable_v<RiseController<float>>);
// boost_step's default structure: the physical set point and the IMC F_boost with the phase
static_assert(std::is_trivially_copyable_v<
              BoostController<PhysicalSetpoint<float>, WithRisePhase<Imc<float>>, EmpiricalCompensator<float>>>);

TEST_CASE("the rise phase adds e / K_p with F_boost held until the boost's rate will cover the rest",
          "[cascade][boost_loop][rise]") {
  RiseLoop loop = rise_loop();
  Imc<double> pid = rise_pid();  // F_boost stepped by hand as the phase says it is
  REQUIRE(loop.correction().has_rise_phase());
  for (int k = 0; k < 3; ++k) {  // settled at 150 kPa
    (void)loop.step(rise_input(150e3, 150e3));
    CHECK_FALSE(loop.correction().rising());
    (void)pid.step(pid_input(150e3, 150e3));
  }
  // the request steps to 190 kPa; the boost rises by 2 kPa a sample to 170 kPa at j = 10, then by
  // 4 kPa. The rate over two samples, (p_j - p_j-2) / 20 ms, is 200 kPa/s up to j = 10, 300 at
  // j = 11 and 400 from j = 12: T_h times it is 10, 15 and 20 kPa against e_j = 20, 16 and 12 kPa,
  // so the phase ends at j = 12 (a rate over one sample, 400 kPa/s at j = 11, would end it there)
  auto boost = [](int j) { return j <= 10 ? 150e3 + 2e3 * j : 170e3 + 4e3 * (j - 10); };
  const double ff = zero_slope_speed(190e3, 100e3, 298.0);
  for (int j = 0; j <= 12; ++j) {
    CAPTURE(j);
    const double p = boost(j), e = 190e3 - p;
    const auto y = loop.step(rise_input(190e3, p));
    CHECK(y.feedforward.value() == Approx(ff).epsilon(1e-12));
    if (j < 12) {
      const double held = Imc<double>::command_of(pid.step_held(pid_input(190e3, p))).value();
      CHECK(loop.correction().rising());
      CHECK(y.turbo_speed_reference.value() == Approx(ff + held + e / rise_kp).epsilon(1e-12));
      CHECK(loop.correction().inner().integrator() == 0.0);
    } else {
      const double stepped = Imc<double>::command_of(pid.step(pid_input(190e3, p))).value();
      CHECK_FALSE(loop.correction().rising());
      CHECK(y.correction.value() == Approx(stepped).epsilon(1e-12));
      CHECK(y.turbo_speed_reference.value() == Approx(ff + stepped).epsilon(1e-12));
      CHECK(loop.correction().inner().integrator() > 0.0);
    }
  }
  // the same request goes on: no new phase however far the boost falls back
  (void)loop.step(rise_input(190e3, 160e3));
  CHECK_FALSE(loop.correction().rising());
}

TEST_CASE("in the rise phase the ceiling's anti-windup does not reach F_boost", "[cascade][boost_loop][rise]") {
  RiseLoop loop = rise_loop();
  for (int k = 0; k < 3; ++k) (void)loop.step(rise_input(230e3, 230e3));
  // the request steps to 310 kPa, 80 kPa short: omega_ff 20 494 rad/s + F_boost's P 4 000 + e / K_p
  // 4 000, cut to the 18 000 rad/s ceiling
  for (int j = 0; j < 4; ++j) {
    const auto y = loop.step(rise_input(310e3, 230e3 + 1e3 * j));
    CHECK(loop.correction().rising());
    CHECK(y.turbo_speed_reference.value() == ceiling);
    CHECK(loop.correction().inner().integrator() == 0.0);  // told the cut, it would wind down
  }
}

TEST_CASE("a boost that stops rising ends the rise phase after its minimum samples, a creeping one after its maximum", "[cascade][boost_loop][rise]") {
  RiseLoop loop = rise_loop();
  for (int k = 0; k < 3; ++k) (void)loop.step(rise_input(150e3, 150e3));
  // the boost stays at 150 kPa: the phase's samples 1 to 5 hold, the sixth ends it
  for (int j = 0; j < 5; ++j) {
    (void)loop.step(rise_input(190e3, 150e3));
    CHECK(loop.correction().rising());
  }
  (void)loop.step(rise_input(190e3, 150e3));
  CHECK_FALSE(loop.correction().rising());
  // a boost that creeps (10 Pa a sample, 1 kPa/s: T_h times it 50 Pa, e about 40 kPa) ends it only
  // by the phase's length: 20 samples here
  RiseLoop creeping(zero_slope<double>(),
                    RiseFBoost(rise_pid(), {rise_kp, units::seconds(rise_horizon), units::kPa(10.0), units::seconds(rise_ts), 5, 20}),
                    units::rad_per_s(ceiling));
  for (int k = 0; k < 3; ++k) (void)creeping.step(rise_input(150e3, 150e3));
  for (int j = 0; j < 20; ++j) {
    (void)creeping.step(rise_input(190e3, 150e3 + 10.0 * j));
    CHECK(creeping.correction().rising());
  }
  (void)creeping.step(rise_input(190e3, 150e3 + 200.0));
  CHECK_FALSE(creeping.correction().rising());
}

TEST_CASE("only a rising request above the threshold starts the rise phase, and a bad sample ends it",
          "[cascade][boost_loop][rise]") {
  RiseLoop loop = rise_loop();
  auto rising_after = [&](double p_ref, double p) {
    (void)loop.step(rise_input(p_ref, p));
    return loop.correction().rising();
  };
  (void)loop.step(rise_input(150e3, 150e3));
  CHECK_FALSE(rising_after(158e3, 150e3));  // 8 kPa above: below the threshold
  CHECK_FALSE(rising_after(158e3, 140e3));  // 18 kPa above, the request unchanged
  CHECK_FALSE(rising_after(150e3, 130e3));  // 20 kPa above, the request falling
  CHECK(rising_after(175e3, 140e3));        // 35 kPa above, rising
  // a non-finite boost pressure ends it: F_boost's own output, which holds on it, without the
  // phase's term
  Imc<double> inner = loop.correction().inner();
  const auto y = loop.step(rise_input(175e3, NAN));
  CHECK_FALSE(loop.correction().rising());
  CHECK(y.correction.value() == Imc<double>::command_of(inner.step(pid_input(175e3, NAN))).value());
  CHECK(std::abs(y.correction.value()) < 2000.0);
  // a request step on a bad sample starts the phase at the next good one
  (void)loop.step(rise_input(190e3, NAN));
  CHECK(rising_after(190e3, 140e3));
  loop.reset_correction();  // as the controller does while the servo searches
  CHECK_FALSE(loop.correction().rising());
  // with a horizon of 0 there is none: F_boost alone, to the bit
  RiseLoop none = rise_loop(0.0);
  using PlainLoop = BoostLoop<ZeroSlopeSetpoint<double>, Imc<double>>;
  PlainLoop plain(zero_slope<double>(), rise_pid(), units::rad_per_s(ceiling));
  CHECK_FALSE(none.correction().has_rise_phase());
  for (auto [p_ref, p] : {std::pair{150e3, 150e3}, {190e3, 150e3}, {190e3, 160e3}, {190e3, 175e3}}) {
    const double w = none.step(rise_input(p_ref, p)).turbo_speed_reference.value();
    CHECK_FALSE(none.correction().rising());
    CHECK(w == plain.step(loop_input<PlainLoop>(p_ref, p, 0.0, 10000.0)).turbo_speed_reference.value());
  }
}

TEMPLATE_TEST_CASE("until the servo has found its stops the loops wait at the open wastegate, then run every tenth step",
                   "[cascade][boost_controller]", float, double) {
  auto c = thesis_controller<TestType>();
  WastegateServo<TestType> alone = c.servo();  // the same servo, stepped on its own
  plant::ElectricActuator actuator;
  long k = 0;
  for (; k < 10000 && c.servo().mode() == ServoMode::searching; ++k) {
    const double raw = actuator.sensor();
    const auto y = c.step(signals<TestType>(180e3, 120e3, 8000.0, raw));
    const auto a = alone.step({units::Ratio<TestType>::from_value(TestType(1)), TestType(raw)});
    if (a.mode == ServoMode::searching) REQUIRE(y.duty == a.duty);  // the controller is its servo while it searches
    CHECK(y.turbo_speed_correction.value() == TestType(0));
    actuator.step(static_cast<double>(y.duty), 1e-3);
  }
  REQUIRE(c.servo().mode() == ServoMode::running);
  int ran = 0;
  for (int j = 0; j < 100; ++j) {
    const double raw = actuator.sensor();
    const auto y = c.step(signals<TestType>(180e3, 170e3, 12000.0, raw));
    ran += c.slow_loops_ran();
    CHECK(y.servo_mode == ServoMode::running);
    actuator.step(static_cast<double>(y.duty), 1e-3);
  }
  CHECK(ran == 10);
}

TEMPLATE_TEST_CASE("f_turb^-1 runs at the achievable air flow by default, at the request or the air-mass meter's flow when chosen",
                   "[cascade][boost_controller][air_flow]", float, double) {
  using T = TestType;
  using Requested = BoostController<ZeroSlopeSetpoint<T>, ConditionalIntegrator<T>, EmpiricalCompensator<T>, WastegateServo<T>, 10,
                                    EcuSignals<T>, SpeedLoopStructure::reference_feedforward, CompensatorAirFlow::requested>;
  using Measured = BoostController<ZeroSlopeSetpoint<T>, ConditionalIntegrator<T>, EmpiricalCompensator<T>, WastegateServo<T>, 10,
                                   EcuSignals<T>, SpeedLoopStructure::reference_feedforward, CompensatorAirFlow::measured>;
  static_assert(ThesisController<T>::compensator_air_flow == CompensatorAirFlow::achievable);
  BoostTuning tuning;
  tuning.speed_ceiling = units::rad_per_s(ceiling);
  const auto comp = design_empirical_compensator<T>(test::empirical_compensator).value();
  auto achievable = thesis_controller<T>();
  auto requested = design_boost_controller<Requested>(zero_slope<T>(), comp, plant_models, tuning).value().controller;
  auto measured = design_boost_controller<Measured>(zero_slope<T>(), comp, plant_models, tuning).value().controller;

  // three different flows: the request at the requested boost, the achievable one, and the
  // meter's surging 12.5 % above the achievable one
  constexpr double request = 0.10, held = 0.08, surge = 0.09;
  auto with_flows = [](EcuSignals<T> s) {
    s.air_flow_request = units::MassFlow<T>::from_value(T(request));
    s.air_flow_achievable = units::MassFlow<T>::from_value(T(held));
    s.air_flow = units::MassFlow<T>::from_value(T(surge));
    return s;
  };
  auto run = [&](auto& c) {
    plant::ElectricActuator actuator;
    start(c, actuator);
    typename std::remove_cvref_t<decltype(c)>::output y{};
    for (int j = 0; j < 25; ++j) {
      y = c.step(with_flows(signals<T>(180e3, 175e3, 12500.0, actuator.sensor())));
      actuator.step(static_cast<double>(y.duty), 1e-3);
    }
    return y;
  };
  auto at = [](double m) {
    auto s = signals<T>(180e3, 175e3, 12500.0, 0.5);
    return CompensatorInput<T>{units::MassFlow<T>::from_value(T(m)), s.fuel_flow, s.ambient_pressure, s.ambient_temperature};
  };
  const T tol = std::is_same_v<T, float> ? T(2e-3) : T(1e-9);
  // f_turb of the commanded position is the speed F_speed asked for (or, at a stop, the stop's
  // speed), at the chosen flow only
  auto check = [&](auto& c, double chosen, double other, double third) {
    const auto y = run(c);
    const auto& f_turb = c.speed_loop().compensator();
    INFO("saturation " << static_cast<int>(y.saturation));  // at a stop, virtual_speed is f_turb of the stop
    const T v = y.virtual_speed.value();
    CHECK(f_turb.speed(y.wastegate_request, at(chosen)).value() == Approx(v).epsilon(tol));
    CHECK(std::abs(f_turb.speed(y.wastegate_request, at(other)).value() - v) > T(0.01) * v);
    CHECK(std::abs(f_turb.speed(y.wastegate_request, at(third)).value() - v) > T(0.01) * v);
  };
  check(achievable, held, request, surge);
  check(requested, request, held, surge);
  check(measured, surge, held, request);
  // the three flows equal: every choice commands the same
  auto same = [&](auto c) {
    plant::ElectricActuator actuator;
    start(c, actuator);
    T u = 0;
    for (int j = 0; j < 25; ++j) {
      const auto y = c.step(signals<T>(180e3, 175e3, 12500.0, actuator.sensor()));
      u = y.wastegate_request.value();
      actuator.step(static_cast<double>(y.duty), 1e-3);
    }
    return u;
  };
  const T u = same(thesis_controller<T>());
  CHECK(u == same(design_boost_controller<Requested>(zero_slope<T>(), comp, plant_models, tuning).value().controller));
  CHECK(u == same(design_boost_controller<Measured>(zero_slope<T>(), comp, plant_models, tuning).value().controller));
}

TEMPLATE_TEST_CASE("f1 reads the air flow at the requested boost, not the achievable one", "[cascade][boost_controller][air_flow]",
                   float, double) {
  using T = TestType;
  auto c = physical_controller<T>();
  plant::ElectricActuator actuator;
  start(c, actuator);
  auto s = signals<T>(180e3, 150e3, 12500.0, actuator.sensor());
  s.air_flow_request = units::MassFlow<T>::from_value(T(0.16));
  s.air_flow_achievable = units::MassFlow<T>::from_value(T(0.08));
  s.air_flow = units::MassFlow<T>::from_value(T(0.09));
  typename PhysicalController<T>::output y{};
  bool ran = false;  // the step on which f1 runs
  for (int j = 0; j < 10 && !ran; ++j) {
    y = c.step(s);
    ran = c.slow_loops_ran();
  }
  REQUIRE(ran);
  const double ff = static_cast<double>(y.turbo_speed_feedforward.value());
  CHECK(ff == Approx(physical_speed(180e3, 0.16)).epsilon(std::is_same_v<T, float> ? 1e-5 : 1e-12));
  CHECK(std::abs(ff - physical_speed(180e3, 0.08)) > 0.03 * ff);  // 8 527 against 8 081 rad/s
}

namespace {
// Hostile and random signals into a started controller: no allocation, every output in its limits.
template <class C>
void hostile_run(C c) {
  using T = typename C::scalar;
  plant::ElectricActuator actuator;
  start(c, actuator);
  const auto hostile = test::hostile_values<T>();
  const auto random = test::uniform_sequence(4000, -2.0, 3.0, 11);
  test::AllocationGuard guard;
  bool in_limits = true;
  for (std::size_t k = 0; k < random.size(); ++k) {
    auto s = signals<T>(100e3 + 1e5 * random[k], 1e5 * (1 + random[(k + 1) % random.size()]), 1e4 * random[(k + 2) % random.size()],
                        0.5 + 0.3 * random[(k + 3) % random.size()]);
    const T h = hostile[(k / 8) % hostile.size()];  // every signal meets every hostile value
    switch (k % 8) {
      case 0: s.boost_pressure = units::Pressure<T>::from_value(h); break;
      case 1: s.turbo_speed = units::AngularVelocity<T>::from_value(h); break;
      case 2: s.air_flow = units::MassFlow<T>::from_value(h); break;
      case 5: s.air_flow_request = units::MassFlow<T>::from_value(h); break;
      case 6: s.air_flow_achievable = units::MassFlow<T>::from_value(h); break;
      case 3: s.wastegate_raw_position = h; break;
      case 4: s.boost_pressure_request = units::Pressure<T>::from_value(h); break;
      default: s.ambient_temperature = units::Temperature<T>::from_value(h); break;
    }
    const auto y = c.step(s);
    const T w = y.turbo_speed_reference.value(), u = y.wastegate_request.value();
    in_limits = in_limits && std::isfinite(y.duty) && y.duty >= T(0) && y.duty <= T(1) && std::isfinite(u) && u >= T(0) &&
                u <= T(1) && std::isfinite(w) && w >= T(0) && w <= T(ceiling);
  }
  CHECK(guard.allocations() == 0);
  CHECK(in_limits);
}
}  // namespace

TEMPLATE_TEST_CASE("the composed controller steps without allocating and stays in its limits for any input",
                   "[cascade][boost_controller][hostile][alloc]", float, double) {
  using T = TestType;
  // the thesis' cascade, and the same with the rise phase around its F_boost
  SECTION("without the rise phase") { hostile_run(thesis_controller<T>()); }
  SECTION("with the rise phase") { hostile_run(rise_controller<T>()); }
  SECTION("with the rise phase around an IMC F_boost") { hostile_run(rise_controller<T, Imc<T>>()); }
}

TEST_CASE("design_boost_controller derives every gain by the IMC rules and names bad models", "[cascade][design]") {
  using C = BoostController<ZeroSlopeSetpoint<double>, Imc<double>, EmpiricalCompensator<double>>;
  const auto comp = design_empirical_compensator<double>(test::empirical_compensator).value();
  BoostPlantModels m{{-5e4, 0.5, 0.02}, {15.0, 0.1, 0.0}, motor};
  BoostTuning t;
  t.speed_ceiling = units::rad_per_s(ceiling);
  const auto d = design_boost_controller<C>(zero_slope<double>(), comp, m, t).value();
  // (4.42) for T = 0.5 s and the delay L = L_t + T_servo + N Ts / 2 the design reports
  const double L = d.speed_delay, T = 0.5, Tc = 0.1;
  CHECK(L == Approx(0.02 + d.servo_lag + 0.005));
  CHECK(d.servo_lag > motor.delay.value());
  CHECK(d.speed.Kp == Approx((T + L / 2) / (Tc + L)));
  CHECK(d.speed.Ti == Approx(T + L / 2));
  CHECK(d.speed.Td == Approx(T * L / (2 * T + L)));
  static_assert(C::speed_loop_type::structure == SpeedLoopStructure::reference_feedforward);  // the default
  // (4.24)-(4.25) with S = 1 / (Tc_speed s + 1), G = 15 / (0.1 s + 1), Tc_boost = 0.6 s
  REQUIRE(d.boost_imc);
  CHECK(d.boost_imc->Kp == Approx((0.1 + 0.1) / (15.0 * 0.6)));
  CHECK(d.boost_imc->Ti == Approx(0.2));
  CHECK(d.boost_imc->Td == Approx(0.1 * 0.1 / 0.2));
  // the conditional integrator: K_I = 1 / (K_p Tc_boost)
  using CI = BoostController<ZeroSlopeSetpoint<double>, ConditionalIntegrator<double>, EmpiricalCompensator<double>>;
  const auto di = design_boost_controller<CI>(zero_slope<double>(), comp, m, t).value();
  CHECK(di.boost_integral_gain == Approx(1.0 / (15.0 * 0.6)));
  CHECK_FALSE(di.boost_imc);

  auto bad = [&](auto change, const char* says) {
    BoostPlantModels mm = m;
    BoostTuning tt = t;
    change(mm, tt);
    const auto r = design_boost_controller<C>(zero_slope<double>(), comp, mm, tt);
    REQUIRE_FALSE(r);
    CHECK_THAT(r.error().message, Catch::Contains(says));
  };
  bad([](BoostPlantModels&, BoostTuning& x) { x.speed_ceiling = units::rad_per_s(0.0); }, "speed ceiling must be positive");
  bad([](BoostPlantModels& x, BoostTuning&) { x.boost.K = -1.0; }, "boost gain K_p");
  bad([](BoostPlantModels& x, BoostTuning&) { x.speed.T = NAN; }, "speed time constant T_t is not finite");
  bad([](BoostPlantModels&, BoostTuning& x) { x.speed_time_constant = units::seconds(0.0); }, "closed-loop time constant Tc must be positive");
  bad([](BoostPlantModels&, BoostTuning& x) { x.correction_limit = 2.0; }, "correction limit");
  bad([](BoostPlantModels& x, BoostTuning&) { x.actuator.gain = 0.0; }, "motor gain K must be positive");

  // the rise phase: none for a plain F_boost; around one, K_p from the boost model, the tuning's
  // horizon and threshold, the slow period
  CHECK(d.rise.horizon.value() == 0.0);
  using CR = BoostController<ZeroSlopeSetpoint<double>, WithRisePhase<Imc<double>>, EmpiricalCompensator<double>>;
  BoostTuning tr = t;
  tr.rise_horizon = units::ms(60.0);
  tr.rise_threshold = units::kPa(12.0);
  const auto dr = design_boost_controller<CR>(zero_slope<double>(), comp, m, tr).value();
  CHECK(dr.controller.boost_loop().correction().has_rise_phase());
  CHECK(dr.rise.boost_gain == 15.0);
  CHECK(dr.rise.horizon.value() == Approx(0.06));
  CHECK(dr.rise.threshold.value() == Approx(12e3));
  CHECK(dr.rise.sample_time.value() == Approx(0.01));
  REQUIRE(dr.boost_imc);  // F_boost inside it designed as without it
  CHECK(dr.boost_imc->Kp == Approx(d.boost_imc->Kp));
  // rise_phase_tuning(): (4.25) with Tc_boost = 0.45 s, everything else BoostTuning's
  BoostTuning tp = rise_phase_tuning();
  CHECK(tp.boost_time_constant.value() == Approx(0.45));
  CHECK(tp.speed_time_constant.value() == t.speed_time_constant.value());
  CHECK(tp.rise_horizon.value() == t.rise_horizon.value());
  CHECK(tp.inner_band.value() == t.inner_band.value());
  tp.speed_ceiling = t.speed_ceiling;
  const auto dp = design_boost_controller<CR>(zero_slope<double>(), comp, m, tp).value();
  REQUIRE(dp.boost_imc);
  CHECK(dp.boost_imc->Kp == Approx((0.1 + 0.1) / (15.0 * 0.45)));
  CHECK(dp.boost_imc->Ti == Approx(0.2));
  for (auto [horizon, threshold, says] : {std::tuple{-0.01, 10e3, "rise horizon must be a positive time"},
                                          {0.0, 10e3, "rise horizon must be a positive time"},
                                          {0.05, 0.0, "rise threshold must be a positive pressure"}}) {
    BoostTuning tt = t;
    tt.rise_horizon = units::seconds(horizon);
    tt.rise_threshold = units::Pressure<double>::from_value(threshold);
    const auto r = design_boost_controller<CR>(zero_slope<double>(), comp, m, tt);
    REQUIRE_FALSE(r);
    CHECK_THAT(r.error().message, Catch::Contains(says));
  }
}

TEST_CASE("the baseline is its table plus a PID on boost with a clamped integrator", "[cascade][baseline]") {
  // table: 0.3 at every speed for 150 kPa, 0.1 for 200 kPa
  auto table = make_table2d<double, 2, 2>({100.0, 600.0}, {150e3, 200e3}, {{{0.3, 0.1}, {0.3, 0.1}}}).value();
  const TwoTimeConstants path{-5e5, 0.4, 0.1};  // opening lowers the boost
  using B = BaselineController<double, 2, 2>;
  BaselineTuning t;
  const auto d = design_baseline_controller<B>(table, path, motor, t).value();
  // (4.24)-(4.25) on the path: Kp = (T1 + T2) / (K Tc) < 0, Ti = T1 + T2, Td = T1 T2 / (T1 + T2)
  CHECK(d.pid.Kp == Approx(0.5 / (-5e5 * 0.3)));
  CHECK(d.pid.Ti == Approx(0.5));
  CHECK(d.pid.Td == Approx(0.04 / 0.5));
  BaselineBoostLoop<double, 2, 2> loop = d.controller.loop();
  using In = BaselineBoostLoop<double, 2, 2>::input;
  // at the request: the table's value
  CHECK(loop.step(In{units::kPa(175.0), units::kPa(175.0), units::rad_per_s(300.0)}).position.value() == Approx(0.2));
  // a persistent shortfall: the trim closes the wastegate, its integrator no further than the clamp
  double trim = 0;
  for (int k = 0; k < 2000; ++k) trim = loop.step(In{units::kPa(175.0), units::kPa(150.0), units::rad_per_s(300.0)}).trim.value();
  CHECK(trim == Approx(-t.trim_limit));
  // the integrator is held where P + I is at the clamp (back-calculation), inside [-a, a]
  CHECK(loop.pid().integrator() == Approx(-t.trim_limit - d.pid.Kp * 25e3));
  CHECK(loop.pid().integrator() >= -t.trim_limit);
  auto r = design_baseline_controller<B>(table, path, motor, BaselineTuning{units::ms(1.0), units::ms(300.0), 0.0});
  REQUIRE_FALSE(r);
  CHECK_THAT(r.error().message, Catch::Contains("trim limit"));
}

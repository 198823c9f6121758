#include "spool/control/speed_controller.hpp"
#include "spool/compensator/empirical_compensator.hpp"
#include "spool/compensator/physical_compensator.hpp"

#include "compensator/test_compensators.hpp"
#include "reference/compensator_reference.hpp"
#include "support/allocation_guard.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

using namespace spool;
using namespace spool::units;
namespace ref = spool::reference;

static_assert(assert_block<SpeedController<EmpiricalCompensator<float>>>());
static_assert(assert_block<SpeedController<PhysicalCompensator<double>>>());
static_assert(assert_block<SpeedController<EmpiricalCompensator<float>, SpeedLoopStructure::reference_feedforward>>());

namespace {
const EmpiricalCompensatorParameters empirical = test::empirical_compensator;
auto physical() { return test::physical_compensator(); }
template <class C>
C make() {
  if constexpr (std::is_same_v<C, EmpiricalCompensator<typename C::scalar>>)
    return *design_empirical_compensator<typename C::scalar>(empirical);
  else
    return *design_physical_compensator<typename C::scalar>(physical());
}

constexpr double Ts = 0.01, T_plant = 0.25, lambda = 0.1;
const PidParameters pi_params{T_plant / lambda, T_plant, 0.0};  // IMC PI for 1/(sT + 1) (4.40)-(4.44), no delay
const PidOptions pid_options{seconds(Ts), 0.1, 0.0, 30000.0, false, 1.0};

// The plant: turbo speed lags f_turb(u) with time constant T (4.37), zero-order hold
struct Plant {
  double a = std::exp(-Ts / T_plant), w = 0;
  template <class C>
  double step(const C& c, double u, const CompensatorInput<typename C::scalar>& op) {
    w = a * w + (1 - a) * static_cast<double>(c.speed(ratio(static_cast<typename C::scalar>(u)), op).value());
    return w;
  }
};
}  // namespace

namespace {
/// Runs the speed loop through an exact compensator on the first-order plant, beside the same
/// loop written out on the virtual signal only: PI (4.46) on 1/(sT + 1) under ZOH, and with the
/// reference fed forward the integrator moved by each change of the reference. Returns the
/// worst relative deviation; `step_fraction` of the range above the middle is the step.
template <class Ctrl, class C>
double deviation_from_hand_loop(Ctrl& ctrl, const C& comp, bool feedforward, double step_fraction, double& final_speed, double& target) {
  const CompensatorInput<double> op{kg_per_s(0.1), kg_per_s(0.1 / 14.7), Pa(ref::compensator_p_amb), kelvin(ref::compensator_t_amb)};
  const auto range = comp.range(op);
  const double w0 = 0.5 * (range.open.value() + range.closed.value()), w1 = w0 + step_fraction * (range.closed.value() - w0);
  Plant plant;
  plant.w = w0;
  ctrl.reset(comp.inverse(rad_per_s(w0), op).position, op);
  double ref_w = w0, ref_i = w0, r_prev = w0, worst = 0;
  const double kp = pi_params.Kp, ki = pi_params.Kp * Ts / pi_params.Ti;
  for (int k = 0; k < 300; ++k) {
    const double r = k < 10 ? w0 : w1;
    const auto out = ctrl.step({rad_per_s(r), rad_per_s(plant.w), op});
    REQUIRE(out.saturation == CompensatorSaturation::none);
    if (feedforward) ref_i += r - r_prev;
    r_prev = r;
    const double e = r - ref_w;
    ref_i += ki * e;
    const double v = kp * e + ref_i;
    ref_w = plant.a * ref_w + (1 - plant.a) * v;
    plant.step(comp, out.position.value(), op);
    worst = std::max(worst, std::abs(plant.w - ref_w) / w0);
  }
  final_speed = plant.w;
  target = w1;
  return worst;
}
}  // namespace

TEMPLATE_TEST_CASE("through an exact compensator the speed loop is the linear loop of the virtual signal",
                   "[control][speed_controller]", EmpiricalCompensator<double>, PhysicalCompensator<double>) {
  const TestType comp = make<TestType>();
  auto ctrl = design_speed_controller(pi_params, pid_options, comp);
  REQUIRE(ctrl);
  double w = 0, w1 = 0;
  const double worst = deviation_from_hand_loop(*ctrl, comp, false, 0.2, w, w1);
  INFO("worst relative deviation from the linear loop " << worst);
  CHECK(worst < 1e-9);
  CHECK(w == Approx(w1).epsilon(1e-6));  // no static error
}

TEST_CASE("anti-windup through f_turb: the wastegate leaves the closed stop as soon as the request falls",
          "[control][speed_controller]") {
  const auto comp = make<EmpiricalCompensator<double>>();
  const CompensatorInput<double> op{kg_per_s(0.1), kg_per_s(0.0), Pa(1e5), kelvin(298.0)};
  const double w_closed = comp.range(op).closed.value();
  // the same PI: once through the compensator's anti-windup, once limited only by its own wide
  // output limits (a PID that does not know the compensator's range at this air flow)
  auto with = *design_speed_controller(pi_params, pid_options, comp);
  PidOptions wide = pid_options;
  wide.output_max = 1e5;
  auto without = *design_pid<double, si::angular_velocity>(pi_params, wide);
  Plant p1, p2;
  p1.w = p2.w = 0.8 * w_closed;
  int left_with = -1, left_without = -1;
  for (int k = 0; k < 600; ++k) {
    const double r = k < 300 ? 1.3 * w_closed : 0.7 * w_closed;  // unreachable for 3 s, then reachable
    const auto o1 = with.step({rad_per_s(r), rad_per_s(p1.w), op});
    const auto v2 = without.step({rad_per_s(r), rad_per_s(p2.w)});
    const double u2 = comp.inverse(v2.u, op).position.value();
    p1.step(comp, o1.position.value(), op);
    p2.step(comp, u2, op);
    if (k >= 300 && left_with < 0 && o1.position.value() > 0) left_with = k - 300;
    if (k >= 300 && left_without < 0 && u2 > 0) left_without = k - 300;
    if (k == 299) {
      CHECK(o1.position.value() == 0.0);
      CHECK(o1.saturation == CompensatorSaturation::closed);
      CHECK(with.pid().integrator() <= w_closed * (1 + 1e-12));
    }
  }
  INFO("samples to leave the stop: with " << left_with << ", without " << left_without);
  CHECK(left_with == 0);
  CHECK((left_without < 0 || left_without > 10));
  CHECK(p1.w == Approx(0.7 * w_closed).epsilon(1e-4));
}

TEMPLATE_TEST_CASE("with the reference fed forward, the loop of the virtual signal is u~ = N_ref + PI(e)",
                   "[control][speed_controller]", EmpiricalCompensator<double>, PhysicalCompensator<double>) {
  const TestType comp = make<TestType>();
  auto ctrl = design_speed_controller<SpeedLoopStructure::reference_feedforward>(pi_params, pid_options, comp);
  REQUIRE(ctrl);
  double w = 0, w1 = 0;
  const double worst = deviation_from_hand_loop(*ctrl, comp, true, 0.1, w, w1);
  INFO("worst relative deviation from u~ = N_ref + PI(e) " << worst);
  CHECK(worst < 1e-9);
  CHECK(w == Approx(w1).epsilon(1e-6));
  // and the feedback loop is not it: it departs from the hand loop with the feedforward
  auto feedback = design_speed_controller(pi_params, pid_options, comp);
  CHECK(deviation_from_hand_loop(*feedback, comp, true, 0.1, w, w1) > 1e-3);
}

TEST_CASE("with the reference fed forward, reset() adds the first reference whole and an out-of-range reference is clamped",
          "[control][speed_controller]") {
  const auto comp = make<EmpiricalCompensator<double>>();
  const CompensatorInput<double> op{kg_per_s(0.1), kg_per_s(0.0), Pa(1e5), kelvin(298.0)};
  const auto range = comp.range(op);
  const double w0 = 0.5 * (range.open.value() + range.closed.value()), y = 0.999 * w0;
  const double kp = pi_params.Kp, ki = pi_params.Kp * Ts / pi_params.Ti;
  auto ctrl = *design_speed_controller<SpeedLoopStructure::reference_feedforward>(pi_params, pid_options, comp);
  ctrl.reset();  // the integrator at 0: the first step is N_ref + Kp e + ki e
  const auto first = ctrl.step({rad_per_s(w0), rad_per_s(y), op});
  REQUIRE(first.saturation == CompensatorSaturation::none);
  CHECK(first.virtual_speed.value() == Approx(w0 + kp * (w0 - y) + ki * (w0 - y)).epsilon(1e-12));
  CHECK(ctrl.pid().integrator() == Approx(w0 + ki * (w0 - y)).epsilon(1e-12));
  // at the closed stop (the steps hold), a reference far above the PID's range (30000 rad/s)
  // counts as 30000, so the way back takes off what was added
  const double w_closed = range.closed.value(), r1 = 1.02 * w_closed;
  REQUIRE(r1 < pid_options.output_max);
  ctrl.reset(comp.inverse(rad_per_s(w0), op).position, op);
  (void)ctrl.step({rad_per_s(w0), rad_per_s(w0), op});  // primes at w0, no error: I = w0
  REQUIRE(ctrl.step({rad_per_s(r1), rad_per_s(w0), op}).saturation == CompensatorSaturation::closed);
  CHECK(ctrl.pid().integrator() == Approx(r1 + ki * (r1 - w0)).epsilon(1e-12));
  (void)ctrl.step({rad_per_s(1e9), rad_per_s(w0), op});
  CHECK(ctrl.pid().integrator() == Approx(pid_options.output_max));  // the integrator's own limit
  (void)ctrl.step({rad_per_s(r1), rad_per_s(w0), op});
  // r1 again: the integral of the one error sample went to the limit, the feedforward did not
  // (without the clamp the way back would take off 1e9 and leave the integrator at 0)
  CHECK(ctrl.pid().integrator() == Approx(r1).epsilon(1e-12));
}

TEST_CASE("the reference-feedforward structure needs integral action", "[control][speed_controller]") {
  const auto comp = make<EmpiricalCompensator<double>>();
  const auto c = design_speed_controller<SpeedLoopStructure::reference_feedforward>(PidParameters{2.5, INFINITY, 0.0}, pid_options, comp);
  REQUIRE_FALSE(c);
  CHECK(c.error().code == Errc::invalid_argument);
  CHECK_THAT(c.error().message, Catch::Contains("needs integral action"));
  CHECK(design_speed_controller(PidParameters{2.5, INFINITY, 0.0}, pid_options, comp).has_value());  // the feedback loop may be a P
}

namespace {
/// The reference-feedforward loop, with the PID's own limits out of reach so that only f_turb^-1
/// saturates, started bumplessly at w0 and primed there; then 50 steps of the unreachable
/// reference r: the first moves the integrator by r - w0 and integrates (nothing was saturated
/// before it), every later one holds, and no back-calculation pulls the integrator towards the
/// stop's f_turb - P. Returns the loop and its integrator at the start.
template <class C>
auto held_at_the_stop(const C& comp, const CompensatorInput<double>& op, double w0, double r, CompensatorSaturation stop) {
  PidOptions wide = pid_options;
  wide.output_min = -1e6;
  wide.output_max = 1e6;
  auto ctrl = *design_speed_controller<SpeedLoopStructure::reference_feedforward>(pi_params, wide, comp);
  ctrl.reset(comp.inverse(rad_per_s(w0), op).position, op);
  (void)ctrl.step({rad_per_s(w0), rad_per_s(w0), op});  // primes the reference at w0, no error
  const double i0 = ctrl.pid().integrator(), ki = pi_params.Kp * Ts / pi_params.Ti;
  CHECK(i0 == Approx(w0).epsilon(1e-9));
  for (int k = 0; k < 50; ++k) {
    const auto o = ctrl.step({rad_per_s(r), rad_per_s(w0), op});
    CHECK(o.saturation == stop);
    CHECK(o.position.value() == (stop == CompensatorSaturation::closed ? 0.0 : 1.0));
    CHECK(ctrl.pid().integrator() == Approx(i0 + (r - w0) + ki * (r - w0)).epsilon(1e-12));
  }
  return std::pair{ctrl, i0};
}
}  // namespace

TEST_CASE("with the reference fed forward the integrator stands still at a stop and no back-calculation pulls it",
          "[control][speed_controller]") {
  const auto comp = make<EmpiricalCompensator<double>>();
  const CompensatorInput<double> op{kg_per_s(0.1), kg_per_s(0.0), Pa(1e5), kelvin(298.0)};
  const auto range = comp.range(op);
  const double ki = pi_params.Kp * Ts / pi_params.Ti;
  SECTION("closed, and the integrator moves again when the error turns") {
    const double w0 = 0.9 * range.closed.value(), r = 1.3 * range.closed.value();
    auto [ctrl, i0] = held_at_the_stop(comp, op, w0, r, CompensatorSaturation::closed);
    // by the new reference's change, and down
    (void)ctrl.step({rad_per_s(0.95 * w0), rad_per_s(w0), op});
    CHECK(ctrl.pid().integrator() == Approx(i0 + (0.95 * w0 - w0) + ki * (r - w0) + ki * (0.95 * w0 - w0)).epsilon(1e-12));
  }
  SECTION("open") { (void)held_at_the_stop(comp, op, 1.5 * range.open.value(), 0.3 * range.open.value(), CompensatorSaturation::open); }
}

TEMPLATE_TEST_CASE("the speed controller steps without allocating and stays within the travel for any input",
                   "[control][speed_controller][hostile]", float, double) {
  using T = TestType;
  const auto comp = *design_physical_compensator<T>(physical());
  auto feedback = *design_speed_controller(pi_params, pid_options, comp);
  auto feedforward = *design_speed_controller<SpeedLoopStructure::reference_feedforward>(pi_params, pid_options, comp);
  const T nan = std::numeric_limits<T>::quiet_NaN(), inf = std::numeric_limits<T>::infinity();
  const std::vector<T> values{nan, inf, -inf, T(0), T(-1), T(0.1), T(8000), T(1e30)};
  bool ok = true;
  std::size_t counted = 0;
  auto check = [&](auto& ctrl) {
    for (T r : values)
      for (T y : values)
        for (T m : values) {
          const auto out = ctrl.step({rad_per_s(r), rad_per_s(y), {kg_per_s(m), kg_per_s(T(0.007)), Pa(T(1e5)), kelvin(T(298))}});
          const T u = out.position.value();
          ok = ok && std::isfinite(u) && u >= T(0) && u <= T(1) && std::isfinite(out.virtual_speed.value());
        }
  };
  {
    test::AllocationGuard guard;
    check(feedback);
    check(feedforward);
    counted = guard.allocations();
  }
  CHECK(ok);
  CHECK(counted == 0);
}

#include "spool/compose/cascade.hpp"
#include "spool/compose/every.hpp"
#include "spool/control/pid.hpp"
#include "spool/servo/wastegate_servo.hpp"

#include "support/allocation_guard.hpp"

#include <catch2/catch.hpp>

#include <type_traits>

using namespace spool;

namespace {
// A block that counts its own steps and passes its reference through, scaled: the order and the
// rate of the steps are visible in its output.
template <class T>
struct Counter {
  using scalar = T;
  struct input {
    units::Ratio<T> reference;
  };
  struct output {
    units::Ratio<T> command;
    int calls;
  };
  T gain = 1;
  int calls = 0;
  output step(const input& in) noexcept { return {units::Ratio<T>::from_value(gain * in.reference.value()), ++calls}; }
  void reset() noexcept { calls = 0; }
  static constexpr auto& reference_of(input& in) noexcept { return in.reference; }
  static constexpr const auto& command_of(const output& out) noexcept { return out.command; }
};

Pid<double> proportional(double kp) {
  return design_pid<double>({kp, INFINITY, 0.0}, PidOptions{units::ms(10.0), 0.1, -1e9, 1e9, false, 1.0}).value();
}
}  // namespace

static_assert(assert_block<Cascade<Pid<float>, Pid<float>>>());
static_assert(assert_block<Every<10, Pid<double>>>());
static_assert(assert_block<Cascade<Every<10, Cascade<Pid<float>, Pid<float>>>, WastegateServo<float>>>());
static_assert(std::is_trivially_copyable_v<Cascade<Every<10, Cascade<Pid<float>, Pid<float>>>, WastegateServo<float>>>,
              "a composed controller is a plain value an ECU can copy with memcpy");
static_assert(std::is_same_v<reference_type<Cascade<Pid<float>, WastegateServo<float>>>, units::Ratio<float>>);
static_assert(std::is_same_v<command_type<Cascade<Pid<float>, WastegateServo<float>>>, float>);

TEST_CASE("in a cascade the outer command is the inner reference in the same step", "[compose][cascade]") {
  // outer: u1 = 2 (r - y1), inner: u2 = 3 (u1 - y2); the inner input's own reference is ignored
  auto c = cascade(proportional(2.0), proportional(3.0));
  using C = decltype(c);
  C::input in{};
  in.outer = {units::Ratio<double>::from_value(5.0), units::Ratio<double>::from_value(1.0)};
  in.inner = {units::Ratio<double>::from_value(-100.0), units::Ratio<double>::from_value(0.5)};
  const auto y = c.step(in);
  CHECK(y.outer.u.value() == Approx(8.0));
  CHECK(y.inner.u.value() == Approx(3.0 * (8.0 - 0.5)));
  CHECK(C::command_of(y).value() == Approx(22.5));
  CHECK(C::reference_of(in).value() == 5.0);
}

TEST_CASE("every<N> runs its block on the first step and every N-th, holding its output between", "[compose][every]") {
  auto e = every<3>(Counter<double>{2.0});
  Counter<double>::input in{units::Ratio<double>::from_value(1.0)};
  const int expected_calls[] = {1, 1, 1, 2, 2, 2, 3};
  const bool expected_ran[] = {true, false, false, true, false, false, true};
  for (int k = 0; k < 7; ++k) {
    in.reference = units::Ratio<double>::from_value(static_cast<double>(k));
    const auto y = e.step(in);
    INFO("step " << k);
    CHECK(y.calls == expected_calls[k]);
    CHECK(e.ran() == expected_ran[k]);
    // the held command is the one computed from the input of the last run: 2 * (3 * (k / 3))
    CHECK(y.command.value() == 2.0 * static_cast<double>(3 * (k / 3)));
  }
  CHECK(e.steps_to_next() == 2);
  e.reset();
  CHECK(e.held().calls == 0);
  CHECK(e.steps_to_next() == 0);
  CHECK(e.step(in).calls == 1);
}

TEST_CASE("every<N>::step_lazily makes the block's input only on the steps that run it", "[compose][every]") {
  auto lazy = every<3>(Counter<double>{2.0});
  auto eager = every<3>(Counter<double>{2.0});
  int made = 0;
  for (int k = 0; k < 7; ++k) {
    const Counter<double>::input in{units::Ratio<double>::from_value(static_cast<double>(k))};
    const auto y = lazy.step_lazily([&]() noexcept {
      ++made;
      return in;
    });
    const auto z = eager.step(in);
    INFO("step " << k);
    CHECK(made == k / 3 + 1);  // steps 0, 3 and 6
    CHECK(y.calls == z.calls);
    CHECK(y.command.value() == z.command.value());
    CHECK(lazy.ran() == eager.ran());
  }
}

TEST_CASE("a divided block inside a cascade drives the fast inner block with its held command", "[compose][every][cascade]") {
  Counter<float> slow{10.0f}, fast{1.0f};
  auto c = cascade(every<4>(slow), fast);
  decltype(c)::input in{};
  for (int k = 0; k < 8; ++k) {
    in.outer.reference = units::Ratio<float>::from_value(static_cast<float>(k));
    const auto y = c.step(in);
    CHECK(y.inner.calls == k + 1);                                    // the fast block every step
    CHECK(y.outer.calls == k / 4 + 1);                                // the slow one every fourth
    CHECK(y.inner.command.value() == 10.0f * static_cast<float>(4 * (k / 4)));  // fed the held command
  }
}

TEST_CASE("a composed step allocates nothing", "[compose][alloc]") {
  auto c = cascade(every<10>(cascade(proportional(2.0), proportional(3.0))), proportional(0.5));
  decltype(c)::input in{};
  test::AllocationGuard guard;
  double sum = 0;
  for (int k = 0; k < 1000; ++k) {
    in.outer.outer.reference = units::Ratio<double>::from_value(k % 7);
    sum += c.step(in).inner.u.value();
  }
  CHECK(guard.allocations() == 0);
  CHECK(std::isfinite(sum));
}

// Instruction counts of the composed boost controller (benchmarks/boost_controller_setup.hpp):
// every 1 ms step (`every_step`), and apart from them the steps that also run the boost and
// speed loops, one in ten (`slow_step`), on the path classes of
// benchmarks/boost_controller_inputs.hpp. In a translation unit of its own, like the engine's
// cases.
#include "icount.hpp"

#include "boost_controller_inputs.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

using namespace spool;
using spool::icount::count_selected_steps;
using spool::icount::count_steps;

/// The controller from a fixed start: reset() (which the harness calls before counting)
/// restores it, end stops known or not.
template <class T>
struct StartedController {
  using scalar = T;
  using Controller = bench::BenchBoostController<T>;
  using input = EcuSignals<T>;
  using output = typename Controller::output;
  Controller start, c;
  output step(const input& in) noexcept { return c.step(in); }
  void reset() noexcept { c = start; }
};

/// The same blocks called directly, without Cascade, Every and the signal routing of
/// BoostController::step: what the composition itself costs. The same duty and position
/// request, to the bit, on every input (checked before counting).
template <class T>
struct HandComposed {
  using scalar = T;
  using Controller = bench::BenchBoostController<T>;
  using input = EcuSignals<T>;
  using output = typename Controller::output;
  Controller start;
  typename Controller::boost_loop_type boost;
  typename Controller::speed_loop_type speed;
  typename Controller::servo_type servo;
  std::uint32_t phase = 0;
  T last_position = 1;  ///< what F_boost sees: u_wg of the last step, 1 (open) while the servo is not running
  typename Controller::boost_loop_type::output boost_out{};  ///< held between the slow loops' runs
  typename Controller::speed_loop_type::output speed_out{};

  explicit HandComposed(const Controller& c) : start(c) { reset(); }
  output step(const input& s) noexcept {
    const CompensatorInput<T> op{s.air_flow, s.fuel_flow, s.ambient_pressure, s.ambient_temperature};
    if (servo.mode() != ServoMode::running) {
      speed.reset(units::Ratio<T>::from_value(T(1)), op);
      boost.reset_correction();
      last_position = T(1);
    }
    if (phase == 0) {
      const auto b = boost.step({{s.boost_pressure_request, s.air_flow_request, s.ambient_pressure, s.ambient_temperature},
                                 s.boost_pressure, units::Ratio<T>::from_value(last_position), s.turbo_speed});
      speed_out = speed.step({b.turbo_speed_reference, s.turbo_speed, op});
      boost_out = b;
    }
    phase = phase + 1 == Controller::slow_divider ? 0 : phase + 1;
    last_position = speed_out.position.value();
    const auto y = servo.step({speed_out.position, s.wastegate_raw_position});
    return {y.duty,          speed_out.position,         boost_out.turbo_speed_reference, boost_out.feedforward,
            boost_out.correction, speed_out.virtual_speed, speed_out.saturation,          boost_out.at_ceiling,
            y.mode,          y.status};
  }
  void reset() noexcept {
    boost = start.boost_loop();
    speed = start.speed_loop();
    servo = start.servo();
    phase = 0;
    last_position = T(1);
    boost_out = {};
    speed_out = {};
  }
};

template <class T>
void count_class(const std::string& name, const bench::BenchBoostController<T>& start, const std::vector<EcuSignals<T>>& inputs) {
  StartedController<T> block{start, start};
  HandComposed<T> hand(start);
  std::vector<bool> slow;  // which steps ran the slow loops: the ones slow_step counts
  for (const auto& in : inputs) {
    const auto a = block.step(in);
    const auto b = hand.step(in);
    slow.push_back(block.c.slow_loops_ran());
    if (std::memcmp(&a.duty, &b.duty, sizeof(T)) != 0 || std::memcmp(&a.wastegate_request, &b.wastegate_request, sizeof(T)) != 0) {
      std::fprintf(stderr, "icount: %s: the hand-composed controller differs from the composed one\n", name.c_str());
      std::exit(1);
    }
  }
  block.reset();
  hand.reset();
  count_steps(name + "/every_step", block, inputs);
  count_selected_steps(name + "/slow_step", block, inputs, slow);
  count_steps(name + "/every_step/hand-composed", hand, inputs);
  count_selected_steps(name + "/slow_step/hand-composed", hand, inputs, slow);
}

template <class T>
void boost_controller_cases(const std::string& scalar_name) {
  const std::string base = "boost_controller/" + scalar_name;
  const auto running = bench::make_boost_controller<T>();
  count_class(base + "/closed_loop", running, bench::closed_loop_inputs<T>(running));
  count_class(base + "/saturated", running, bench::saturated_inputs<T>());
  count_class(base + "/nonfinite", running, bench::nonfinite_inputs<T>());
  count_class(base + "/searching", bench::searching_controller(running), bench::search_inputs<T>());
}

}  // namespace

void boost_controller_cases() {
  boost_controller_cases<float>("float");
  boost_controller_cases<double>("double");
}

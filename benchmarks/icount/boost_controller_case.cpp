// Instruction counts of the composed boost controller (benchmarks/boost_controller_setup.hpp):
// every 1 ms step (`every_step`), and apart from them the steps that also run the boost and
// speed loops, one in ten (`slow_step`), on the path classes of
// benchmarks/boost_controller_inputs.hpp. In a translation unit of its own, like the engine's
// cases. Beside each, the same controller composed by hand from the same blocks
// (`/hand-composed`) and, in float, written by hand in C (`/c-reference`,
// benchmarks/c_reference/boost_controller.c): what the composition costs, and what the whole
// of the C++ costs against the plain C of the same arithmetic. And boost_step's default structure,
// with the rise phase around its IMC F_boost (`boost_controller_rise_phase/`), on the closed-loop
// class, where the phase acts, and the non-finite one.
#include "icount.hpp"

#include "boost_controller_inputs.hpp"
#include "c_reference/from_controller.hpp"
#include "spool/detail/flatten.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace {

using namespace spool;
using spool::icount::count_selected_steps;
using spool::icount::count_steps;

/// The controller from a fixed start: reset() (which the harness calls before counting)
/// restores it, end stops known or not.
template <class T, class Controller_ = bench::BenchBoostController<T>>
struct StartedController {
  using scalar = T;
  using Controller = Controller_;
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
  // flattened as BoostController::step is (spool/detail/flatten.hpp)
  SPOOL_FLATTEN output step(const input& s) noexcept {
    const CompensatorInput<T> op = Controller::compensator_input(s);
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

/// The C reference from the state `start` is in: the same coefficients, the same state
/// reached from its own reset (stops known or searching) through the same `prefix` of inputs.
struct CReference {
  using scalar = float;
  using input = spool_c_signals;
  using output = spool_c_output;
  spool_c_controller start{}, c{};
  CReference(const bench::BenchBoostController<float>& design, const std::vector<EcuSignals<float>>& prefix) {
    start.p = bench::c_reference_parameters(design);
    // the stops as make_boost_controller() gave them to the servo: raw_open() would be
    // raw_closed + 1 / (1 / (open - closed)), which is not always the same float
    spool_c_reset(&start, design.servo().mode() == ServoMode::running, float(bench::raw_closed), float(bench::raw_open));
    for (const auto& s : prefix) {
      const auto in = bench::c_reference_signals(s);
      (void)spool_c_step(&start, &in);
    }
    c = start;
  }
  output step(const input& in) noexcept { return spool_c_step(&c, &in); }
  void reset() noexcept { c = start; }
};

/// A field as bits to compare: a quantity's value, an enumeration's underlying number,
/// anything else as is.
template <class X>
auto bits_of(const X& x) {
  if constexpr (requires { x.value(); })
    return x.value();
  else if constexpr (std::is_enum_v<X>)
    return static_cast<std::underlying_type_t<X>>(x);
  else
    return x;
}

template <class A, class B>
bool same_bits(const A& a, const B& b) {
  const auto x = bits_of(a);
  const auto y = bits_of(b);
  static_assert(sizeof(x) == sizeof(y));
  return std::memcmp(&x, &y, sizeof(x)) == 0;
}

/// Every one of the ten outputs of two steps the same to the bit: the composed controller's,
/// the hand-composed one's or the C reference's.
template <class A, class B>
bool same_outputs(const A& a, const B& b) {
  return same_bits(a.duty, b.duty) && same_bits(a.wastegate_request, b.wastegate_request) &&
         same_bits(a.turbo_speed_reference, b.turbo_speed_reference) &&
         same_bits(a.turbo_speed_feedforward, b.turbo_speed_feedforward) &&
         same_bits(a.turbo_speed_correction, b.turbo_speed_correction) && same_bits(a.virtual_speed, b.virtual_speed) &&
         same_bits(a.saturation, b.saturation) && same_bits(a.at_ceiling, b.at_ceiling) &&
         same_bits(a.servo_mode, b.servo_mode) && same_bits(a.servo_status, b.servo_status);
}

/// `start` is the state the class starts from; `design`, with `prefix`, is how the C
/// reference reaches the same state (the design itself unless the class starts elsewhere).
template <class T>
void count_class(const std::string& name, const bench::BenchBoostController<T>& start, const std::vector<EcuSignals<T>>& inputs,
                 const bench::BenchBoostController<T>& design, const std::vector<EcuSignals<T>>& prefix = {}) {
  StartedController<T> block{start, start};
  HandComposed<T> hand(start);
  std::vector<bool> slow;  // which steps ran the slow loops: the ones slow_step counts
  std::vector<typename StartedController<T>::output> composed;  // what the C reference must give
  for (const auto& in : inputs) {
    const auto a = block.step(in);
    const auto b = hand.step(in);
    slow.push_back(block.c.slow_loops_ran());
    composed.push_back(a);
    if (!same_outputs(a, b)) {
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
  if constexpr (std::is_same_v<T, float>) {
    CReference c(design, prefix);
    std::vector<spool_c_signals> c_inputs;
    for (std::size_t k = 0; k < inputs.size(); ++k) {
      c_inputs.push_back(bench::c_reference_signals(inputs[k]));
      if (!same_outputs(composed[k], c.step(c_inputs.back()))) {
        std::fprintf(stderr, "icount: %s: the C reference differs from the composed controller at step %zu\n", name.c_str(), k);
        std::exit(1);
      }
    }
    c.reset();
    count_steps(name + "/every_step/c-reference", c, c_inputs);
    count_selected_steps(name + "/slow_step/c-reference", c, c_inputs, slow);
  }
}

/// The rise-phase cascade on the closed-loop class (each request step of 45 kPa starts the
/// phase) and the non-finite one; composed only, there is no hand-written copy of it.
template <class T>
void rise_phase_cases(const std::string& scalar_name) {
  const std::string base = "boost_controller_rise_phase/" + scalar_name;
  const auto running = bench::make_rise_phase_controller<T>();
  using Started = StartedController<T, bench::RisePhaseBoostController<T>>;
  for (const auto& [name, inputs] : {std::pair{base + "/closed_loop", bench::closed_loop_inputs<T>(running)},
                                     std::pair{base + "/nonfinite", bench::nonfinite_inputs<T>()}}) {
    Started block{running, running};
    std::vector<bool> slow;
    std::size_t rising = 0;  // slow steps in the phase: the class must take its path
    for (const auto& in : inputs) {
      (void)block.step(in);
      slow.push_back(block.c.slow_loops_ran());
      rising += block.c.slow_loops_ran() && block.c.boost_loop().correction().rising();
    }
    if (name.ends_with("/closed_loop") && rising == 0) {
      std::fprintf(stderr, "icount: %s: the inputs never start the rise phase\n", name.c_str());
      std::exit(1);
    }
    block.reset();
    count_steps(name + "/every_step", block, inputs);
    count_selected_steps(name + "/slow_step", block, inputs, slow);
  }
}

template <class T>
void boost_controller_cases(const std::string& scalar_name) {
  const std::string base = "boost_controller/" + scalar_name;
  const auto running = bench::make_boost_controller<T>();
  count_class(base + "/closed_loop", running, bench::closed_loop_inputs<T>(running), running);
  count_class(base + "/saturated", running, bench::saturated_inputs<T>(), running);
  count_class(base + "/nonfinite", running, bench::nonfinite_inputs<T>(), running);
  const auto searching = bench::searching_controller(running);
  count_class(base + "/searching", searching, bench::search_inputs<T>(), searching);
  // the C reference reaches the fault state through the same steps as the C++ controller did
  const auto faulted = bench::fault_start(running);
  if (faulted.controller.servo().mode() != ServoMode::fault) {
    std::fprintf(stderr, "icount: %s: the search with a stuck sensor did not end in the fault state\n", base.c_str());
    std::exit(1);
  }
  count_class(base + "/fault", faulted.controller, bench::fault_inputs<T>(), searching, faulted.prefix);
}

}  // namespace

void boost_controller_cases() {
  boost_controller_cases<float>("float");
  boost_controller_cases<double>("double");
  rise_phase_cases<float>("float");
  rise_phase_cases<double>("double");
}

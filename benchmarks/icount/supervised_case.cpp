// Instruction counts of the supervised controller (spool/safety/supervised_boost_controller.hpp)
// around the composed controller of benchmarks/boost_controller_setup.hpp: every 1 ms step
// (`every_step`) and the steps that also run the loops (`slow_step`), on three path classes,
// each from the state the servo's start-up search on the small plant ends in (servo running):
//   healthy        the requests of boost_controller/<scalar>/closed_loop against the small
//                  plant, the supervisor in the loop, the servo running and no status bit
//                  raised on any step (checked);
//   boost_feedback the same with the turbo speed reading zero from the first step: the dropout
//                  (and the stuck reading) detected, then the fallback PI on boost pressure
//                  through f_turb^-1 (checked to run on at least 99 % of the steps);
//   nonfinite      the NaN and infinite inputs of boost_controller_inputs.hpp, the servo
//                  running at the start.
// In a translation unit of its own, like the other cases.
#include "icount.hpp"

#include "supervised_setup.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

using namespace spool;
using spool::icount::count_selected_steps;
using spool::icount::count_steps;

template <class T>
using BenchSupervised = bench::BenchSupervised<T>;
using bench::make_supervised;

/// The controller from a fixed start, as the harness needs it: reset() restores the start.
template <class T>
struct StartedSupervised {
  using scalar = T;
  using input = EcuSignals<T>;
  using output = typename BenchSupervised<T>::output;
  BenchSupervised<T> start, c;
  output step(const input& in) noexcept { return c.step(in); }
  void reset() noexcept { c = start; }
};

/// Counts one class; `bits_allowed` are the status bits the class may raise, at least
/// `fallback_share` of its steps must run the boost-feedback fallback, and with `running` the
/// servo must run on every step.
template <class T>
void count_class(const std::string& name, const BenchSupervised<T>& start, const std::vector<EcuSignals<T>>& inputs,
                 std::uint32_t bits_allowed, double fallback_share, bool running) {
  StartedSupervised<T> block{start, start};
  std::vector<bool> slow;
  std::uint32_t seen = 0;
  std::size_t fallback = 0, not_running = 0;
  for (const auto& in : inputs) {
    const auto y = block.step(in);
    not_running += y.servo_mode != ServoMode::running;
    slow.push_back(block.c.controller().slow_loops_ran());
    seen |= y.status;
    fallback += (y.status & FaultStatus::fallback_boost_feedback) != 0;
  }
  if ((seen & ~bits_allowed) != 0) {
    std::fprintf(stderr, "icount: %s: status bits 0x%x raised outside the class's 0x%x\n", name.c_str(), unsigned(seen), unsigned(bits_allowed));
    std::exit(1);
  }
  if (static_cast<double>(fallback) < fallback_share * static_cast<double>(inputs.size())) {
    std::fprintf(stderr, "icount: %s: the boost-feedback fallback ran on %zu of %zu steps\n", name.c_str(), fallback, inputs.size());
    std::exit(1);
  }
  if (running && not_running > 0) {
    std::fprintf(stderr, "icount: %s: the servo was not running on %zu steps\n", name.c_str(), not_running);
    std::exit(1);
  }
  block.reset();
  count_steps(name + "/every_step", block, inputs);
  count_selected_steps(name + "/slow_step", block, inputs, slow);
}

template <class T>
void supervised_cases(const std::string& scalar_name) {
  const std::string base = "supervised/" + scalar_name;
  const auto s = make_supervised<T>();
  count_class(base + "/healthy", s.controller, bench::closed_loop_inputs<T>(s.controller, s.plant), 0u, 0.0, true);
  // the reading at zero from the first step: the fallback from the dropout's debounce on; a
  // reading stuck at zero while the boost moves is also the stuck check's
  count_class(base + "/boost_feedback", s.controller, bench::closed_loop_inputs<T>(s.controller, s.plant, 0),
              FaultStatus::turbo_speed_dropout | FaultStatus::turbo_speed_stuck | FaultStatus::fallback_boost_feedback, 0.99, true);
  // NaN and infinities, the servo running at the start: any fault, fallback and safe state may
  // follow (the outputs are checked by the tests)
  count_class(base + "/nonfinite", s.controller, bench::nonfinite_inputs<T>(), ~0u, 0.0, false);
}

}  // namespace

void supervised_cases() {
  supervised_cases<float>("float");
  supervised_cases<double>("double");
}

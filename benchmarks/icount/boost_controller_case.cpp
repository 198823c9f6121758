// Instruction counts of the composed boost controller (benchmarks/boost_controller_setup.hpp):
// every 1 ms step (`every_step`), and apart from them the steps that also run the boost and
// speed loops, one in ten (`slow_step`), on the path classes of
// benchmarks/boost_controller_inputs.hpp. In a translation unit of its own, like the engine's
// cases.
#include "icount.hpp"

#include "boost_controller_inputs.hpp"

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

/// Which steps ran the slow loops when `c` (a copy) is stepped through `inputs`.
template <class T>
std::vector<bool> slow_steps(bench::BenchBoostController<T> c, const std::vector<EcuSignals<T>>& inputs) {
  std::vector<bool> slow;
  for (const auto& in : inputs) {
    (void)c.step(in);
    slow.push_back(c.slow_loops_ran());
  }
  return slow;
}

template <class T>
void count_class(const std::string& name, const bench::BenchBoostController<T>& start, const std::vector<EcuSignals<T>>& inputs) {
  StartedController<T> block{start, start};
  count_steps(name + "/every_step", block, inputs);
  count_selected_steps(name + "/slow_step", block, inputs, slow_steps(start, inputs));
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

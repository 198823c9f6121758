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

#include "boost_controller_inputs.hpp"
#include "spool/safety/supervised_boost_controller.hpp"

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
using BenchSupervised = SupervisedBoostController<bench::BenchBoostController<T>>;

/// Three speed lines whose zero-slope points lie on the way of the closed loop's requests: the
/// surge limiter has a line to interpolate (the map is not the small plant's; no request
/// reaches it).
CompressorMap bench_map() {
  CompressorMap m;
  m.source = "instruction-count map";
  auto line = [](double speed, double w_top, double pi_top) {
    return CompressorSpeedLine{units::rad_per_s(speed),
                               {{units::kg_per_s(0.8 * w_top), 0.97 * pi_top, 0.6}, {units::kg_per_s(w_top), pi_top, 0.7}}};
  };
  m.lines = {line(10000.0, 0.05, 2.2), line(15000.0, 0.10, 2.8), line(20000.0, 0.16, 3.5)};
  return m;
}

/// The supervised controller with its servo running, and the small plant where the start-up
/// search left it: the designed controller starts searching (its servo forgets the stops on
/// reset), so it is stepped against the plant at the first request until the servo runs.
template <class T>
struct SupervisedStart {
  BenchSupervised<T> controller;
  bench::SmallPlant plant;
};

template <class T>
SupervisedStart<T> make_supervised() {
  SupervisorOptions o;
  o.overspeed_limit = units::rad_per_s(22500.0);
  o.overboost_limit = units::kPa(260.0);
  o.overboost_release = units::kPa(200.0);
  // the small plant's speed-to-boost relation is not the bench f1's: a plausibility window
  // wide enough for it (the monitor still runs wherever its pressure ratio and flow hold)
  o.implausible_low = o.implausible_high = 0.5;
  auto s = design_supervised_boost_controller<BenchSupervised<T>>(bench::make_boost_controller<T>(), bench_map(),
                                                                  {{-5e4, 0.5, 0.0}, {15.0, 0.1, 0.0}, {16.0, units::ms(20.0), units::ms(2.0)}},
                                                                  o);
  if (!s) {
    std::fprintf(stderr, "icount: supervised: %s\n", s.error().message.c_str());
    std::exit(1);
  }
  SupervisedStart<T> start{*s, {}};
  for (long k = 0; k < 10000 && start.controller.servo().mode() != ServoMode::running; ++k) {
    const auto y = start.controller.step(bench::boost_signals<T>(bench::closed_loop_request(0), start.plant.p, start.plant.w,
                                                                 start.plant.raw_position()));
    start.plant.advance(static_cast<double>(y.duty));
  }
  if (start.controller.servo().mode() != ServoMode::running) {
    std::fprintf(stderr, "icount: supervised: the servo's start-up search did not end running\n");
    std::exit(1);
  }
  return start;
}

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

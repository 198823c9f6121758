// The supervised controller the benchmarks measure (spool/safety/supervised_boost_controller.hpp):
// the composed controller of boost_controller_setup.hpp inside the supervisor, with its servo
// running, and the small plant where the servo's start-up search on it left the valve.
#pragma once

#include "boost_controller_inputs.hpp"
#include "spool/safety/supervised_boost_controller.hpp"

#include <cstdio>
#include <cstdlib>

namespace spool::bench {

template <class T>
using BenchSupervised = SupervisedBoostController<BenchBoostController<T>>;

/// Three speed lines whose zero-slope points lie on the way of the closed loop's requests: the
/// surge limiter has a line to interpolate (the map is not the small plant's; no request
/// reaches it).
inline CompressorMap bench_map() {
  CompressorMap m;
  m.source = "benchmark map";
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
  SmallPlant plant;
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
  auto s = design_supervised_boost_controller<BenchSupervised<T>>(
      make_boost_controller<T>(), bench_map(), {{-5e4, 0.5, 0.0}, {15.0, 0.1, 0.0}, {16.0, units::ms(20.0), units::ms(2.0)}}, o);
  if (!s) {
    std::fprintf(stderr, "supervised setup: %s\n", s.error().message.c_str());
    std::exit(1);
  }
  SupervisedStart<T> start{*s, {}};
  for (long k = 0; k < 10000 && start.controller.servo().mode() != ServoMode::running; ++k) {
    const auto y = start.controller.step(
        boost_signals<T>(closed_loop_request(0), start.plant.p, start.plant.w, start.plant.raw_position()));
    start.plant.advance(static_cast<double>(y.duty));
  }
  if (start.controller.servo().mode() != ServoMode::running) {
    std::fprintf(stderr, "supervised setup: the servo's start-up search did not end running\n");
    std::exit(1);
  }
  return start;
}

}  // namespace spool::bench

// The supervised controller the safety tests and the controller fuzzer share: the thesis'
// cascade of cascade/test_controller.hpp with its supervisor, a three-line compressor map for
// the surge limiter and round-number limits.
#pragma once

#include "spool/safety/supervised_boost_controller.hpp"

#include "cascade/test_controller.hpp"

namespace spool::test {

template <class T> using Supervised = SupervisedBoostController<ThesisController<T>>;

inline CompressorMap map_for_tests() {
  CompressorMap m;
  m.source = "test map";
  auto line = [](double speed, double w_top, double pi_top) {
    return CompressorSpeedLine{units::rad_per_s(speed), {{units::kg_per_s(0.8 * w_top), 0.97 * pi_top, 0.6}, {units::kg_per_s(w_top), pi_top, 0.7}}};
  };
  m.lines = {line(10000.0, 0.05, 1.5), line(15000.0, 0.10, 2.1), line(20000.0, 0.16, 3.0)};
  return m;
}

inline SupervisorOptions options() {
  SupervisorOptions o;
  o.overspeed_limit = units::rad_per_s(19000.0);
  o.overboost_limit = units::kPa(250.0);
  o.overboost_release = units::kPa(200.0);
  return o;
}

template <class T>
Supervised<T> supervised(const SupervisorOptions& o = options()) {
  return design_supervised_boost_controller<Supervised<T>>(thesis_controller<T>(), map_for_tests(), plant_models, o).value();
}

}  // namespace spool::test

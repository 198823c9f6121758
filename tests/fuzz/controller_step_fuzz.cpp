// libFuzzer target: the supervised boost controller's step on any sequence of signals.
//
// The first byte picks the state the steps start from: the servo searching its stops (after
// key-on), running (after a search on the actuator model), or running in the boost-feedback
// fallback. The rest is read as steps of eleven floats, every bit pattern (NaN, infinities,
// subnormals, extremes) allowed: the eleven signals of EcuSignals. After every step the duty
// must be finite and within the PWM limits, the position request within [0, 1] and the speed
// reference within [0, ceiling]; anything else aborts (a finding).
#include "spool/plant/electric_actuator.hpp"
#include "spool/safety/supervised_boost_controller.hpp"

#include "cascade/test_controller.hpp"
#include "safety/test_supervisor.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

namespace {
using namespace spool;
using T = float;
using Supervised = test::Supervised<T>;

struct Starts {
  std::array<Supervised, 3> controllers;
};

Starts make_starts() {
  const auto designed = design_supervised_boost_controller<Supervised>(test::thesis_controller<T>(), test::map_for_tests(),
                                                                       test::plant_models, test::options());
  if (!designed) std::abort();
  Starts s{{*designed, *designed, *designed}};
  plant::ElectricActuator actuator;
  auto& running = s.controllers[1];
  if (!test::finish_search(running, actuator, [](double raw) { return test::signals<T>(150e3, 150e3, 10000.0, raw); }))
    std::abort();
  s.controllers[2] = running;
  for (int k = 0; k < 100; ++k) {
    const auto y = s.controllers[2].step(test::signals<T>(150e3, 150e3, 0.0, actuator.sensor()));
    actuator.step(static_cast<double>(y.duty), 1e-3);
  }
  if (!(s.controllers[2].step(test::signals<T>(150e3, 150e3, 0.0, actuator.sensor())).status & FaultStatus::fallback_boost_feedback))
    std::abort();
  return s;
}

T take(const std::uint8_t*& p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  p += sizeof v;
  return v;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Starts starts = make_starts();
  if (size < 1) return 0;
  Supervised c = starts.controllers[data[0] % 3];
  const T pwm_min = c.servo().coefficients().pwm_min, pwm_max = c.servo().coefficients().pwm_max;
  const std::uint8_t* p = data + 1;
  constexpr std::size_t step_bytes = 11 * sizeof(T);
  for (std::size_t left = size - 1; left >= step_bytes; left -= step_bytes) {
    EcuSignals<T> s;
    s.boost_pressure_request = units::Pressure<T>::from_value(take(p));
    s.air_flow_request = units::MassFlow<T>::from_value(take(p));
    s.air_flow_achievable = units::MassFlow<T>::from_value(take(p));
    s.boost_pressure = units::Pressure<T>::from_value(take(p));
    s.turbo_speed = units::AngularVelocity<T>::from_value(take(p));
    s.air_flow = units::MassFlow<T>::from_value(take(p));
    s.fuel_flow = units::MassFlow<T>::from_value(take(p));
    s.ambient_pressure = units::Pressure<T>::from_value(take(p));
    s.ambient_temperature = units::Temperature<T>::from_value(take(p));
    s.wastegate_raw_position = take(p);
    s.engine_speed = units::AngularVelocity<T>::from_value(take(p));
    const auto y = c.step(s);
    const T u = y.wastegate_request.value(), w = y.turbo_speed_reference.value();
    if (!(std::isfinite(y.duty) && y.duty >= pwm_min && y.duty <= pwm_max)) std::abort();
    if (!(std::isfinite(u) && u >= T(0) && u <= T(1))) std::abort();
    if (!(std::isfinite(w) && w >= T(0) && w <= T(test::ceiling))) std::abort();
  }
  return 0;
}

// The input sequences the composed boost controller is counted on, per path class, shared by
// the x86-64 instruction counts (icount/boost_controller_case.cpp) and the Cortex-M4F image
// (cortex_m4/main.cpp), so that both count the same steps:
//   closed_loop  boost-request steps of 140 <-> 185 kPa every 2 s against the small plant of
//                small_plant.hpp, with sensor noise: tracking, the rise with the wastegate
//                shut, the fall with it open;
//   saturated    requests out of reach both ways, 1 s each: the compensator at both stops, the
//                ceiling on omega_ref, the integrators held;
//   nonfinite    NaN and infinities: the request, boost pressure, turbo speed, air flow (and its request),
//                position reading and ambient pressure one at a time, then every signal at once;
//   searching    the servo's start-up search (a controller from searching_controller()), the
//                loops held at the open wastegate, a valve still sweeping at the 8 s timeout;
//   fault        the servo in its fault state after a search that saw no movement (a stuck
//                position sensor; a controller from fault_start()): the fault duty, the loops
//                held at the open wastegate.
#pragma once

#include <cstddef>
#include <limits>
#include <random>
#include <vector>

#include "boost_controller_setup.hpp"
#include "small_plant.hpp"

namespace spool::bench {

template <class T>
EcuSignals<T> boost_signals(double request, double boost, double speed, double raw_position) {
  using namespace spool::units;
  EcuSignals<T> s{};
  s.boost_pressure_request = Pressure<T>::from_value(static_cast<T>(request));
  // the request above the achievable one, as at wide-open throttle: the C reference's check to
  // the bit then tells which of the two f_turb reads
  s.air_flow_request = MassFlow<T>::from_value(T(0.09));
  s.air_flow_achievable = MassFlow<T>::from_value(T(0.08));
  s.boost_pressure = Pressure<T>::from_value(static_cast<T>(boost));
  s.turbo_speed = AngularVelocity<T>::from_value(static_cast<T>(speed));
  s.air_flow = MassFlow<T>::from_value(T(0.08));
  s.fuel_flow = MassFlow<T>::from_value(T(0.0054));
  s.ambient_pressure = Pressure<T>::from_value(T(101.3e3));
  s.ambient_temperature = Temperature<T>::from_value(T(293));
  s.wastegate_raw_position = static_cast<T>(raw_position);
  s.engine_speed = AngularVelocity<T>::from_value(T(314.16));
  return s;
}

/// What the small plant, from `plant`, gives `c` (a copy: the composed controller or one that
/// wraps it) over 12 s; replayed from the same start, the controller takes the same paths
/// again. From step `speed_lost_from` on, the turbo speed reads 0.
template <class T, class Controller = BenchBoostController<T>>
std::vector<EcuSignals<T>> closed_loop_inputs(Controller c, SmallPlant plant = {},
                                              long speed_lost_from = std::numeric_limits<long>::max()) {
  std::mt19937 gen(17);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<EcuSignals<T>> in;
  in.reserve(12000);
  for (long k = 0; k < 12000; ++k) {
    in.push_back(boost_signals<T>(closed_loop_request(k), plant.p + 300 * noise(gen),
                                  k >= speed_lost_from ? 0.0 : plant.w + 50 * noise(gen), plant.raw_position() + 0.0005 * noise(gen)));
    plant.advance(static_cast<double>(c.step(in.back()).duty));
  }
  return in;
}

template <class T>
std::vector<EcuSignals<T>> saturated_inputs() {
  std::mt19937 gen(18);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<EcuSignals<T>> in;
  in.reserve(20000);
  for (long k = 0; k < 20000; ++k) {
    const bool low = (k / 1000) % 2 == 0;  // boost far below its request: shut, at the ceiling
    in.push_back(low ? boost_signals<T>(250e3, 120e3 + 300 * noise(gen), 9000 + 50 * noise(gen), raw_closed + 0.0005 * noise(gen))
                     : boost_signals<T>(110e3, 200e3 + 300 * noise(gen), 21000 + 50 * noise(gen), raw_open + 0.0005 * noise(gen)));
  }
  return in;
}

template <class T>
std::vector<EcuSignals<T>> nonfinite_inputs() {
  using namespace spool::units;
  const T bad[] = {std::numeric_limits<T>::quiet_NaN(), std::numeric_limits<T>::infinity(), -std::numeric_limits<T>::infinity()};
  std::vector<EcuSignals<T>> in;
  in.reserve(20000);
  for (std::size_t k = 0; k < 20000; ++k) {
    auto s = boost_signals<T>(180e3, 150e3, 15000, 0.5);
    const T b = bad[k % 3];
    switch ((k / 3) % 7) {
      case 0: s.boost_pressure_request = Pressure<T>::from_value(b); break;
      case 1: s.boost_pressure = Pressure<T>::from_value(b); break;
      case 2: s.turbo_speed = AngularVelocity<T>::from_value(b); break;
      case 3: s.air_flow = s.air_flow_request = s.air_flow_achievable = MassFlow<T>::from_value(b); break;  // the flow and its requests
      case 4: s.wastegate_raw_position = b; break;
      case 5: s.ambient_pressure = Pressure<T>::from_value(b); break;
      default: {
        const auto d = static_cast<double>(b);
        s = boost_signals<T>(d, d, d, d);
        s.air_flow = s.fuel_flow = s.air_flow_request = s.air_flow_achievable = MassFlow<T>::from_value(b);
        s.ambient_pressure = Pressure<T>::from_value(b);
        s.ambient_temperature = Temperature<T>::from_value(b);
      }
    }
    in.push_back(s);
  }
  return in;
}

/// `running` with its servo's end stops forgotten: the first steps are the start-up search.
template <class T>
BenchBoostController<T> searching_controller(const BenchBoostController<T>& running) {
  auto servo = running.servo();
  servo.reset();
  return BenchBoostController<T>(running.boost_loop(), running.speed_loop(), servo);
}

template <class T>
std::vector<EcuSignals<T>> search_inputs() {
  std::vector<EcuSignals<T>> in;
  in.reserve(7000);
  for (long k = 0; k < 7000; ++k)
    in.push_back(boost_signals<T>(180e3, 110e3, 8000, raw_closed + (raw_open - raw_closed) * static_cast<double>(k % 2000) / 2000.0));
  return in;
}

/// A controller in the servo's fault state (the safe state: the fault duty, the loops held at
/// the open wastegate), and how it got there: the steps of the start-up search of `running`
/// with its end stops forgotten and the position sensor stuck at one reading, until the search
/// has ended in the fault state (no movement) and the slow loops run on the next step (a whole
/// number of their periods: the phase a fresh controller has).
template <class T>
struct FaultStart {
  BenchBoostController<T> controller;
  std::vector<EcuSignals<T>> prefix;
};

template <class T>
FaultStart<T> fault_start(const BenchBoostController<T>& running) {
  FaultStart<T> f{searching_controller(running), {}};
  while ((f.controller.servo().mode() != ServoMode::fault || f.prefix.size() % BenchBoostController<T>::slow_divider != 0) &&
         f.prefix.size() < 20000) {
    f.prefix.push_back(boost_signals<T>(180e3, 110e3, 8000, 0.5 * (raw_closed + raw_open)));
    (void)f.controller.step(f.prefix.back());
  }
  return f;
}

/// In the fault state: requests and measurements as in the closed loop, the sensor stuck.
template <class T>
std::vector<EcuSignals<T>> fault_inputs() {
  std::mt19937 gen(21);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<EcuSignals<T>> in;
  in.reserve(20000);
  for (long k = 0; k < 20000; ++k)
    in.push_back(boost_signals<T>((k / 2000) % 2 ? 185e3 : 140e3, 110e3 + 300 * noise(gen), 8000 + 50 * noise(gen),
                                  0.5 * (raw_closed + raw_open)));
  return in;
}

}  // namespace spool::bench

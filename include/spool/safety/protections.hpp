// The protections of the turbocharger and the engine, each a run-time block stepped every fast
// step by the supervisor (supervised_boost_controller.hpp):
//
//   OverspeedProtection: N_t above `limit` for `samples` samples opens the wastegate until N_t
//       has fallen below limit - hysteresis. It is the hard limit behind the soft one, the
//       ceiling on omega_ref (boost_loop.hpp): it acts when the ceiling is not enough (a speed
//       loop that overshoots it, a gust of exhaust energy). It needs the turbo speed: in the
//       boost-feedback fallback the supervisor keeps the speed it asks for under the ceiling.
//   OverboostProtection: p_ic above `limit` for `samples` samples opens the wastegate and
//       latches until the request has fallen to `release` or below (the driver lifts).
//   SurgeLimiter: the requested pressure ratio is limited against the compressor's
//       zero-slope line at the current corrected flow (3.5),
//         Pi_ref <= 1 + (1 - margin) (Pi_zs(W_c) - 1),   W_c = m_a (p_ref / p_01) sqrt(T_01 / T_ref)
//       with Pi_zs(W) the table of each speed line's highest pressure ratio against its flow,
//       from (0, 1) to the highest line, held beyond it (design_surge_limiter()). Left of the
//       zero-slope line a speed line's pressure ratio falls with the flow: the compressor
//       nears surge; the zero-slope line is the set point of (4.16) and a conservative surge line.
//       A non-finite flow or ambient condition passes the request on unlimited.
//
// Run time: noexcept, no heap. A non-finite measurement does not trip a protection (the sensor
// monitors report it); a non-finite request is passed through to f1, which holds.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "spool/detail/limits.hpp"
#include "spool/expected.hpp"
#include "spool/maps/map_data.hpp"
#include "spool/maps/table.hpp"
#include "spool/safety/debounce.hpp"
#include "spool/safety/fault_status.hpp"
#include "spool/units.hpp"

namespace spool {

template <std::floating_point T>
class OverspeedProtection {
 public:
  using scalar = T;
  struct input {
    units::AngularVelocity<T> turbo_speed;
  };
  struct output {
    bool active;
  };
  struct Coefficients {
    T limit, release;
    std::uint32_t samples;
  };

  OverspeedProtection() noexcept = default;
  explicit OverspeedProtection(const Coefficients& c) noexcept : c_(c) {}

  [[nodiscard]] output step(const input& in) noexcept {
    const T n = in.turbo_speed.value();
    if (detail::debounce(count_, n > c_.limit, c_.samples)) active_ = true;
    else if (n < c_.release) active_ = false;
    return {active_};
  }
  void reset() noexcept {
    count_ = 0;
    active_ = false;
  }
  [[nodiscard]] const Coefficients& coefficients() const noexcept { return c_; }

 private:
  Coefficients c_{std::numeric_limits<T>::infinity(), std::numeric_limits<T>::infinity(), 1};
  std::uint32_t count_ = 0;
  bool active_ = false;
};

template <std::floating_point T>
class OverboostProtection {
 public:
  using scalar = T;
  struct input {
    units::Pressure<T> boost_pressure;
    units::Pressure<T> boost_pressure_request;
  };
  struct output {
    bool active;
  };
  struct Coefficients {
    T limit, release;
    std::uint32_t samples;
  };

  OverboostProtection() noexcept = default;
  explicit OverboostProtection(const Coefficients& c) noexcept : c_(c) {}

  [[nodiscard]] output step(const input& in) noexcept {
    if (detail::debounce(count_, in.boost_pressure.value() > c_.limit, c_.samples)) latched_ = true;
    else if (in.boost_pressure_request.value() <= c_.release) latched_ = false;
    return {latched_};
  }
  void reset() noexcept {
    count_ = 0;
    latched_ = false;
  }
  [[nodiscard]] const Coefficients& coefficients() const noexcept { return c_; }

 private:
  Coefficients c_{std::numeric_limits<T>::infinity(), std::numeric_limits<T>::infinity(), 1};
  std::uint32_t count_ = 0;
  bool latched_ = false;
};

template <std::floating_point T, std::size_t N>
class SurgeLimiter {
 public:
  using scalar = T;
  struct input {
    units::Pressure<T> boost_pressure_request;
    units::MassFlow<T> air_flow;
    units::Pressure<T> ambient_pressure;
    units::Temperature<T> ambient_temperature;
  };
  struct output {
    units::Pressure<T> boost_pressure_request;  ///< limited
    bool limited;
  };
  struct Coefficients {
    Table1D<T, N> zero_slope;  ///< Pi_zs over corrected flow, kg/s
    T keep;                    ///< 1 - margin
    T reference_pressure, inv_reference_temperature;
  };

  SurgeLimiter() noexcept = default;
  explicit SurgeLimiter(const Coefficients& c) noexcept : c_(c), enabled_(true) {}

  [[nodiscard]] output step(const input& in) noexcept {
    const T p01 = in.ambient_pressure.value(), p_ref = in.boost_pressure_request.value();
    if (!enabled_) return {in.boost_pressure_request, false};
    const T w = in.air_flow.value() * (c_.reference_pressure / p01) * std::sqrt(in.ambient_temperature.value() * c_.inv_reference_temperature);
    if (!std::isfinite(w)) return {in.boost_pressure_request, false};
    const T p_max = p01 * (T(1) + c_.keep * (c_.zero_slope(detail::max(w, T(0))) - T(1)));
    if (!std::isfinite(p_max) || !(p_max > T(0)) || !(p_ref > p_max)) return {in.boost_pressure_request, false};
    return {units::Pressure<T>::from_value(p_max), true};
  }
  void reset() noexcept {}
  [[nodiscard]] const Coefficients& coefficients() const noexcept { return c_; }
  [[nodiscard]] bool enabled() const noexcept { return enabled_; }

 private:
  Coefficients c_{};
  bool enabled_ = false;  ///< default-constructed: no limit
};

/// The surge limiter from a compressor map: each speed line's highest pressure ratio against
/// its corrected flow, resampled onto N breakpoints from zero flow (where the ratio is 1) to the
/// highest line's. Errors: fewer than two speed lines, a margin outside [0, 1), zero-slope
/// points whose flow does not rise with the speed.
template <std::floating_point T, std::size_t N>
[[nodiscard]] Expected<SurgeLimiter<T, N>> design_surge_limiter(const CompressorMap& map, double margin) {
  static_assert(N >= 3, "the surge limiter's table needs at least 3 breakpoints");
  const std::string fn = "design_surge_limiter: " + map.source + ": ";
  if (!(margin >= 0 && margin < 1)) return make_error(Errc::invalid_argument, fn + "the margin must lie in [0, 1)");
  std::vector<double> w{0.0}, pi{1.0};
  for (const auto& line : map.lines) {
    if (line.points.empty()) continue;
    const auto top = std::max_element(line.points.begin(), line.points.end(),
                                      [](const auto& a, const auto& b) { return a.pressure_ratio < b.pressure_ratio; });
    const double f = top->corrected_mass_flow.value();
    if (!std::isfinite(f) || !std::isfinite(top->pressure_ratio))
      return make_error(Errc::not_finite, fn + "a zero-slope point is not finite");
    if (!(f > w.back()))
      return make_error(Errc::invalid_argument, fn + "the zero-slope flow does not rise with the speed (speed line at " +
                                                    std::to_string(line.corrected_speed.value()) + " rad/s)");
    w.push_back(f);
    pi.push_back(top->pressure_ratio);
  }
  if (w.size() < 3) return make_error(Errc::invalid_argument, fn + "at least two speed lines are needed");
  std::array<double, N> x{}, y{};
  for (std::size_t i = 0; i < N; ++i) {
    const double q = w.back() * static_cast<double>(i) / static_cast<double>(N - 1);
    std::size_t j = 1;
    while (j + 1 < w.size() && w[j] < q) ++j;
    const double t = detail::clamp((q - w[j - 1]) / (w[j] - w[j - 1]), 0.0, 1.0);
    x[i] = q;
    y[i] = pi[j - 1] + t * (pi[j] - pi[j - 1]);
  }
  auto table = make_table1d<T, N>(x, y, Extrapolation::clamp);
  if (!table) return make_error(table.error().code, fn + table.error().message);
  return SurgeLimiter<T, N>({*table, static_cast<T>(1.0 - margin), static_cast<T>(map.reference.pressure.value()),
                             static_cast<T>(1.0 / map.reference.temperature.value())});
}

}  // namespace spool

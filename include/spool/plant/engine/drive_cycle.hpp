// A drive cycle for closed-loop experiments on the engine plant: engine speed, throttle and a
// turbo-speed request over time, linear between the points and held beyond the last.
// Design time to build (checked, allocating); at() is noexcept and allocation-free (it keeps
// the last interval as its search start, so one cycle serves one simulation at a time).
#pragma once

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "spool/expected.hpp"

namespace spool::plant {

struct DrivePoint {
  double t;                 ///< s
  double engine_speed_rpm;
  double throttle;          ///< %
  double turbo_speed;       ///< request, rad/s
};

class DriveCycle {
 public:
  /// Times strictly increasing from 0, engine speed in [0, 10000] rpm, throttle in [0, 100] %,
  /// turbo speed not negative; every value finite.
  [[nodiscard]] static Expected<DriveCycle> make(std::vector<DrivePoint> points) {
    if (points.empty()) return make_error(Errc::invalid_argument, "DriveCycle: no points");
    for (std::size_t i = 0; i < points.size(); ++i) {
      const DrivePoint& p = points[i];
      const std::string at = "DriveCycle: point " + std::to_string(i) + ": ";
      if (!std::isfinite(p.t + p.engine_speed_rpm + p.throttle + p.turbo_speed))
        return make_error(Errc::not_finite, at + "a value is not finite");
      if (i == 0 ? p.t != 0.0 : !(p.t > points[i - 1].t))
        return make_error(Errc::invalid_argument, at + "the times must start at 0 and increase strictly");
      if (p.engine_speed_rpm < 0.0 || p.engine_speed_rpm > 10000.0)
        return make_error(Errc::invalid_argument, at + "the engine speed must lie in [0, 10000] rpm");
      if (p.throttle < 0.0 || p.throttle > 100.0)
        return make_error(Errc::invalid_argument, at + "the throttle must lie in [0, 100] %");
      if (p.turbo_speed < 0.0) return make_error(Errc::invalid_argument, at + "the turbo-speed request must not be negative");
    }
    return DriveCycle(std::move(points));
  }

  /// The point at time t (the first point before 0, the last after the end, the first for NaN).
  [[nodiscard]] DrivePoint at(double t) const noexcept {
    if (!(t > p_.front().t)) return p_.front();
    if (t >= p_.back().t) return p_.back();
    if (t < p_[hint_].t) hint_ = 0;  // the search moves forward from the last call
    while (p_[hint_ + 1].t <= t) ++hint_;
    const DrivePoint &a = p_[hint_], &b = p_[hint_ + 1];
    const double s = (t - a.t) / (b.t - a.t);
    return {t, a.engine_speed_rpm + s * (b.engine_speed_rpm - a.engine_speed_rpm), a.throttle + s * (b.throttle - a.throttle),
            a.turbo_speed + s * (b.turbo_speed - a.turbo_speed)};
  }
  [[nodiscard]] double duration() const noexcept { return p_.back().t; }
  [[nodiscard]] const std::vector<DrivePoint>& points() const noexcept { return p_; }

 private:
  explicit DriveCycle(std::vector<DrivePoint> p) : p_(std::move(p)) {}
  std::vector<DrivePoint> p_;
  mutable std::size_t hint_ = 0;
};

/// The cycle of the closed-loop benchmark, 25 s: part load while the servo finds its end stops,
/// a wide-open-throttle tip-in at 2000 rpm, a full-load run-up to 4000 rpm with the turbo-speed
/// request rising, a tip-out to 3000 rpm, a second tip-in there, and part load to the end.
[[nodiscard]] inline DriveCycle wot_drive_cycle() {
  return DriveCycle::make({{0.0, 1500, 20, 3000},
                           {3.0, 2000, 20, 3000},
                           {3.2, 2000, 100, 6000},
                           {8.0, 2000, 100, 6000},
                           {14.0, 4000, 100, 12000},
                           {14.3, 4000, 30, 5000},
                           {15.0, 3000, 30, 5000},
                           {18.0, 3000, 30, 5000},
                           {18.2, 3000, 100, 9000},
                           {22.0, 3000, 100, 9000},
                           {22.5, 2500, 40, 5000},
                           {25.0, 2500, 40, 5000}})
      .value();
}

}  // namespace spool::plant

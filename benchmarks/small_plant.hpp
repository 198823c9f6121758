// A plant small enough for the counting harnesses, only to give the boost controller
// closed-loop inputs: the servo's motor model (16 travel/s per unit of duty - 0.5, 20 ms) with
// hard stops, the turbo speed a lag of 0.35 s on 8000..22000 rad/s from open to shut, the
// boost pressure a lag of 80 ms on p_amb (1 + (N_t / 22000)^2); explicit Euler at 1 ms.
// Not a model of an engine (that is spool/plant/engine): the paths it drives the controller
// through are what matters here, tracking, the rise with the wastegate shut, the fall open.
#pragma once

#include <algorithm>

namespace spool::bench {

struct SmallPlant {
  double raw_closed = 0.12, raw_open = 0.84;  ///< the position sensor's reading at the stops
  double v = 0, x = 1, w = 8000, p = 101.3e3 * (1 + (8000.0 / 22000) * (8000.0 / 22000));

  void advance(double duty) {
    constexpr double dt = 1e-3;
    v += dt * (16.0 * (duty - 0.5) - v) / 0.02;
    x += dt * v;
    if (x < 0 || x > 1) {
      x = std::clamp(x, 0.0, 1.0);
      v = 0;
    }
    w += dt * (8000 + 14000 * (1 - x) - w) / 0.35;
    p += dt * (101.3e3 * (1 + (w / 22000) * (w / 22000)) - p) / 0.08;
  }
  [[nodiscard]] double raw_position() const { return raw_closed + (raw_open - raw_closed) * x; }
};

/// The boost request of the closed-loop runs at step k (1 ms): 140 and 185 kPa, 2 s each.
inline double closed_loop_request(long k) { return (k / 2000) % 2 ? 185e3 : 140e3; }

}  // namespace spool::bench

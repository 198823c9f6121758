// Identification of the process models the controllers are tuned from. Design time.
//
//   first order plus delay  G(s) = K e^(-sL) / (T s + 1)                 (4.18)-(4.19), (4.37)
//   two time constants      G(s) = K / ((1 + T1 s)(1 + T2 s))            (5.3), (4.21)
//   integrating motor       G(s) = K e^(-sL) / ((T s + 1) s)             (3.38)
//
// All three by prediction-error minimisation of the output error (for these output-error
// structures the predictor is the simulated model): the model, discretised exactly by zero-
// order hold, is simulated from the measured input, and Levenberg-Marquardt minimises the sum
// of squared differences from the measured output, for every integer delay up to a cap; the
// delay with the smallest error wins. Starting values come from variable projection: for a
// fixed time constant the output is linear in the gain and the offset, so a logarithmic grid
// of time constants, each with its least-squares gain and offset, gives the start. The offset
// (the motor's starting position) is estimated with the model, so signals need not start at zero.
//
// The workflow of Table 5.1 (identify_boost_dynamics) identifies T_t from wastegate position
// to turbo speed and T_p from turbo speed to boost pressure, and the two-time-constant model
// from wastegate position to boost pressure, with the model fit (3.39) of each.
#pragma once

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "spool/expected.hpp"
#include "spool/ident/fit_metric.hpp"
#include "spool/linalg/zoh.hpp"
#include "spool/turbo/detail/least_squares.hpp"
#include "spool/units.hpp"
#include "spool/detail/design_instance.hpp"

namespace spool {

struct FirstOrderPlusDelay {
  double K;  ///< static gain, output unit per input unit
  double T;  ///< time constant, s
  double L;  ///< delay, s (a whole number of samples)
};

struct TwoTimeConstants {
  double K, T1, T2;  ///< T1 >= T2
};

struct IntegratingMotor {
  double K;  ///< speed gain: output unit per second per input unit
  double T;  ///< time constant, s
  double L;  ///< delay, s
};

template <class Model>
struct Identified {
  Model model;
  int delay_samples;
  double offset;       ///< output offset (or initial position for the motor), output unit
  double fit_percent;  ///< (3.39) on the estimation data
  std::vector<double> simulated;
};

namespace detail {

inline std::optional<Error> check_io(const std::vector<double>& u, const std::vector<double>& y, double ts, int max_delay,
                                     const char* fn) {
  if (u.size() != y.size())
    return make_error(Errc::size_mismatch, std::string(fn) + ": " + std::to_string(u.size()) + " input samples but " +
                                               std::to_string(y.size()) + " output samples");
  if (!std::isfinite(ts) || !(ts > 0)) return make_error(Errc::invalid_argument, std::string(fn) + ": the sample time must be positive");
  if (max_delay < 0) return make_error(Errc::invalid_argument, std::string(fn) + ": the delay cap must not be negative");
  if (y.size() < static_cast<std::size_t>(max_delay) + 20)
    return make_error(Errc::invalid_argument, std::string(fn) + ": " + std::to_string(y.size()) +
                                                  " samples are too few for the delay cap and a fit");
  for (std::size_t k = 0; k < y.size(); ++k)
    if (!std::isfinite(u[k]) || !std::isfinite(y[k]))
      return make_error(Errc::not_finite, std::string(fn) + ": sample " + std::to_string(k) + " is not finite");
  double umin = u[0], umax = u[0];
  for (double v : u) {
    umin = std::min(umin, v);
    umax = std::max(umax, v);
  }
  if (!(umax > umin)) return make_error(Errc::invalid_argument, std::string(fn) + ": the input does not change: nothing to identify");
  return std::nullopt;
}

inline double delayed(const std::vector<double>& u, std::ptrdiff_t k) { return u[static_cast<std::size_t>(std::max<std::ptrdiff_t>(k, 0))]; }

/// Simulates x[k+1] = F x[k] + G u[k-d], y = x(out) + offset for a 1-input model.
template <int N>
std::vector<double> simulate(const Eigen::Matrix<double, N, N>& F, const Eigen::Matrix<double, N, 1>& G, int out,
                             const std::vector<double>& u, int d, const Eigen::Matrix<double, N, 1>& x0, double offset) {
  std::vector<double> y(u.size());
  Eigen::Matrix<double, N, 1> x = x0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    y[k] = x(out) + offset;
    x = F * x + G * delayed(u, static_cast<std::ptrdiff_t>(k) - d);
  }
  return y;
}

/// Variable projection start: for a time constant T the response is linear in the gain and the
/// offset (y = offset + K s_T), so each T of a logarithmic grid gets its best (K, offset) by
/// least squares, and the best T of the grid starts the Levenberg-Marquardt search.
/// `unit_response(T)` simulates the model with K = 1 and zero offset.
template <class UnitResponse>
Eigen::Vector3d grid_start(const std::vector<double>& y, double ts, UnitResponse&& unit_response) {
  const std::size_t n = y.size();
  double best_cost = INFINITY;
  Eigen::Vector3d best(1.0, std::log(10 * ts), y[0]);
  for (double t = ts; t <= 2000 * ts; t *= 1.15) {
    const auto s = unit_response(t);
    Eigen::MatrixXd A(static_cast<Eigen::Index>(n), 2);
    Eigen::VectorXd b(static_cast<Eigen::Index>(n));
    for (std::size_t k = 0; k < n; ++k) {
      A.row(static_cast<Eigen::Index>(k)) << s[k], 1.0;
      b(static_cast<Eigen::Index>(k)) = y[k];
    }
    const Eigen::Vector2d p = A.colPivHouseholderQr().solve(b);
    const double cost = (A * p - b).squaredNorm();
    if (cost < best_cost && p.allFinite()) {
      best_cost = cost;
      best << p(0), std::log(t), p(1);
    }
  }
  return best;
}

/// The motor (4.47) from position `y0` at rest, simulated with its ZOH pair (4.49) in closed form.
inline std::vector<double> simulate_motor(double K, double T, double ts, const std::vector<double>& u, int d, double y0) {
  const double e = std::exp(-ts / T);
  Eigen::Matrix2d F;
  Eigen::Vector2d G;
  F << e, 0, T * (1 - e), 1;
  G << K * (1 - e), K * (ts - T * (1 - e));
  return simulate<2>(F, G, 1, u, d, Eigen::Vector2d(0.0, y0), 0.0);
}

template <class Model, class Simulate>
Expected<Identified<Model>> search_delays(const std::vector<double>& y, int max_delay, Simulate&& fit_at_delay) {
  std::optional<Identified<Model>> best;
  double best_cost = INFINITY;
  for (int d = 0; d <= max_delay; ++d) {
    auto r = fit_at_delay(d);
    if (!r) continue;
    double cost = 0;
    for (std::size_t k = 0; k < y.size(); ++k) cost += (y[k] - r->simulated[k]) * (y[k] - r->simulated[k]);
    if (cost < best_cost) {
      best_cost = cost;
      best = std::move(*r);
    }
  }
  if (!best) return make_error(Errc::not_converged, "identification: no delay gave a model");
  auto fit = fit_percent(y, best->simulated);
  best->fit_percent = fit ? *fit : -INFINITY;
  return std::move(*best);
}

}  // namespace detail

/// K e^(-sL) / (T s + 1) from input u and output y sampled every Ts, delays 0..max_delay samples.
template <int = 0>  // compiled only where called: docs/building.md, "Compile time"
[[nodiscard]] Expected<Identified<FirstOrderPlusDelay>> identify_first_order(const std::vector<double>& u,
                                                                             const std::vector<double>& y,
                                                                             units::Time<double> sample_time,
                                                                             int max_delay = 20) {
  const double ts = sample_time.value();
  if (auto e = detail::check_io(u, y, ts, max_delay, "identify_first_order")) return *e;
  const std::size_t n = y.size();
  return detail::search_delays<FirstOrderPlusDelay>(y, max_delay, [&](int d) -> std::optional<Identified<FirstOrderPlusDelay>> {
    // output error in (K, log T, offset); the model y = offset + x, x[k+1] = a x[k] + K (1 - a) u[k-d], x[0] = 0
    auto sim = [&](const Eigen::VectorXd& p) {
      const double a = std::exp(-ts / std::exp(p(1)));
      Eigen::Matrix<double, 1, 1> F, G, x0;
      F << a;
      G << p(0) * (1 - a);
      x0 << 0.0;
      return detail::simulate<1>(F, G, 0, u, d, x0, p(2));
    };
    const Eigen::Vector3d p0 = detail::grid_start(y, ts, [&](double t) {
      Eigen::Vector3d q(1.0, std::log(t), 0.0);
      return sim(q);
    });
    auto p = detail::levenberg_marquardt(
        [&](const Eigen::VectorXd& x, Eigen::VectorXd& r) {
          const auto s = sim(x);
          for (std::size_t k = 0; k < n; ++k) r(static_cast<Eigen::Index>(k)) = s[k] - y[k];
        },
        p0, static_cast<int>(n), "identify_first_order");
    if (!p || !p->allFinite()) return std::nullopt;
    return Identified<FirstOrderPlusDelay>{{(*p)(0), std::exp((*p)(1)), d * ts}, d, (*p)(2), 0.0, sim(*p)};
  });
}

/// A step response: y sampled every Ts, the input stepping by `step` at sample `step_index`.
template <int = 0>  // compiled only where called: docs/building.md, "Compile time"
[[nodiscard]] Expected<Identified<FirstOrderPlusDelay>> identify_step_response(const std::vector<double>& y,
                                                                               units::Time<double> sample_time,
                                                                               std::size_t step_index, double step,
                                                                               int max_delay = 20) {
  if (step_index >= y.size() || !(std::abs(step) > 0) || !std::isfinite(step))
    return make_error(Errc::invalid_argument, "identify_step_response: the step must be non-zero and inside the record");
  std::vector<double> u(y.size(), 0.0);
  for (std::size_t k = step_index; k < u.size(); ++k) u[k] = step;
  return identify_first_order(u, y, sample_time, max_delay);
}

/// K / ((1 + T1 s)(1 + T2 s)) (5.3), from input u and output y, delays 0..max_delay samples.
template <int = 0>  // compiled only where called: docs/building.md, "Compile time"
[[nodiscard]] Expected<Identified<TwoTimeConstants>> identify_two_time_constants(const std::vector<double>& u,
                                                                                 const std::vector<double>& y,
                                                                                 units::Time<double> sample_time,
                                                                                 int max_delay = 0) {
  const double ts = sample_time.value();
  if (auto e = detail::check_io(u, y, ts, max_delay, "identify_two_time_constants")) return *e;
  auto first = identify_first_order(u, y, sample_time, max_delay);
  if (!first) return first.error();
  const std::size_t n = y.size();
  return detail::search_delays<TwoTimeConstants>(y, max_delay, [&](int d) -> std::optional<Identified<TwoTimeConstants>> {
    // x1' = (K u - x1) / T1, x2' = (x1 - x2) / T2, y = x2 + offset; parameters (K, log T1, log T2, offset)
    auto sim = [&](const Eigen::VectorXd& p) {
      const double t1 = std::exp(p(1)), t2 = std::exp(p(2));
      Eigen::MatrixXd A(2, 2), B(2, 1);
      A << -1 / t1, 0, 1 / t2, -1 / t2;
      B << p(0) / t1, 0;
      const auto fg = zoh(A, B, units::seconds(ts));
      // a trial point of the search with time constants beyond double range: a residual the
      // search rejects, rather than a model
      if (!fg) return std::vector<double>(y.size(), 1e30);
      const Eigen::Matrix2d F = fg->F;
      const Eigen::Vector2d G = fg->G;
      // at rest at the first input: a free initial state would let the fit explain a step
      // response as the decay of an initial condition, with any gain
      const Eigen::Vector2d x0(p(0) * u[0], p(0) * u[0]);
      return detail::simulate<2>(F, G, 1, u, d, x0, p(3));
    };
    const double T = first->model.T;
    double best_cost = INFINITY;
    Eigen::VectorXd best;
    for (double split : {0.5, 0.75, 0.9}) {  // T1 + T2 = T at the start, in three ways
      Eigen::Vector4d p0(first->model.K, std::log(split * T), std::log((1 - split) * T + 1e-3 * ts), first->offset);
      auto p = detail::levenberg_marquardt(
          [&](const Eigen::VectorXd& x, Eigen::VectorXd& r) {
            const auto s = sim(x);
            for (std::size_t k = 0; k < n; ++k) r(static_cast<Eigen::Index>(k)) = s[k] - y[k];
          },
          p0, static_cast<int>(n), "identify_two_time_constants");
      if (!p || !p->allFinite()) continue;
      const auto s = sim(*p);
      double cost = 0;
      for (std::size_t k = 0; k < n; ++k) cost += (s[k] - y[k]) * (s[k] - y[k]);
      if (cost < best_cost) {
        best_cost = cost;
        best = *p;
      }
    }
    if (best.size() == 0) return std::nullopt;
    const double t1 = std::exp(best(1)), t2 = std::exp(best(2));
    return Identified<TwoTimeConstants>{{best(0), std::max(t1, t2), std::min(t1, t2)}, d, best(3), 0.0, sim(best)};
  });
}

/// The integrating motor (3.38) from PWM input u (duty minus idle) and position y, e.g. square pulses.
template <int = 0>  // compiled only where called: docs/building.md, "Compile time"
[[nodiscard]] Expected<Identified<IntegratingMotor>> identify_integrating_motor(const std::vector<double>& u,
                                                                                const std::vector<double>& y,
                                                                                units::Time<double> sample_time,
                                                                                int max_delay = 10) {
  const double ts = sample_time.value();
  if (auto e = detail::check_io(u, y, ts, max_delay, "identify_integrating_motor")) return *e;
  const std::size_t n = y.size();
  return detail::search_delays<IntegratingMotor>(y, max_delay, [&](int d) -> std::optional<Identified<IntegratingMotor>> {
    auto motor = [&](const Eigen::VectorXd& p) {  // (K, log T, initial position)
      return detail::simulate_motor(p(0), std::exp(p(1)), ts, u, d, p(2));
    };
    const Eigen::Vector3d p0 = detail::grid_start(y, ts, [&](double t) {
      Eigen::Vector3d q(1.0, std::log(t), 0.0);
      return motor(q);
    });
    auto p = detail::levenberg_marquardt(
        [&](const Eigen::VectorXd& x, Eigen::VectorXd& r) {
          const auto s = motor(x);
          for (std::size_t k = 0; k < n; ++k) r(static_cast<Eigen::Index>(k)) = s[k] - y[k];
        },
        p0, static_cast<int>(n), "identify_integrating_motor");
    if (!p || !p->allFinite()) return std::nullopt;
    return Identified<IntegratingMotor>{{(*p)(0), std::exp((*p)(1)), d * ts}, d, (*p)(2), 0.0, motor(*p)};
  });
}

/// Simulates an identified motor on new data (cross-validation) and returns the fit (3.39).
template <int = 0>  // compiled only where called: docs/building.md, "Compile time"
[[nodiscard]] Expected<double> validate_integrating_motor(const IntegratingMotor& m, const std::vector<double>& u,
                                                          const std::vector<double>& y, units::Time<double> sample_time) {
  const double ts = sample_time.value();
  if (auto e = detail::check_io(u, y, ts, 0, "validate_integrating_motor")) return *e;
  if (!(m.T > 0) || !(m.L >= 0)) return make_error(Errc::invalid_argument, "validate_integrating_motor: the model is not valid");
  const int d = static_cast<int>(std::lround(m.L / ts));
  return fit_percent(y, detail::simulate_motor(m.K, m.T, ts, u, d, y[0]));
}

/// Table 5.1: T_t (wastegate position to turbo speed), T_p (turbo speed to boost pressure) and
/// the two-time-constant model (5.3) from wastegate position to boost pressure, from one record.
struct BoostDynamics {
  Identified<FirstOrderPlusDelay> speed;     ///< (5.2): wastegate position -> turbo speed, T = T_t
  Identified<FirstOrderPlusDelay> boost;     ///< (5.1): turbo speed -> boost pressure, T = T_p
  Identified<TwoTimeConstants> total;        ///< (5.3): wastegate position -> boost pressure
};

template <int = 0>  // compiled only where called: docs/building.md, "Compile time"
[[nodiscard]] Expected<BoostDynamics> identify_boost_dynamics(const std::vector<double>& wastegate_position,
                                                              const std::vector<double>& turbo_speed,
                                                              const std::vector<double>& boost_pressure,
                                                              units::Time<double> sample_time, int max_delay = 10) {
  auto speed = identify_first_order(wastegate_position, turbo_speed, sample_time, max_delay);
  if (!speed) return make_error(speed.error().code, "identify_boost_dynamics (position to speed): " + speed.error().message);
  auto boost = identify_first_order(turbo_speed, boost_pressure, sample_time, max_delay);
  if (!boost) return make_error(boost.error().code, "identify_boost_dynamics (speed to pressure): " + boost.error().message);
  auto total = identify_two_time_constants(wastegate_position, boost_pressure, sample_time, max_delay);
  if (!total) return make_error(total.error().code, "identify_boost_dynamics (position to pressure): " + total.error().message);
  return BoostDynamics{std::move(*speed), std::move(*boost), std::move(*total)};
}

}  // namespace spool

// compiled once where SPOOL_INSTANTIATE_DESIGN is defined: spool/detail/design_instance.hpp
namespace spool {
SPOOL_DESIGN_INSTANCE(Expected<Identified<FirstOrderPlusDelay>> identify_first_order<0>(const std::vector<double>&, const std::vector<double>&, units::Time<double>, int))
SPOOL_DESIGN_INSTANCE(Expected<Identified<FirstOrderPlusDelay>> identify_step_response<0>(const std::vector<double>&, units::Time<double>, std::size_t, double, int))
SPOOL_DESIGN_INSTANCE(Expected<Identified<TwoTimeConstants>> identify_two_time_constants<0>(const std::vector<double>&, const std::vector<double>&, units::Time<double>, int))
SPOOL_DESIGN_INSTANCE(Expected<Identified<IntegratingMotor>> identify_integrating_motor<0>(const std::vector<double>&, const std::vector<double>&, units::Time<double>, int))
SPOOL_DESIGN_INSTANCE(Expected<double> validate_integrating_motor<0>(const IntegratingMotor&, const std::vector<double>&, const std::vector<double>&, units::Time<double>))
SPOOL_DESIGN_INSTANCE(Expected<BoostDynamics> identify_boost_dynamics<0>(const std::vector<double>&, const std::vector<double>&, const std::vector<double>&, units::Time<double>, int))
}  // namespace spool

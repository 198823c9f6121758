// Fitting the empirical compensator (4.35) to steady-state data, the workflow of section
// 4.4.2. Design time.
//
// The data: steady states (u_wg, m_a, N_t) at a set of wastegate settings, each measured at
// several loads (throttle, engine speed), as an engine test gives them. Samples whose
// positions lie within `position_tolerance` of each other belong to one setting.
//   1. To constant air flows: the air flows common to every setting are divided into
//      `flows` values; at each, every setting's speed and position are interpolated
//      linearly in air flow (Fig. 4.15).
//   2. Per air flow, N_t = a e^(-b u) + c (4.33): for fixed b it is linear in a and c, so a
//      scan over b with linear least squares, then Levenberg-Marquardt on all three.
//   3. The laws (4.35): a and c linear in m_a by least squares, b their mean (Fig. 4.17).
//   4. Refinement (on by default): Levenberg-Marquardt on all five parameters over every
//      sample, on the position error of the inverse (4.36), the figure the controller sees.
// The result reports the mean and maximum absolute position error |f^-1(N_t, m_a) - u| over
// the samples (Fig. 4.19), before and after the refinement.
#pragma once

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "spool/compensator/empirical_compensator.hpp"
#include "spool/expected.hpp"
#include "spool/turbo/detail/least_squares.hpp"
#include "spool/units.hpp"

namespace spool {

struct EmpiricalCompensatorSample {
  double position;  ///< u_wg, 0 closed, 1 open
  units::MassFlow<double> air_flow;
  units::AngularVelocity<double> turbo_speed;
};

struct EmpiricalFitOptions {
  int flows = 8;                    ///< constant air flows of step 1
  double position_tolerance = 0.02; ///< samples this close in position are one wastegate setting
  bool refine = true;               ///< step 4
};

/// (4.33) at one constant air flow (steps 1 and 2).
struct ConstantFlowFit {
  units::MassFlow<double> air_flow;
  double a, b, c;
};

struct EmpiricalCompensatorFit {
  EmpiricalCompensatorParameters parameters;  ///< the result
  EmpiricalCompensatorParameters laws;        ///< after step 3, before the refinement
  std::vector<ConstantFlowFit> per_flow;
  PositionError error;                        ///< of `parameters`
  PositionError laws_error;                   ///< of `laws`
};

namespace detail {

/// |f^-1(N, m) - u| of the run-time inverse over the samples.
inline PositionError position_error(const EmpiricalCompensatorParameters& p, const std::vector<EmpiricalCompensatorSample>& s) {
  // the empirical map depends on the air flow only
  return spool::position_error(EmpiricalCompensator<double>(p), s, [](const EmpiricalCompensatorSample& x) {
    return CompensatorInput<double>{x.air_flow, units::kg_per_s(0.0), units::kPa(100.0), units::kelvin(298.0)};
  });
}

/// N = a e^(-b u) + c through (u_i, N_i): scan b, linear least squares for a and c, then LM.
inline Expected<ConstantFlowFit> fit_exponential(const std::vector<double>& u, const std::vector<double>& w, double m) {
  const auto n = static_cast<Eigen::Index>(u.size());
  auto linear = [&](double b, Eigen::Vector2d& ac) {
    Eigen::MatrixXd A(n, 2);
    Eigen::VectorXd y(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      A(i, 0) = std::exp(-b * u[static_cast<std::size_t>(i)]);
      A(i, 1) = 1.0;
      y(i) = w[static_cast<std::size_t>(i)];
    }
    ac = A.colPivHouseholderQr().solve(y);
    return (A * ac - y).squaredNorm();
  };
  double best_b = 1, best = INFINITY;
  Eigen::Vector2d ac;
  for (double b = 0.02; b <= 12.0; b *= 1.05) {
    const double cost = linear(b, ac);
    if (cost < best) {
      best = cost;
      best_b = b;
    }
  }
  linear(best_b, ac);
  Eigen::Vector3d x0(ac(0), best_b, ac(1));
  auto r = levenberg_marquardt(
      [&](const Eigen::VectorXd& x, Eigen::VectorXd& res) {
        for (Eigen::Index i = 0; i < n; ++i)
          res(i) = x(0) * std::exp(-x(1) * u[static_cast<std::size_t>(i)]) + x(2) - w[static_cast<std::size_t>(i)];
      },
      x0, static_cast<int>(n), "fit_empirical_compensator (constant air flow)", LmOptions{4000, 1e-12});
  const Eigen::VectorXd x = (r && r->allFinite() && (*r)(1) > 0) ? Eigen::VectorXd(*r) : Eigen::VectorXd(x0);
  if (!(x(0) > 0) || !(x(1) > 0))
    return make_error(Errc::invalid_argument, "fit_empirical_compensator: at the air flow " + std::to_string(m) +
                                                  " kg/s the speed does not fall as the wastegate opens (a, b of (4.33) not positive)");
  return ConstantFlowFit{units::kg_per_s(m), x(0), x(1), x(2)};
}

}  // namespace detail

[[nodiscard]] inline Expected<EmpiricalCompensatorFit> fit_empirical_compensator(const std::vector<EmpiricalCompensatorSample>& samples,
                                                                                 const EmpiricalFitOptions& o = {}) {
  const std::string fn = "fit_empirical_compensator: ";
  if (o.flows < 2) return make_error(Errc::invalid_argument, fn + "at least two constant air flows are needed");
  if (!(o.position_tolerance > 0) || !std::isfinite(o.position_tolerance))
    return make_error(Errc::invalid_argument, fn + "the position tolerance must be positive");
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto& s = samples[i];
    const std::string where = fn + "sample " + std::to_string(i) + ": ";
    if (!std::isfinite(s.position) || s.position < 0 || s.position > 1)
      return make_error(Errc::invalid_argument, where + "the position must be within [0, 1]");
    if (!(s.air_flow.value() > 0) || !std::isfinite(s.air_flow.value()))
      return make_error(Errc::invalid_argument, where + "the air flow must be positive and finite");
    if (!(s.turbo_speed.value() > 0) || !std::isfinite(s.turbo_speed.value()))
      return make_error(Errc::invalid_argument, where + "the turbo speed must be positive and finite");
  }
  // the wastegate settings
  std::vector<EmpiricalCompensatorSample> sorted = samples;
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.position < b.position; });
  std::vector<std::vector<EmpiricalCompensatorSample>> settings;
  for (const auto& s : sorted) {
    if (settings.empty() || s.position - settings.back().back().position > o.position_tolerance) settings.emplace_back();
    settings.back().push_back(s);
  }
  if (settings.size() < 3)
    return make_error(Errc::invalid_argument, fn + "the samples hold " + std::to_string(settings.size()) +
                                                  " wastegate settings; (4.33) needs at least 3");
  double m_lo = 0, m_hi = INFINITY, m_min = INFINITY, m_max = 0;
  for (auto& set : settings) {
    std::sort(set.begin(), set.end(), [](const auto& a, const auto& b) { return a.air_flow.value() < b.air_flow.value(); });
    if (set.size() < 2 || !(set.back().air_flow.value() > set.front().air_flow.value()))
      return make_error(Errc::invalid_argument, fn + "the wastegate setting near u = " + std::to_string(set.front().position) +
                                                    " has fewer than two distinct air flows");
    m_lo = std::max(m_lo, set.front().air_flow.value());
    m_hi = std::min(m_hi, set.back().air_flow.value());
    m_min = std::min(m_min, set.front().air_flow.value());
    m_max = std::max(m_max, set.back().air_flow.value());
  }
  if (!(m_hi > m_lo))
    return make_error(Errc::invalid_argument, fn + "the wastegate settings share no air-flow range to interpolate in");

  // steps 1 and 2
  EmpiricalCompensatorFit fit{};
  for (int k = 0; k < o.flows; ++k) {
    const double m = m_lo + (m_hi - m_lo) * k / (o.flows - 1);
    std::vector<double> u, w;
    for (const auto& set : settings) {
      std::size_t j = 1;
      while (j + 1 < set.size() && set[j].air_flow.value() < m) ++j;
      const auto& p0 = set[j - 1];
      const auto& p1 = set[j];
      const double dm = p1.air_flow.value() - p0.air_flow.value();
      const double t = dm > 0 ? std::clamp((m - p0.air_flow.value()) / dm, 0.0, 1.0) : 0.0;
      u.push_back(p0.position + t * (p1.position - p0.position));
      w.push_back(p0.turbo_speed.value() + t * (p1.turbo_speed.value() - p0.turbo_speed.value()));
    }
    auto f = detail::fit_exponential(u, w, m);
    if (!f) return f.error();
    fit.per_flow.push_back(*f);
  }
  // step 3
  const auto nf = static_cast<Eigen::Index>(fit.per_flow.size());
  Eigen::MatrixXd A(nf, 2);
  Eigen::VectorXd ya(nf), yc(nf);
  double b = 0;
  for (Eigen::Index i = 0; i < nf; ++i) {
    const auto& f = fit.per_flow[static_cast<std::size_t>(i)];
    A.row(i) << f.air_flow.value(), 1.0;
    ya(i) = f.a;
    yc(i) = f.c;
    b += f.b / static_cast<double>(nf);
  }
  const Eigen::Vector2d a = A.colPivHouseholderQr().solve(ya), c = A.colPivHouseholderQr().solve(yc);
  fit.laws = {a(0), a(1), b, c(0), c(1), units::kg_per_s(m_min), units::kg_per_s(m_max)};
  if (auto checked = design_empirical_compensator<double>(fit.laws); !checked)
    return make_error(checked.error().code, fn + "the laws of step 3 are not usable: " + checked.error().message);
  fit.laws_error = detail::position_error(fit.laws, samples);
  fit.parameters = fit.laws;
  fit.error = fit.laws_error;

  // step 4
  if (o.refine) {
    const auto n = static_cast<int>(samples.size());
    auto params = [&](const Eigen::VectorXd& x) {
      return EmpiricalCompensatorParameters{x(0), x(1), x(2), x(3), x(4), fit.laws.min_air_flow, fit.laws.max_air_flow};
    };
    auto r = detail::levenberg_marquardt(
        [&](const Eigen::VectorXd& x, Eigen::VectorXd& res) {
          for (int i = 0; i < n; ++i) {
            const auto& s = samples[static_cast<std::size_t>(i)];
            const double m = s.air_flow.value();
            const double arg = (s.turbo_speed.value() - x(3) * m - x(4)) / (x(0) * m + x(1));
            res(i) = arg > 0 ? std::clamp(-std::log(arg) / x(2), -0.5, 1.5) - s.position : 1.0;
          }
        },
        Eigen::VectorXd((Eigen::VectorXd(5) << a(0), a(1), b, c(0), c(1)).finished()), n, "fit_empirical_compensator (refinement)",
        detail::LmOptions{20000, 1e-12});
    if (r && r->allFinite()) {
      const auto refined = params(*r);
      if (design_empirical_compensator<double>(refined)) {
        const auto e = detail::position_error(refined, samples);
        if (e.mean < fit.error.mean) {
          fit.parameters = refined;
          fit.error = e;
        }
      }
    }
  }
  return fit;
}

}  // namespace spool

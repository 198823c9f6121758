// Fitting the compressor models of spool/turbo/compressor.hpp to a map. Design time.
//
// Basic ellipse: (Phi/k1)^2 + (Psi/k2)^2 = 1 is linear in 1/k1^2 and 1/k2^2: linear least
//   squares on the map's (Phi, Psi), then Levenberg-Marquardt on the relative mass-flow error.
// Extended ellipse: the 15 parameters are found in three stages, because the model is
//   sensitive to its starting values (Leufven 2013):
//   1. per speed line, (m_Z, Pi_Z, m_C, Pi_C, C) of (3.18) by Levenberg-Marquardt, started
//      from the line's own data: its highest pressure ratio and the flow there, its largest
//      flow, and C = 2 (an ellipse);
//   2. the speed laws (3.13)-(3.17) fitted to those per-line values (power laws by a grid
//      over the exponent with linear least squares for the rest, then Levenberg-Marquardt;
//      the kink c5 of (3.13) started at the median line);
//   3. all 15 parameters together by Levenberg-Marquardt on the relative mass-flow error
//      of every map point, restarted from perturbations of the best point so far (the
//      error surface has many local minima on a map of few points per line).
// Efficiency (3.19)-(3.20): centred at the map's best point, Q_eta by linear least squares
//   (eta_max - eta = chi^T Q chi is linear in Q11, Q12, Q22), then Levenberg-Marquardt on
//   all six parameters. eta_min is the map's lowest efficiency less 0.1.
// Every fit reports the mean and maximum relative error (3.1) of its output over the map.
#pragma once

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>
#include <cstdint>

#include "spool/expected.hpp"
#include "spool/maps/map_data.hpp"
#include "spool/turbo/compressor.hpp"
#include "spool/turbo/detail/least_squares.hpp"

namespace spool {

using FitError = detail::RelativeError;

template <class Model>
struct FitResult {
  Model model;
  FitError error;  ///< relative error (3.1) of the modelled quantity over the map's points
};

namespace detail {

inline std::optional<Error> check_compressor_map(const CompressorMap& map, const char* fn) {
  if (map.lines.size() < 2)
    return make_error(Errc::invalid_argument, std::string(fn) + ": " + map.source + ": at least two speed lines are needed");
  for (const auto& line : map.lines) {
    if (line.points.size() < 3)
      return make_error(Errc::invalid_argument, std::string(fn) + ": " + map.source + ": a speed line has fewer than 3 points");
    if (!(line.corrected_speed.value() > 0) || !std::isfinite(line.corrected_speed.value()))
      return make_error(Errc::invalid_argument, std::string(fn) + ": " + map.source + ": a speed is not positive");
    for (const auto& p : line.points)
      if (!(p.corrected_mass_flow.value() > 0) || !(p.pressure_ratio > 0) || !std::isfinite(p.pressure_ratio) ||
          !std::isfinite(p.corrected_mass_flow.value()) || !(p.efficiency > 0) || !(p.efficiency <= 1))
        return make_error(Errc::invalid_argument, std::string(fn) + ": " + map.source + ": a point is out of range");
  }
  return std::nullopt;
}

struct MapExtent {
  double max_speed = 0, max_pressure_ratio = 0;
};
inline MapExtent extent(const CompressorMap& map) {
  MapExtent e;
  for (const auto& l : map.lines) {
    e.max_speed = std::max(e.max_speed, l.corrected_speed.value());
    for (const auto& p : l.points) e.max_pressure_ratio = std::max(e.max_pressure_ratio, p.pressure_ratio);
  }
  return e;
}

template <class F>
FitError compressor_flow_error(const CompressorMap& map, F&& model_flow) {
  std::vector<double> model, data;
  for (const auto& l : map.lines)
    for (const auto& p : l.points) {
      model.push_back(model_flow(l.corrected_speed.value(), p.pressure_ratio));
      data.push_back(p.corrected_mass_flow.value());
    }
  return relative_error(model, data);
}

inline int count_points(const CompressorMap& map) {
  int n = 0;
  for (const auto& l : map.lines) n += static_cast<int>(l.points.size());
  return n;
}

}  // namespace detail

/// Basic ellipse (3.9)-(3.11) for a compressor of diameter D, evaluated at the map's reference conditions.
[[nodiscard]] inline Expected<FitResult<BasicEllipseCompressor<double>>> fit_basic_ellipse(
    const CompressorMap& map, units::Length<double> diameter, const Gas<double>& gas = air<double>()) {
  if (auto e = detail::check_compressor_map(map, "fit_basic_ellipse")) return *e;
  if (!(diameter.value() > 0)) return make_error(Errc::invalid_argument, "fit_basic_ellipse: the diameter must be positive");
  const auto p_ref = map.reference.pressure;
  const auto t_ref = map.reference.temperature;
  std::vector<double> phi, psi;
  for (const auto& l : map.lines)
    for (const auto& p : l.points) {
      psi.push_back(head_parameter(p.pressure_ratio, t_ref, l.corrected_speed, diameter, gas));
      phi.push_back(flow_parameter(p.corrected_mass_flow, p_ref, t_ref, l.corrected_speed, diameter, gas));
    }
  const auto n = static_cast<Eigen::Index>(phi.size());
  Eigen::MatrixXd A(n, 2);
  Eigen::VectorXd y = Eigen::VectorXd::Ones(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    A(i, 0) = phi[static_cast<std::size_t>(i)] * phi[static_cast<std::size_t>(i)];
    A(i, 1) = psi[static_cast<std::size_t>(i)] * psi[static_cast<std::size_t>(i)];
  }
  const Eigen::VectorXd ab = detail::weighted_least_squares(A, y, Eigen::VectorXd::Ones(n));
  if (!(ab(0) > 0) || !(ab(1) > 0))
    return make_error(Errc::not_converged, "fit_basic_ellipse: " + map.source + ": the map's (Phi, Psi) do not lie on an ellipse");
  BasicEllipseCompressor<double> model{1.0 / std::sqrt(ab(0)), 1.0 / std::sqrt(ab(1)), diameter, gas};
  // refine on the relative mass-flow error
  auto flow = [&](const BasicEllipseCompressor<double>& m, double w, double pi) {
    return m.mass_flow(p_ref, t_ref, units::rad_per_s(w), pi).value();
  };
  auto refined = detail::levenberg_marquardt(
      [&](const Eigen::VectorXd& x, Eigen::VectorXd& r) {
        BasicEllipseCompressor<double> m{x(0), std::max(x(1), 1e-9), diameter, gas};
        Eigen::Index i = 0;
        for (const auto& l : map.lines)
          for (const auto& p : l.points)
            r(i++) = flow(m, l.corrected_speed.value(), p.pressure_ratio) / p.corrected_mass_flow.value() - 1.0;
      },
      Eigen::Vector2d(model.k1, model.k2), static_cast<int>(n), "fit_basic_ellipse");
  if (refined) {
    BasicEllipseCompressor<double> m{(*refined)(0), (*refined)(1), diameter, gas};
    const auto e_ref = detail::compressor_flow_error(map, [&](double w, double pi) { return flow(m, w, pi); });
    const auto e_ls = detail::compressor_flow_error(map, [&](double w, double pi) { return flow(model, w, pi); });
    if (e_ref.mean < e_ls.mean && m.k2 > 0) model = m;
  }
  const auto err = detail::compressor_flow_error(map, [&](double w, double pi) { return flow(model, w, pi); });
  return FitResult<BasicEllipseCompressor<double>>{model, err};
}

/// Extended ellipse (3.12)-(3.18), normalised to the map's highest corrected speed and pressure ratio.
[[nodiscard]] inline Expected<FitResult<ExtendedEllipseCompressor<double>>> fit_extended_ellipse(const CompressorMap& map) {
  if (auto e = detail::check_compressor_map(map, "fit_extended_ellipse")) return *e;
  const auto ext = detail::extent(map);
  const double pi_max = ext.max_pressure_ratio;

  // ---- stage 1: each speed line on its own
  struct LineFit {
    double n, m_z, pi_z, m_c, pi_c, cexp;
  };
  std::vector<LineFit> lines;
  for (const auto& l : map.lines) {
    const auto& pts = l.points;
    std::size_t top = 0;
    for (std::size_t i = 1; i < pts.size(); ++i)
      if (pts[i].pressure_ratio > pts[top].pressure_ratio) top = i;
    std::vector<const CompressorMapPoint*> right;  // the part of the line the ellipse describes
    for (const auto& p : pts)
      if (p.corrected_mass_flow.value() >= pts[top].corrected_mass_flow.value()) right.push_back(&p);
    double m_max = 0, pi_min = INFINITY;
    for (auto* p : right) {
      m_max = std::max(m_max, p->corrected_mass_flow.value());
      pi_min = std::min(pi_min, p->pressure_ratio);
    }
    const double span = pts[top].pressure_ratio - pi_min;
    Eigen::VectorXd x0(5);
    x0 << pts[top].corrected_mass_flow.value(), pts[top].pressure_ratio + 0.02 * span, m_max * 1.02,
        pi_min - 0.3 * span, 2.0;
    auto per_line = [&](const Eigen::VectorXd& x, double pi) {
      const double f = std::max((pi - x(3)) / (x(1) - x(3)), 0.0);
      const double c = std::max(x(4), 1e-3);
      return x(0) + (x(2) - x(0)) * std::pow(std::max(0.01, 1.0 - std::pow(f, c)), 1.0 / c);
    };
    LineFit fit{l.corrected_speed.value() / ext.max_speed, x0(0), x0(1), x0(2), x0(3), x0(4)};
    if (right.size() >= 5) {
      auto r = detail::levenberg_marquardt(
          [&](const Eigen::VectorXd& x, Eigen::VectorXd& res) {
            for (std::size_t i = 0; i < right.size(); ++i)
              res(static_cast<Eigen::Index>(i)) =
                  per_line(x, right[i]->pressure_ratio) / right[i]->corrected_mass_flow.value() - 1.0;
          },
          x0, static_cast<int>(right.size()), "fit_extended_ellipse (speed line)");
      if (r && r->allFinite() && (*r)(1) > (*r)(3)) fit = {fit.n, (*r)(0), (*r)(1), (*r)(2), (*r)(3), (*r)(4)};
    }
    lines.push_back(fit);
  }

  // ---- stage 2: speed laws through the per-line values
  std::vector<double> n, m_z, pi_z_norm, m_c, pi_c, cexp;
  for (const auto& f : lines) {
    n.push_back(f.n);
    m_z.push_back(f.m_z);
    pi_z_norm.push_back((f.pi_z - 1.0) / pi_max);
    m_c.push_back(f.m_c);
    pi_c.push_back(f.pi_c);
    cexp.push_back(f.cexp);
  }
  auto mz = detail::fit_power_law(n, m_z, "fit_extended_ellipse (zero-slope flow)", false);
  auto piz = detail::fit_power_law(n, pi_z_norm, "fit_extended_ellipse (zero-slope pressure ratio)", false);
  auto pic = detail::fit_power_law(n, pi_c, "fit_extended_ellipse (choke pressure ratio)");
  auto cc = detail::fit_power_law(n, cexp, "fit_extended_ellipse (exponent)");
  if (!mz) return mz.error();
  if (!piz) return piz.error();
  if (!pic) return pic.error();
  if (!cc) return cc.error();
  // (3.13): power law below the kink c5, the tangent-continuous line above it
  std::vector<double> sorted_n = n;
  std::sort(sorted_n.begin(), sorted_n.end());
  const double c5_0 = sorted_n.size() >= 5 ? sorted_n[sorted_n.size() / 2] : 2.0;
  std::vector<double> n_low, m_low;
  for (std::size_t i = 0; i < n.size(); ++i)
    if (n[i] <= c5_0 + 1e-12) {
      n_low.push_back(n[i]);
      m_low.push_back(m_c[i]);
    }
  auto mc_low = detail::fit_power_law(n_low.size() >= 3 ? n_low : n, n_low.size() >= 3 ? m_low : m_c,
                                      "fit_extended_ellipse (choke flow)");
  if (!mc_low) return mc_low.error();
  const double m5 = mc_low->a + mc_low->b * std::pow(c5_0, mc_low->e);
  double num = 0, den = 0;
  for (std::size_t i = 0; i < n.size(); ++i)
    if (n[i] > c5_0) {
      num += (n[i] - c5_0) * (m_c[i] - m5);
      den += (n[i] - c5_0) * (n[i] - c5_0);
    }
  const double c4_0 = den > 0 ? num / den : mc_low->b * mc_low->e * std::pow(c5_0, mc_low->e - 1.0);
  Eigen::VectorXd mc0(5);
  mc0 << mc_low->a, mc_low->b, mc_low->e, c4_0, c5_0;
  auto choke_flow = [](const Eigen::VectorXd& c, double x) {
    const double c0 = c(0) + c(1) * std::pow(c(4), c(2)) - c(3) * c(4);
    return x <= c(4) ? c(0) + c(1) * std::pow(x, c(2)) : c0 + c(3) * x;
  };
  if (n.size() >= 5) {
    auto mc = detail::levenberg_marquardt(
        [&](const Eigen::VectorXd& c, Eigen::VectorXd& r) {
          for (std::size_t i = 0; i < n.size(); ++i) r(static_cast<Eigen::Index>(i)) = choke_flow(c, n[i]) - m_c[i];
        },
        mc0, static_cast<int>(n.size()), "fit_extended_ellipse (choke flow)");
    if (mc && mc->allFinite()) mc0 = *mc;
  }

  ExtendedEllipseCompressor<double> model{
      {mc0(0), mc0(1), mc0(2), mc0(3), mc0(4), pic->a, pic->b, pic->e, mz->b, mz->e, piz->b, piz->e, cc->a, cc->b, cc->e},
      units::rad_per_s(ext.max_speed),
      pi_max,
      map.reference.pressure,
      map.reference.temperature};

  // ---- stage 3: all 15 together on the relative mass-flow error of every point; the surface
  // has many local minima, so the search restarts 29 times from the best so far with every
  // parameter perturbed by up to +-10 % (a fixed pseudo-random sequence: the same result on
  // every machine), and keeps the best
  const int n_points = detail::count_points(map);
  auto error_of = [&](const ExtendedEllipseCompressor<double>& m) {
    return detail::compressor_flow_error(
        map, [&](double w, double pi) { return m.corrected_mass_flow_at(w / ext.max_speed, pi); });
  };
  auto refine = [&](ExtendedEllipseCompressor<double> m) {
    auto residuals = [&](const Eigen::VectorXd& x, Eigen::VectorXd& r) {
      ExtendedEllipseCompressor<double> t = m;
      for (int i = 0; i < 15; ++i) t.c[static_cast<std::size_t>(i)] = x(i);
      Eigen::Index k = 0;
      for (const auto& l : map.lines)
        for (const auto& p : l.points)
          r(k++) = t.corrected_mass_flow_at(l.corrected_speed.value() / ext.max_speed, p.pressure_ratio) /
                       p.corrected_mass_flow.value() - 1.0;
    };
    Eigen::VectorXd x0(15);
    for (int i = 0; i < 15; ++i) x0(i) = m.c[static_cast<std::size_t>(i)];
    auto x = detail::levenberg_marquardt(residuals, x0, n_points, "fit_extended_ellipse");
    if (x && x->allFinite())
      for (int i = 0; i < 15; ++i) m.c[static_cast<std::size_t>(i)] = (*x)(i);
    return m;
  };
  std::uint64_t seed = 0x9e3779b97f4a7c15ULL;
  auto uniform = [&seed]() {  // splitmix64
    seed += 0x9e3779b97f4a7c15ULL;
    std::uint64_t z = seed;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  };
  FitError err = error_of(model);
  ExtendedEllipseCompressor<double> best = model;
  for (int trial = 0; trial < 30; ++trial) {
    ExtendedEllipseCompressor<double> start = trial == 0 ? model : best;
    if (trial > 0)
      for (auto& ci : start.c) ci *= 1.0 + 0.2 * (uniform() - 0.5);
    const auto m = refine(start);
    const FitError e = error_of(m);
    if (e.mean < err.mean) {
      best = m;
      err = e;
    }
  }
  model = best;
  return FitResult<ExtendedEllipseCompressor<double>>{model, err};
}

/// Whether an extended ellipse holds together from normalised corrected speed `min_speed` to
/// `max_speed`: its zero-slope line above its choke line, Pi_Z(n) > Pi_C(n), at every speed
/// (checked at 501 evenly spaced speeds). A fit can follow every point of its map and still cross the two
/// lines below the map's slowest speed line; there (3.18) falls from the choke flow to the
/// floor of its shape and the flow jumps with the speed, so that an engine model built on it
/// has no steady state at low turbo speed. An error names the lowest and the highest of the
/// speeds checked where the lines are crossed.
[[nodiscard]] inline std::optional<Error> check_extended_ellipse(const ExtendedEllipseCompressor<double>& model,
                                                                 double min_speed = 0.02, double max_speed = 1.0) {
  if (!(min_speed >= 0 && min_speed < max_speed) || !std::isfinite(max_speed))
    return make_error(Errc::invalid_argument, "check_extended_ellipse: the speed range is empty");
  double first = NAN, last = NAN;
  for (int i = 0; i <= 500; ++i) {
    const double n = min_speed + (max_speed - min_speed) * static_cast<double>(i) / 500.0;
    const auto l = model.lines(n);
    if (!(l.zero_slope_pressure_ratio > l.choke_pressure_ratio)) {
      if (std::isnan(first)) first = n;
      last = n;
    }
  }
  if (!std::isnan(first))
    return make_error(Errc::invalid_argument, "check_extended_ellipse: the zero-slope line is not above the choke line "
                                              "(Pi_Z <= Pi_C) at normalised corrected speeds from " +
                                                  std::to_string(first) + " to " + std::to_string(last) +
                                                  " (the lowest and the highest where it is not)");
  return std::nullopt;
}

/// Efficiency (3.19)-(3.20).
[[nodiscard]] inline Expected<FitResult<CompressorEfficiency<double>>> fit_compressor_efficiency(const CompressorMap& map) {
  if (auto e = detail::check_compressor_map(map, "fit_compressor_efficiency")) return *e;
  std::vector<const CompressorMapPoint*> pts;
  for (const auto& l : map.lines)
    for (const auto& p : l.points) pts.push_back(&p);
  const auto best = *std::max_element(pts.begin(), pts.end(),
                                      [](auto* a, auto* b) { return a->efficiency < b->efficiency; });
  double eta_min = 1.0;
  for (auto* p : pts) eta_min = std::min(eta_min, p->efficiency);
  eta_min = std::max(eta_min - 0.1, 0.0);
  const double m0 = best->corrected_mass_flow.value();
  const double x20 = std::sqrt(best->pressure_ratio - 1.0) + 1.0;
  const double eta0 = best->efficiency;
  const auto n = static_cast<Eigen::Index>(pts.size());
  Eigen::MatrixXd A(n, 3);
  Eigen::VectorXd y(n), w(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto* p = pts[static_cast<std::size_t>(i)];
    const double x1 = p->corrected_mass_flow.value() - m0;
    const double x2 = std::sqrt(std::max(p->pressure_ratio - 1.0, 0.0)) + 1.0 - x20;
    A.row(i) << x1 * x1, 2 * x1 * x2, x2 * x2;
    y(i) = eta0 - p->efficiency;
    w(i) = 1.0 / p->efficiency;
  }
  const Eigen::VectorXd q = detail::weighted_least_squares(A, y, w);
  auto eval = [](const Eigen::VectorXd& x, double m, double pi) {
    CompressorEfficiency<double> e{x(0), x(1), x(2), 0.0, x(3), x(4), x(5)};
    return e.max_efficiency - (e.q11 * (m - e.max_efficiency_flow) * (m - e.max_efficiency_flow) +
                               2 * e.q12 * (m - e.max_efficiency_flow) * (std::sqrt(std::max(pi - 1, 0.0)) + 1 - e.max_efficiency_ratio) +
                               e.q22 * std::pow(std::sqrt(std::max(pi - 1, 0.0)) + 1 - e.max_efficiency_ratio, 2));
  };
  Eigen::VectorXd x0(6);
  x0 << m0, x20, eta0, q(0), q(1), q(2);
  auto r = detail::levenberg_marquardt(
      [&](const Eigen::VectorXd& x, Eigen::VectorXd& res) {
        for (Eigen::Index i = 0; i < n; ++i) {
          const auto* p = pts[static_cast<std::size_t>(i)];
          res(i) = eval(x, p->corrected_mass_flow.value(), p->pressure_ratio) / p->efficiency - 1.0;
        }
      },
      x0, static_cast<int>(n), "fit_compressor_efficiency");
  const Eigen::VectorXd x = (r && r->allFinite()) ? *r : x0;
  CompressorEfficiency<double> model{x(0), x(1), x(2), eta_min, x(3), x(4), x(5)};
  if (!(model.q11 > 0) || !(model.q11 * model.q22 - model.q12 * model.q12 > 0))
    return make_error(Errc::not_positive_definite,
                      "fit_compressor_efficiency: " + map.source + ": the fitted Q_eta is not positive definite");
  std::vector<double> mod, dat;
  for (auto* p : pts) {
    mod.push_back(model.efficiency_at(p->corrected_mass_flow.value(), p->pressure_ratio));
    dat.push_back(p->efficiency);
  }
  return FitResult<CompressorEfficiency<double>>{model, detail::relative_error(mod, dat)};
}

}  // namespace spool

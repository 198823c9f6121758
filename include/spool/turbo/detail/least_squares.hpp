// Least-squares machinery of the map fitting: linear (weighted) least squares and a
// Levenberg-Marquardt wrapper around Eigen's unsupported NonLinearOptimization module
// (Moré's MINPACK lmder with a central-difference Jacobian from NumericalDiff).
#pragma once

#include <Eigen/Dense>
#include <unsupported/Eigen/NonLinearOptimization>
#include <unsupported/Eigen/NumericalDiff>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "spool/expected.hpp"
#include "spool/detail/design_instance.hpp"

namespace spool::detail {

/// Residual function: x (parameters) -> r (one residual per data point).
using Residuals = std::function<void(const Eigen::VectorXd& x, Eigen::VectorXd& r)>;

struct LmFunctor {
  using Scalar = double;
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };

  Residuals f;
  int n_inputs, n_values;
  int inputs() const { return n_inputs; }
  int values() const { return n_values; }
  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& r) const {
    f(x, r);
    for (Eigen::Index i = 0; i < r.size(); ++i)
      if (!std::isfinite(r(i))) r(i) = 1e6;  // keep the search out of undefined regions
    return 0;
  }
};

struct LmOptions {
  int max_evaluations = 20000;
  double tolerance = 1e-15;
};

/// Minimises sum r(x)^2 from x0. Returns the parameters, or not_converged / not_finite.
template <int = 0>  // compiled only where called: docs/building.md, "Compile time"
[[nodiscard]] Expected<Eigen::VectorXd> levenberg_marquardt(const Residuals& f, Eigen::VectorXd x0, int n_values,
                                                            const char* what, const LmOptions& o = {}) {
  if (n_values < x0.size())
    return make_error(Errc::invalid_argument, std::string(what) + ": fewer data points (" + std::to_string(n_values) +
                                                  ") than parameters (" + std::to_string(x0.size()) + ")");
  LmFunctor functor{f, static_cast<int>(x0.size()), n_values};
  Eigen::NumericalDiff<LmFunctor, Eigen::Central> numdiff(functor);
  Eigen::LevenbergMarquardt<Eigen::NumericalDiff<LmFunctor, Eigen::Central>> lm(numdiff);
  lm.parameters.maxfev = o.max_evaluations;
  lm.parameters.ftol = o.tolerance;
  lm.parameters.xtol = o.tolerance;
  const auto status = lm.minimize(x0);
  if (!x0.allFinite()) return make_error(Errc::not_finite, std::string(what) + ": the fit diverged");
  if (status == Eigen::LevenbergMarquardtSpace::ImproperInputParameters)
    return make_error(Errc::invalid_argument, std::string(what) + ": improper input to Levenberg-Marquardt");
  if (status == Eigen::LevenbergMarquardtSpace::TooManyFunctionEvaluation)
    return make_error(Errc::not_converged, std::string(what) + ": Levenberg-Marquardt reached " +
                                               std::to_string(o.max_evaluations) + " evaluations");
  return x0;
}

/// Weighted linear least squares: min || W (A x - y) ||, W = diag(w).
[[nodiscard]] inline Eigen::VectorXd weighted_least_squares(const Eigen::MatrixXd& A, const Eigen::VectorXd& y,
                                                            const Eigen::VectorXd& w) {
  const Eigen::MatrixXd Aw = w.asDiagonal() * A;
  const Eigen::VectorXd yw = w.asDiagonal() * y;
  return Aw.colPivHouseholderQr().solve(yw);
}

/// Mean and maximum of |model - data| / |data| (3.1).
struct RelativeError {
  double mean = 0;
  double max = 0;
};

[[nodiscard]] inline RelativeError relative_error(const std::vector<double>& model, const std::vector<double>& data) {
  RelativeError e;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const double r = std::abs(model[i] - data[i]) / std::abs(data[i]);
    e.mean += r;
    e.max = std::max(e.max, r);
  }
  if (!data.empty()) e.mean /= static_cast<double>(data.size());
  return e;
}

/// y = a + b x^e: a grid over e with linear least squares for (a, b), then Levenberg-Marquardt.
struct PowerLaw {
  double a, b, e;
};

template <int = 0>  // compiled only where called: docs/building.md, "Compile time"
[[nodiscard]] Expected<PowerLaw> fit_power_law(const std::vector<double>& x, const std::vector<double>& y,
                                               const char* what, bool with_offset = true) {
  const auto n = static_cast<Eigen::Index>(x.size());
  if (n < (with_offset ? 3 : 2))
    return make_error(Errc::invalid_argument, std::string(what) + ": too few points for a power law");
  PowerLaw best{0, 0, 1};
  double best_cost = INFINITY;
  for (double e = 0.1; e <= 8.0; e += 0.05) {
    Eigen::MatrixXd A(n, with_offset ? 2 : 1);
    Eigen::VectorXd yy(n), w = Eigen::VectorXd::Ones(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      if (with_offset) A(i, 0) = 1.0;
      A(i, with_offset ? 1 : 0) = std::pow(x[static_cast<std::size_t>(i)], e);
      yy(i) = y[static_cast<std::size_t>(i)];
    }
    const Eigen::VectorXd p = weighted_least_squares(A, yy, w);
    const double cost = (A * p - yy).squaredNorm();
    if (cost < best_cost) {
      best_cost = cost;
      best = with_offset ? PowerLaw{p(0), p(1), e} : PowerLaw{0.0, p(0), e};
    }
  }
  Eigen::VectorXd x0(with_offset ? 3 : 2);
  if (with_offset)
    x0 << best.a, best.b, best.e;
  else
    x0 << best.b, best.e;
  auto r = levenberg_marquardt(
      [&](const Eigen::VectorXd& p, Eigen::VectorXd& res) {
        for (Eigen::Index i = 0; i < n; ++i) {
          const double xi = x[static_cast<std::size_t>(i)];
          res(i) = (with_offset ? p(0) + p(1) * std::pow(xi, p(2)) : p(0) * std::pow(xi, p(1))) -
                   y[static_cast<std::size_t>(i)];
        }
      },
      x0, static_cast<int>(n), what);
  if (!r) return r.error();
  const Eigen::VectorXd& p = *r;
  return with_offset ? PowerLaw{p(0), p(1), p(2)} : PowerLaw{0.0, p(0), p(1)};
}

}  // namespace spool::detail

// compiled once where SPOOL_INSTANTIATE_DESIGN is defined: spool/detail/design_instance.hpp
namespace spool {
SPOOL_DESIGN_INSTANCE(Expected<Eigen::VectorXd> detail::levenberg_marquardt<0>(const detail::Residuals&, Eigen::VectorXd, int, const char*, const detail::LmOptions&))
SPOOL_DESIGN_INSTANCE(Expected<detail::PowerLaw> detail::fit_power_law<0>(const std::vector<double>&, const std::vector<double>&, const char*, bool))
}  // namespace spool

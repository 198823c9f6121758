// Zero-order-hold discretisation of a continuous state-space model, and Van Loan's
// discretisation of continuous process noise. Design time.
//
//   expm([A Ts, B Ts; 0, 0]) = [F, G; 0, I]                                  (4.49)
//
// (Gustafsson 2012; the same augmented-matrix form as MATLAB's c2d(sys, Ts, 'zoh') and
// scipy.signal.cont2discrete(..., method='zoh')). It needs no inverse of A, so it stays
// exact when A is singular, as for the actuator motor of (3.38) with its pole at 0.
//
// Van Loan (1978), "Computing integrals involving the matrix exponential":
//   expm([-A, Qc; 0, A^T] Ts) = [M11, M12; 0, M22],   F = M22^T,   Qd = F M12
// is Qd = int_0^Ts e^(A t) Qc e^(A^T t) dt, the covariance of the discrete process
// noise for continuous white noise of intensity Qc entering as x' = A x + w.
//
// The exponential is Eigen's MatrixFunctions (scaling and squaring with Padé, Higham 2005).
#pragma once

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <string>

#include "spool/expected.hpp"
#include "spool/linalg/detail/checks.hpp"
#include "spool/units.hpp"
#include "spool/detail/design_instance.hpp"

namespace spool {

/// x' = A x + B u, y = C x + D u.
struct ContinuousModel {
  Eigen::MatrixXd A, B, C, D;
};

/// x[k+1] = F x[k] + G u[k], y[k] = H x[k] + J u[k], with sample time Ts (seconds).
struct DiscreteModel {
  Eigen::MatrixXd F, G, H, J;
  double Ts;
};

namespace detail {
inline std::optional<Error> check_sample_time(double ts, const char* fn) {
  if (!std::isfinite(ts)) return make_error(Errc::not_finite, std::string(fn) + ": the sample time is not finite");
  if (!(ts > 0.0)) return make_error(Errc::invalid_argument, std::string(fn) + ": the sample time must be positive");
  return std::nullopt;
}

inline std::optional<Error> check_model(const ContinuousModel& m, const char* fn) {
  const auto n = m.A.rows();
  if (m.A.cols() != n) return make_error(Errc::size_mismatch, std::string(fn) + ": A is " + dims(m.A) + ", not square");
  if (m.B.rows() != n)
    return make_error(Errc::size_mismatch, std::string(fn) + ": B has " + std::to_string(m.B.rows()) +
                                               " rows, A has " + std::to_string(n));
  if (m.C.cols() != n)
    return make_error(Errc::size_mismatch, std::string(fn) + ": C has " + std::to_string(m.C.cols()) +
                                               " columns, A has " + std::to_string(n));
  if (m.D.rows() != m.C.rows() || m.D.cols() != m.B.cols())
    return make_error(Errc::size_mismatch, std::string(fn) + ": D is " + dims(m.D) + ", expected " +
                                               std::to_string(m.C.rows()) + "x" + std::to_string(m.B.cols()));
  for (auto [mat, name] : {std::pair{&m.A, "A"}, {&m.B, "B"}, {&m.C, "C"}, {&m.D, "D"}})
    if (auto e = check_finite(*mat, fn, name)) return e;
  return std::nullopt;
}
}  // namespace detail

/// The ZOH pair (F, G) of (4.49) for x' = A x + B u at sample time Ts.
struct ZohResult {
  Eigen::MatrixXd F, G;
};

template <int = 0>  // compiled only where called: docs/building.md, "Compile time"
[[nodiscard]] Expected<ZohResult> zoh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                      units::Time<double> sample_time) {
  const double ts = sample_time.value();
  if (auto e = detail::check_sample_time(ts, "zoh")) return *e;
  const auto n = A.rows(), m = B.cols();
  if (A.cols() != n) return make_error(Errc::size_mismatch, "zoh: A is " + detail::dims(A) + ", not square");
  if (B.rows() != n)
    return make_error(Errc::size_mismatch, "zoh: B has " + std::to_string(B.rows()) + " rows, A has " + std::to_string(n));
  if (auto e = detail::check_finite(A, "zoh", "A")) return *e;
  if (auto e = detail::check_finite(B, "zoh", "B")) return *e;

  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = A * ts;
  M.topRightCorner(n, m) = B * ts;
  const Eigen::MatrixXd E = M.exp();
  if (!E.allFinite()) return make_error(Errc::not_finite, "zoh: the matrix exponential overflowed (A Ts too large)");
  return ZohResult{E.topLeftCorner(n, n), E.topRightCorner(n, m)};
}

/// c2d(sys, Ts, 'zoh'): the whole model, with C and D carried over.
template <int = 0>  // compiled only where called: docs/building.md, "Compile time"
[[nodiscard]] Expected<DiscreteModel> c2d(const ContinuousModel& sys, units::Time<double> sample_time) {
  if (auto e = detail::check_model(sys, "c2d")) return *e;
  auto fg = zoh(sys.A, sys.B, sample_time);
  if (!fg) return fg.error();
  return DiscreteModel{std::move(fg->F), std::move(fg->G), sys.C, sys.D, sample_time.value()};
}

/// Van Loan's method: the discrete process-noise covariance Qd for x' = A x + w,
/// E[w(t) w(s)^T] = Qc delta(t - s), sampled at Ts. Qc must be symmetric positive semidefinite.
template <int = 0>  // compiled only where called: docs/building.md, "Compile time"
[[nodiscard]] Expected<Eigen::MatrixXd> discretise_process_noise(const Eigen::MatrixXd& A,
                                                                 const Eigen::MatrixXd& Qc,
                                                                 units::Time<double> sample_time) {
  const double ts = sample_time.value();
  if (auto e = detail::check_sample_time(ts, "discretise_process_noise")) return *e;
  const auto n = A.rows();
  if (A.cols() != n)
    return make_error(Errc::size_mismatch, "discretise_process_noise: A is " + detail::dims(A) + ", not square");
  if (auto e = detail::check_size(Qc, n, n, "discretise_process_noise", "Qc")) return *e;
  if (auto e = detail::check_finite(A, "discretise_process_noise", "A")) return *e;
  if (auto e = detail::check_finite(Qc, "discretise_process_noise", "Qc")) return *e;
  if (auto e = detail::check_positive_semidefinite(Qc, "discretise_process_noise", "Qc")) return *e;

  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  M.topLeftCorner(n, n) = -A * ts;
  M.topRightCorner(n, n) = Qc * ts;
  M.bottomRightCorner(n, n) = A.transpose() * ts;
  const Eigen::MatrixXd E = M.exp();
  if (!E.allFinite())
    return make_error(Errc::not_finite, "discretise_process_noise: the matrix exponential overflowed (A Ts too large)");
  const Eigen::MatrixXd F = E.bottomRightCorner(n, n).transpose();
  const Eigen::MatrixXd Qd = F * E.topRightCorner(n, n);
  return detail::symmetrised(Qd);
}

}  // namespace spool

// compiled once where SPOOL_INSTANTIATE_DESIGN is defined: spool/detail/design_instance.hpp
namespace spool {
SPOOL_DESIGN_INSTANCE(Expected<ZohResult> zoh<0>(const Eigen::MatrixXd&, const Eigen::MatrixXd&, units::Time<double>))
SPOOL_DESIGN_INSTANCE(Expected<DiscreteModel> c2d<0>(const ContinuousModel&, units::Time<double>))
SPOOL_DESIGN_INSTANCE(Expected<Eigen::MatrixXd> discretise_process_noise<0>(const Eigen::MatrixXd&, const Eigen::MatrixXd&, units::Time<double>))
}  // namespace spool

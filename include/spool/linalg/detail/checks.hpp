// Precondition checks shared by the design-time linear algebra.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include <complex>
#include <optional>
#include <string>

#include "spool/expected.hpp"
#include "spool/detail/design_instance.hpp"

namespace spool::detail {

using Eigen::MatrixXd;

inline std::string dims(const MatrixXd& m) { return std::to_string(m.rows()) + "x" + std::to_string(m.cols()); }

/// An error if `m` holds a NaN or an infinity.
inline std::optional<Error> check_finite(const MatrixXd& m, const char* fn, const char* name) {
  if (!m.allFinite()) return make_error(Errc::not_finite, std::string(fn) + ": " + name + " contains NaN or infinity");
  return std::nullopt;
}

inline std::optional<Error> check_size(const MatrixXd& m, Eigen::Index rows, Eigen::Index cols, const char* fn,
                                       const char* name) {
  if (m.rows() != rows || m.cols() != cols)
    return make_error(Errc::size_mismatch, std::string(fn) + ": " + name + " is " + dims(m) + ", expected " +
                                               std::to_string(rows) + "x" + std::to_string(cols));
  return std::nullopt;
}

/// Relative tolerance for symmetry and definiteness tests, scaled by the matrix norm: a weight
/// of any scale (a pressure in Pa weighted by 1e-10) is judged by its own size.
inline double scaled_tolerance(const MatrixXd& m) { return 100.0 * Eigen::NumTraits<double>::epsilon() * m.norm(); }

/// (M + M^T) / 2, evaluated into a new matrix (assigning it to M in place would alias).
inline MatrixXd symmetrised(const MatrixXd& m) { return (0.5 * (m + m.transpose())).eval(); }

inline bool is_symmetric(const MatrixXd& m) { return (m - m.transpose()).norm() <= scaled_tolerance(m); }

/// Smallest eigenvalue of the symmetric part of a symmetric matrix.
template <int = 0>  // compiled only where called: docs/building.md, "Compile time"
double min_eigenvalue(const MatrixXd& m) {
  if (m.size() == 0) return 0.0;
  Eigen::SelfAdjointEigenSolver<MatrixXd> es(symmetrised(m), Eigen::EigenvaluesOnly);
  return es.eigenvalues().minCoeff();
}

template <int = 0>  // compiled only where called: docs/building.md, "Compile time"
std::optional<Error> check_positive_definite(const MatrixXd& m, const char* fn, const char* name) {
  if (!is_symmetric(m)) return make_error(Errc::not_positive_definite, std::string(fn) + ": " + name + " is not symmetric");
  if (!(min_eigenvalue(m) > scaled_tolerance(m)))
    return make_error(Errc::not_positive_definite, std::string(fn) + ": " + name + " is not positive definite");
  return std::nullopt;
}

template <int = 0>  // compiled only where called: docs/building.md, "Compile time"
std::optional<Error> check_positive_semidefinite(const MatrixXd& m, const char* fn, const char* name) {
  if (!is_symmetric(m))
    return make_error(Errc::not_positive_semidefinite, std::string(fn) + ": " + name + " is not symmetric");
  if (min_eigenvalue(m) < -scaled_tolerance(m))
    return make_error(Errc::not_positive_semidefinite, std::string(fn) + ": " + name + " is not positive semidefinite");
  return std::nullopt;
}

enum class TimeDomain { continuous, discrete };

/// Popov-Belevitch-Hautus test: every mode of A that is not asymptotically stable
/// (Re(lambda) >= 0 in continuous time, |lambda| >= 1 in discrete time) must be reached
/// by B, i.e. rank [A - lambda I, B] = n. Detectability of (A, C) is stabilisability of
/// (A^T, C^T). The two blocks are scaled by their own norms, so the verdict does not depend
/// on the units of B (or of a weight passed as B).
template <int = 0>  // compiled only where called: docs/building.md, "Compile time"
bool pbh_stabilisable(const MatrixXd& A, const MatrixXd& B, TimeDomain domain) {
  const Eigen::Index n = A.rows();
  if (n == 0) return true;
  Eigen::EigenSolver<MatrixXd> es(A, false);
  const double scale = std::max(1.0, A.norm());
  const double b_scale = B.norm();
  const double margin = 1e-10;
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::complex<double> lambda = es.eigenvalues()(i);
    const bool unstable = domain == TimeDomain::continuous ? lambda.real() >= -margin * scale
                                                           : std::abs(lambda) >= 1.0 - margin;
    if (!unstable) continue;
    Eigen::MatrixXcd M(n, n + B.cols());
    if (!(b_scale > 0)) return false;  // nothing reaches an unstable mode
    M.leftCols(n) = (A.cast<std::complex<double>>() - lambda * Eigen::MatrixXcd::Identity(n, n)) / scale;
    M.rightCols(B.cols()) = B.cast<std::complex<double>>() / b_scale;
    Eigen::JacobiSVD<Eigen::MatrixXcd> svd(M);
    const double smallest = svd.singularValues()(n - 1);
    if (smallest <= 1e-9) return false;
  }
  return true;
}

}  // namespace spool::detail

// compiled once where SPOOL_INSTANTIATE_DESIGN is defined: spool/detail/design_instance.hpp
namespace spool {
SPOOL_DESIGN_INSTANCE(double detail::min_eigenvalue<0>(const Eigen::MatrixXd&))
SPOOL_DESIGN_INSTANCE(std::optional<Error> detail::check_positive_definite<0>(const Eigen::MatrixXd&, const char*, const char*))
SPOOL_DESIGN_INSTANCE(std::optional<Error> detail::check_positive_semidefinite<0>(const Eigen::MatrixXd&, const char*, const char*))
SPOOL_DESIGN_INSTANCE(bool detail::pbh_stabilisable<0>(const Eigen::MatrixXd&, const Eigen::MatrixXd&, detail::TimeDomain))
}  // namespace spool

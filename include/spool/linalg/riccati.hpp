// Algebraic Riccati equations, continuous (4.53) and discrete. Design time.
//
// care(A, B, Q, R): the stabilising solution X = X^T >= 0 of
//     A^T X + X A - X B R^-1 B^T X + Q = 0                                   (4.53)
//   by the matrix sign function of the Hamiltonian H = [A, -B R^-1 B^T; -Q, -A^T] with
//   Byers' determinant scaling (R. Byers, "Solving the algebraic Riccati equation with
//   the matrix sign function", Linear Algebra Appl. 85, 1987; J. D. Roberts 1971/1980):
//     Z0 = H,  Z_{k+1} = (Z_k / c_k + c_k Z_k^-1) / 2,  c_k = |det Z_k|^(1/2n)
//   then X from the least-squares solution of [W12; W22 + I] X = -[W11 + I; W21], W = sign(H),
//   polished by Newton-Kleinman steps (Kleinman 1968) while they reduce the residual.
//
// dare(A, B, Q, R): the stabilising solution X = X^T >= 0 of
//     X = A^T X A - A^T X B (R + B^T X B)^-1 B^T X A + Q
//   by the structure-preserving doubling algorithm (E. K.-W. Chu, H.-Y. Fan, W.-W. Lin,
//   C.-S. Wang, "Structure-preserving algorithms for periodic discrete-time algebraic
//   Riccati equations", Int. J. Control 77, 2004; Chu et al., Linear Algebra Appl. 396, 2005):
//     A0 = A, G0 = B R^-1 B^T, H0 = Q,  W = I + G_k H_k
//     A_{k+1} = A_k W^-1 A_k,  G_{k+1} = G_k + A_k W^-1 G_k A_k^T,  H_{k+1} = H_k + A_k^T H_k W^-1 A_k
//   which converges quadratically, H_k -> X, and needs no inverse of A (A may be singular).
//
// Both check their preconditions first and return a named error: sizes, finiteness,
// R symmetric positive definite, Q symmetric positive semidefinite, (A, B) stabilisable,
// (A, Q) detectable (Popov-Belevitch-Hautus tests). Iterations are capped.
#pragma once

#include <Eigen/Dense>

#include <cmath>
#include <string>

#include "spool/expected.hpp"
#include "spool/linalg/detail/checks.hpp"
#include "spool/detail/design_instance.hpp"

namespace spool {

struct RiccatiSolution {
  Eigen::MatrixXd X;   ///< the stabilising solution, symmetric positive semidefinite
  int iterations;      ///< sign-function or doubling iterations taken
  double residual;     ///< ||residual||_F / (||Q||_F + ||A^T X||_F + ||X A||_F + ||X G X||_F), G = B R^-1 B^T
};

struct RiccatiOptions {
  int max_iterations = 100;  ///< for both; care() stops its sign iteration at a relative change of 1e-10
  double tolerance = 1e-14;  ///< relative change between doubling iterates that ends dare()
};

namespace detail {

template <int = 0>  // compiled only where called: docs/building.md, "Compile time"
std::optional<Error> check_riccati(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                                   const Eigen::MatrixXd& R, const char* fn, TimeDomain domain) {
  const auto n = A.rows();
  if (A.cols() != n) return make_error(Errc::size_mismatch, std::string(fn) + ": A is " + dims(A) + ", not square");
  if (n == 0) return make_error(Errc::size_mismatch, std::string(fn) + ": A is empty");
  if (B.rows() != n || B.cols() == 0)
    return make_error(Errc::size_mismatch, std::string(fn) + ": B is " + dims(B) + ", expected " +
                                               std::to_string(n) + " rows and at least one column");
  if (auto e = check_size(Q, n, n, fn, "Q")) return e;
  if (auto e = check_size(R, B.cols(), B.cols(), fn, "R")) return e;
  for (auto [m, name] : {std::pair{&A, "A"}, {&B, "B"}, {&Q, "Q"}, {&R, "R"}})
    if (auto e = check_finite(*m, fn, name)) return e;
  if (auto e = check_positive_definite(R, fn, "R")) return e;
  if (auto e = check_positive_semidefinite(Q, fn, "Q")) return e;
  if (!pbh_stabilisable(A, B, domain))
    return make_error(Errc::not_stabilisable,
                      std::string(fn) + ": (A, B) is not stabilisable: an unstable mode of A is not reached by B");
  if (!pbh_stabilisable(A.transpose(), Q, domain))
    return make_error(Errc::not_detectable,
                      std::string(fn) + ": (A, Q) is not detectable: an unstable mode of A is not weighted by Q");
  return std::nullopt;
}

template <int = 0>  // compiled only where called: docs/building.md, "Compile time"
double care_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G, const Eigen::MatrixXd& Q,
                     const Eigen::MatrixXd& X) {
  const Eigen::MatrixXd AtX = A.transpose() * X, XA = X * A, XGX = X * G * X;
  const double scale = Q.norm() + AtX.norm() + XA.norm() + XGX.norm();
  return (AtX + XA - XGX + Q).norm() / std::max(scale, 1e-300);
}

/// Solves A^T X + X A = -C for X by the Kronecker form: small systems only (design time).
template <int = 0>  // compiled only where called: docs/building.md, "Compile time"
Eigen::MatrixXd lyapunov_kronecker(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C) {
  const auto n = A.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n * n, n * n);
  // vec(A^T X) = (I kron A^T) vec(X),  vec(X A) = (A^T kron I) vec(X)
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      K.block(i * n, j * n, n, n) += I(i, j) * A.transpose();
      K.block(i * n, j * n, n, n) += A(j, i) * I;
    }
  const Eigen::VectorXd rhs = -Eigen::Map<const Eigen::VectorXd>(C.data(), n * n);
  const Eigen::VectorXd x = K.partialPivLu().solve(rhs);
  Eigen::MatrixXd X = Eigen::Map<const Eigen::MatrixXd>(x.data(), n, n);
  return symmetrised(X);
}

template <int = 0>  // compiled only where called: docs/building.md, "Compile time"
double dare_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                     const Eigen::MatrixXd& R, const Eigen::MatrixXd& X) {
  const Eigen::MatrixXd AtXA = A.transpose() * X * A;
  const Eigen::MatrixXd AtXB = A.transpose() * X * B;
  const Eigen::MatrixXd S = R + B.transpose() * X * B;
  const Eigen::MatrixXd corr = AtXB * S.ldlt().solve(AtXB.transpose());
  const double scale = X.norm() + AtXA.norm() + corr.norm() + Q.norm();
  return (AtXA - corr + Q - X).norm() / std::max(scale, 1e-300);
}

}  // namespace detail

/// The continuous algebraic Riccati equation (4.53) with weights Q (n x n) and R (m x m).
template <int = 0>  // compiled only where called: docs/building.md, "Compile time"
[[nodiscard]] Expected<RiccatiSolution> care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                             const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                                             const RiccatiOptions& opt = {}) {
  if (auto e = detail::check_riccati(A, B, Q, R, "care", detail::TimeDomain::continuous)) return *e;
  const auto n = A.rows();
  const Eigen::MatrixXd G = B * R.ldlt().solve(B.transpose());
  const Eigen::MatrixXd Qs = detail::symmetrised(Q);

  Eigen::MatrixXd Z(2 * n, 2 * n);
  Z << A, -G, -Qs, -A.transpose();
  int k = 0;
  bool converged = false;
  for (; k < opt.max_iterations && !converged; ++k) {
    Eigen::PartialPivLU<Eigen::MatrixXd> lu(Z);
    const Eigen::VectorXd d = lu.matrixLU().diagonal().cwiseAbs();
    if (!(d.minCoeff() > 0.0) || !std::isfinite(d.maxCoeff()))
      return make_error(Errc::not_stabilisable,
                        "care: the Hamiltonian has an eigenvalue on the imaginary axis; no stabilising solution");
    const double c = std::exp(d.array().log().sum() / static_cast<double>(2 * n));
    const Eigen::MatrixXd Znext = 0.5 * (Z / c + c * lu.inverse());
    // quadratic convergence: a relative change of 1e-10 means the next one is at rounding level;
    // the Newton polish below recovers the digits the sign function's conditioning costs
    converged = (Znext - Z).lpNorm<1>() <= 1e-10 * Znext.lpNorm<1>();
    Z = Znext;
  }
  if (!converged || !Z.allFinite())
    return make_error(Errc::not_converged,
                      "care: the sign iteration did not converge in " + std::to_string(opt.max_iterations) + " steps");

  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd lhs(2 * n, n), rhs(2 * n, n);
  lhs << Z.topRightCorner(n, n), Z.bottomRightCorner(n, n) + I;
  rhs << -(Z.topLeftCorner(n, n) + I), -Z.bottomLeftCorner(n, n);
  Eigen::MatrixXd X = lhs.colPivHouseholderQr().solve(rhs);
  X = detail::symmetrised(X);
  double residual = detail::care_residual(A, G, Qs, X);

  // Newton-Kleinman polish: (A - G X)^T X+ + X+ (A - G X) = -(Q + X G X)
  for (int polish = 0; polish < 5 && residual > 1e-15; ++polish) {
    const Eigen::MatrixXd Ak = A - G * X;
    const Eigen::MatrixXd next = detail::lyapunov_kronecker(Ak, Qs + X * G * X);
    const double r = detail::care_residual(A, G, Qs, next);
    if (!(r < residual)) break;
    X = next;
    residual = r;
  }
  if (!X.allFinite()) return make_error(Errc::not_converged, "care: the solution is not finite");
  return RiccatiSolution{X, k, residual};
}

/// The discrete algebraic Riccati equation with weights Q (n x n) and R (m x m).
template <int = 0>  // compiled only where called: docs/building.md, "Compile time"
[[nodiscard]] Expected<RiccatiSolution> dare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                             const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                                             const RiccatiOptions& opt = {}) {
  if (auto e = detail::check_riccati(A, B, Q, R, "dare", detail::TimeDomain::discrete)) return *e;
  const auto n = A.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd Ak = A;
  Eigen::MatrixXd Gk = B * R.ldlt().solve(B.transpose());
  Gk = detail::symmetrised(Gk);
  Eigen::MatrixXd Hk = detail::symmetrised(Q);
  int k = 0;
  bool converged = false;
  for (; k < opt.max_iterations && !converged; ++k) {
    Eigen::PartialPivLU<Eigen::MatrixXd> W(I + Gk * Hk);
    const Eigen::MatrixXd WA = W.solve(Ak);
    const Eigen::MatrixXd WG = W.solve(Gk);
    Eigen::MatrixXd Hnext = Hk + Ak.transpose() * Hk * WA;
    Eigen::MatrixXd Gnext = Gk + Ak * WG * Ak.transpose();
    Ak = Ak * WA;
    Hnext = detail::symmetrised(Hnext);
    Gk = detail::symmetrised(Gnext);
    if (!Hnext.allFinite()) break;
    converged = (Hnext - Hk).norm() <= opt.tolerance * Hnext.norm();
    Hk = Hnext;
  }
  if (!converged || !Hk.allFinite())
    return make_error(Errc::not_converged,
                      "dare: the doubling iteration did not converge in " + std::to_string(opt.max_iterations) + " steps");
  return RiccatiSolution{Hk, k, detail::dare_residual(A, B, Q, R, Hk)};
}

}  // namespace spool

// compiled once where SPOOL_INSTANTIATE_DESIGN is defined: spool/detail/design_instance.hpp
namespace spool {
SPOOL_DESIGN_INSTANCE(std::optional<Error> detail::check_riccati<0>(const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&, const char*, detail::TimeDomain))
SPOOL_DESIGN_INSTANCE(double detail::care_residual<0>(const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&))
SPOOL_DESIGN_INSTANCE(Eigen::MatrixXd detail::lyapunov_kronecker<0>(const Eigen::MatrixXd&, const Eigen::MatrixXd&))
SPOOL_DESIGN_INSTANCE(double detail::dare_residual<0>(const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&))
SPOOL_DESIGN_INSTANCE(Expected<RiccatiSolution> care<0>(const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&, const RiccatiOptions&))
SPOOL_DESIGN_INSTANCE(Expected<RiccatiSolution> dare<0>(const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&, const RiccatiOptions&))
}  // namespace spool

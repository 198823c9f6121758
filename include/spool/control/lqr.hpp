// Linear-quadratic state feedback, continuous (4.51)-(4.53) and discrete, and the
// static-gain correction l0 of (4.54)-(4.55). Design time.
//
// Sign convention (Glad and Ljung 2012, as in the thesis, MATLAB and python-control):
//     u = -K x + l0 r
// lqr(A, B, Q, R) minimises int (x^T Q x + u^T R u) dt: K = R^-1 B^T X, X from care().
// dlqr(F, G, Q, R) minimises sum (x^T Q x + u^T R u): K = (R + G^T X G)^-1 G^T X F, X from dare().
// (The thesis writes the gain as L and uses R = 1.)
//
// l0 makes the static gain from r to y = C x one: with the closed loop x' = (A - B K) x + B l0 r,
//     continuous:  l0 = [C (B K - A)^-1 B]^-1          discrete:  l0 = [C (I - F + G K)^-1 G]^-1
// For the actuator motor of (4.47) this is l0 = l2, the position gain (4.55).
#pragma once

#include <Eigen/Dense>

#include "spool/expected.hpp"
#include "spool/linalg/riccati.hpp"
#include "spool/detail/design_instance.hpp"

namespace spool {

struct LqrResult {
  Eigen::MatrixXd K;                 ///< state feedback gain, u = -K x
  Eigen::MatrixXd X;                 ///< Riccati solution
  Eigen::VectorXcd closed_loop_poles;///< eigenvalues of A - B K (or F - G K)
};

template <int = 0>  // compiled only where called: docs/building.md, "Compile time"
[[nodiscard]] Expected<LqrResult> lqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                      const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  auto ric = care(A, B, Q, R);
  if (!ric) return ric.error();
  Eigen::MatrixXd K = R.ldlt().solve(B.transpose() * ric->X);
  Eigen::VectorXcd poles = (A - B * K).eigenvalues();
  return LqrResult{std::move(K), std::move(ric->X), std::move(poles)};
}

template <int = 0>  // compiled only where called: docs/building.md, "Compile time"
[[nodiscard]] Expected<LqrResult> dlqr(const Eigen::MatrixXd& F, const Eigen::MatrixXd& G,
                                       const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  auto ric = dare(F, G, Q, R);
  if (!ric) return ric.error();
  const Eigen::MatrixXd& X = ric->X;
  Eigen::MatrixXd K = (R + G.transpose() * X * G).ldlt().solve(G.transpose() * X * F);
  Eigen::VectorXcd poles = (F - G * K).eigenvalues();
  return LqrResult{std::move(K), std::move(ric->X), std::move(poles)};
}

namespace detail {
template <int = 0>  // compiled only where called: docs/building.md, "Compile time"
Expected<Eigen::MatrixXd> static_gain_inverse(const Eigen::MatrixXd& M, const Eigen::MatrixXd& B,
                                              const Eigen::MatrixXd& C, const char* fn) {
  Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
  if (!lu.isInvertible())
    return make_error(Errc::singular, std::string(fn) + ": the closed loop has a pole at steady state (integrator)");
  const Eigen::MatrixXd dc = C * lu.solve(B);
  Eigen::FullPivLU<Eigen::MatrixXd> lu_dc(dc);
  if (dc.rows() != dc.cols() || !lu_dc.isInvertible())
    return make_error(Errc::singular, std::string(fn) + ": the static gain from u to y is not invertible");
  return Eigen::MatrixXd(lu_dc.inverse());
}
template <int = 0>  // compiled only where called: docs/building.md, "Compile time"
std::optional<Error> check_gain_sizes(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                      const Eigen::MatrixXd& C, const Eigen::MatrixXd& K, const char* fn) {
  const auto n = A.rows();
  if (A.cols() != n) return make_error(Errc::size_mismatch, std::string(fn) + ": A is not square");
  if (auto e = check_size(B, n, B.cols(), fn, "B")) return e;
  if (auto e = check_size(C, C.rows(), n, fn, "C")) return e;
  if (auto e = check_size(K, B.cols(), n, fn, "K")) return e;
  if (C.rows() != B.cols())
    return make_error(Errc::size_mismatch, std::string(fn) + ": as many outputs as inputs are needed for l0");
  for (auto [m, name] : {std::pair{&A, "A"}, {&B, "B"}, {&C, "C"}, {&K, "K"}})
    if (auto e = check_finite(*m, fn, name)) return e;
  return std::nullopt;
}
}  // namespace detail

/// l0 for u = -K x + l0 r in continuous time (4.54): unit static gain from r to y = C x.
template <int = 0>  // compiled only where called: docs/building.md, "Compile time"
[[nodiscard]] Expected<Eigen::MatrixXd> reference_gain(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                                       const Eigen::MatrixXd& C, const Eigen::MatrixXd& K) {
  if (auto e = detail::check_gain_sizes(A, B, C, K, "reference_gain")) return *e;
  return detail::static_gain_inverse(B * K - A, B, C, "reference_gain");
}

/// l0 for u = -K x + l0 r in discrete time: unit static gain from r to y = H x.
template <int = 0>  // compiled only where called: docs/building.md, "Compile time"
[[nodiscard]] Expected<Eigen::MatrixXd> dreference_gain(const Eigen::MatrixXd& F, const Eigen::MatrixXd& G,
                                                        const Eigen::MatrixXd& H, const Eigen::MatrixXd& K) {
  if (auto e = detail::check_gain_sizes(F, G, H, K, "dreference_gain")) return *e;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(F.rows(), F.rows());
  return detail::static_gain_inverse(I - F + G * K, G, H, "dreference_gain");
}

}  // namespace spool

// compiled once where SPOOL_INSTANTIATE_DESIGN is defined: spool/detail/design_instance.hpp
namespace spool {
SPOOL_DESIGN_INSTANCE(Expected<LqrResult> lqr<0>(const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&))
SPOOL_DESIGN_INSTANCE(Expected<LqrResult> dlqr<0>(const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&))
SPOOL_DESIGN_INSTANCE(Expected<Eigen::MatrixXd> detail::static_gain_inverse<0>(const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&, const char*))
SPOOL_DESIGN_INSTANCE(std::optional<Error> detail::check_gain_sizes<0>(const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&, const char*))
SPOOL_DESIGN_INSTANCE(Expected<Eigen::MatrixXd> reference_gain<0>(const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&))
SPOOL_DESIGN_INSTANCE(Expected<Eigen::MatrixXd> dreference_gain<0>(const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&))
}  // namespace spool

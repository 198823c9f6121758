// Steady-state discrete Kalman gains. Design time.
//
// Model:  x[k+1] = F x[k] + G u[k] + Gw w[k],   y[k] = H x[k] + v[k],
//         E[w w^T] = Qn,  E[v v^T] = Rn,  w and v white and uncorrelated.
//
// P, the steady-state covariance of the predicted error x[k] - x^[k|k-1], solves the
// filter DARE  P = F P F^T - F P H^T (H P H^T + Rn)^-1 H P F^T + Gw Qn Gw^T  (the dual of
// the control DARE: dare(F^T, H^T, Gw Qn Gw^T, Rn)).
//
// Two forms, both returned and named after what they update (Franklin, Powell and
// Workman, "Digital Control of Dynamic Systems", 3rd ed., 8.2; MATLAB/python-control dlqe):
//   filter (current estimator):   x^[k|k]   = x^[k|k-1] + M (y[k] - H x^[k|k-1]),
//                                 M = P H^T (H P H^T + Rn)^-1,   error covariance Z = (I - M H) P
//   predictor:                    x^[k+1|k] = F x^[k|k-1] + G u[k] + L (y[k] - H x^[k|k-1]),
//                                 L = F M,                       error covariance P
// dlqe() returns M, P and Z as MATLAB's and python-control's dlqe do, and L besides.
#pragma once

#include <Eigen/Dense>

#include "spool/expected.hpp"
#include "spool/linalg/riccati.hpp"
#include "spool/detail/design_instance.hpp"

namespace spool {

struct KalmanGains {
  Eigen::MatrixXd M;  ///< filter (current-estimator) gain: x^[k|k] = x^[k|k-1] + M (y - H x^[k|k-1])
  Eigen::MatrixXd L;  ///< predictor gain: x^[k+1|k] = F x^[k|k-1] + G u + L (y - H x^[k|k-1]); L = F M
  Eigen::MatrixXd P;  ///< covariance of the predicted (a priori) error
  Eigen::MatrixXd Z;  ///< covariance of the filtered (a posteriori) error
  Eigen::VectorXcd estimator_poles;  ///< eigenvalues of F - L H
};

template <int = 0>  // compiled only where called: docs/building.md, "Compile time"
[[nodiscard]] Expected<KalmanGains> dlqe(const Eigen::MatrixXd& F, const Eigen::MatrixXd& Gw,
                                         const Eigen::MatrixXd& H, const Eigen::MatrixXd& Qn,
                                         const Eigen::MatrixXd& Rn) {
  const auto n = F.rows();
  if (F.cols() != n || n == 0) return make_error(Errc::size_mismatch, "dlqe: F is " + detail::dims(F) + ", not square");
  if (Gw.rows() != n) return make_error(Errc::size_mismatch, "dlqe: Gw has " + std::to_string(Gw.rows()) + " rows, F has " + std::to_string(n));
  if (H.cols() != n) return make_error(Errc::size_mismatch, "dlqe: H has " + std::to_string(H.cols()) + " columns, F has " + std::to_string(n));
  if (auto e = detail::check_size(Qn, Gw.cols(), Gw.cols(), "dlqe", "Qn")) return *e;
  if (auto e = detail::check_size(Rn, H.rows(), H.rows(), "dlqe", "Rn")) return *e;
  for (auto [m, name] : {std::pair{&F, "F"}, {&Gw, "Gw"}, {&H, "H"}, {&Qn, "Qn"}, {&Rn, "Rn"}})
    if (auto e = detail::check_finite(*m, "dlqe", name)) return *e;
  if (auto e = detail::check_positive_semidefinite(Qn, "dlqe", "Qn")) return *e;
  if (auto e = detail::check_positive_definite(Rn, "dlqe", "Rn")) return *e;
  if (!detail::pbh_stabilisable(F.transpose(), H.transpose(), detail::TimeDomain::discrete))
    return make_error(Errc::not_detectable, "dlqe: (F, H) is not detectable: an unstable mode of F is not measured");
  const Eigen::MatrixXd W = Gw * Qn * Gw.transpose();
  if (!detail::pbh_stabilisable(F, W, detail::TimeDomain::discrete))
    return make_error(Errc::not_stabilisable,
                      "dlqe: (F, Gw Qn^1/2) is not stabilisable: an unstable mode of F receives no process noise");

  auto ric = dare(F.transpose(), H.transpose(), W, Rn);
  if (!ric) return make_error(ric.error().code, "dlqe: " + ric.error().message);
  const Eigen::MatrixXd& P = ric->X;
  const Eigen::MatrixXd S = H * P * H.transpose() + Rn;
  Eigen::MatrixXd M = S.ldlt().solve(H * P).transpose();  // P H^T S^-1, S and P symmetric
  const Eigen::MatrixXd IMH = Eigen::MatrixXd::Identity(n, n) - M * H;
  Eigen::MatrixXd Z = IMH * P * IMH.transpose() + M * Rn * M.transpose();  // Joseph form: stays symmetric PSD
  Z = detail::symmetrised(Z);
  Eigen::MatrixXd L = F * M;
  Eigen::VectorXcd poles = (F - L * H).eigenvalues();
  return KalmanGains{std::move(M), std::move(L), P, std::move(Z), std::move(poles)};
}

}  // namespace spool

// compiled once where SPOOL_INSTANTIATE_DESIGN is defined: spool/detail/design_instance.hpp
namespace spool {
SPOOL_DESIGN_INSTANCE(Expected<KalmanGains> dlqe<0>(const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&))
}  // namespace spool

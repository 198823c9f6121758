// Flow restrictions of the mean value engine model's air path. Plant simulation code: SI
// doubles, noexcept, allocation-free; every flow is finite for any input.
//
//   incompressible restriction (air filter, intercooler, exhaust system):
//     W = sqrt(p_up / (H T_up)) sqrt(dp)                 for dp >= p_lin
//     W = sqrt(p_up / (H T_up)) dp / sqrt(p_lin)         below (a linear region, so that
//                                                        the derivative at dp = 0 is finite),
//     antisymmetric in dp (reverse flow through the same restriction);
//   compressible restriction (throttle, wastegate, bypass valve), Eriksson and Nielsen (2014),
//   Eq. (7.9), with the linear region of the VEP4 model above Pi_lin:
//     W = p_up / sqrt(R T_up) A Psi(Pi),  Pi = p_down / p_up limited to the critical ratio,
//     Psi(Pi) = Psi(Pi_lin) (1 - Pi) / (1 - Pi_lin) for Pi > Pi_lin (the square root of the
//     exact Psi has an infinite slope at Pi = 1, which makes the manifold ODE needlessly stiff).
#pragma once

#include <algorithm>
#include <cmath>

namespace spool::plant {

struct IncompressibleRestriction {
  double H;      ///< flow resistance, 1/m^4 (Pa s^2 / (kg m) per K: dp = H T W^2 / p)
  double p_lin;  ///< Pa: below this pressure drop the flow is linear in dp

  [[nodiscard]] double mass_flow(double p_up, double t_up, double p_down) const noexcept {
    const double dp = p_up - p_down;
    // the upstream side is where the flow comes from
    const double p_from = dp >= 0 ? p_up : p_down;
    if (!(p_from > 0) || !(t_up > 0) || !std::isfinite(dp)) return 0.0;
    const double c = std::sqrt(p_from / (H * t_up));
    const double a = std::abs(dp);
    const double w = a >= p_lin ? c * std::sqrt(a) : c * a / std::sqrt(p_lin);
    return dp >= 0 ? w : -w;
  }
};

class CompressibleRestriction {
 public:
  /// gamma, R in J/(kg K), and the pressure ratio above which Psi is linear to 0 at Pi = 1.
  CompressibleRestriction(double gamma = 1.4, double R = 287.0, double pi_lin = 0.99) noexcept
      : gamma_(gamma),
        R_(R),
        pi_lin_(pi_lin),
        critical_(std::pow(2.0 / (gamma + 1.0), gamma / (gamma - 1.0))),
        log_critical_(std::log(critical_)),
        psi_lin_(exact(std::max(pi_lin, critical_), std::log(std::max(pi_lin, critical_)))) {}

  /// Psi(Pi) for Pi = p_down / p_up in [0, 1].
  [[nodiscard]] double psi(double pi) const noexcept {
    const double x = std::isnan(pi) ? 1.0 : std::clamp(pi, critical_, 1.0);
    return psi_from_log(x, std::log(x));
  }

  /// Flow from p_up to p_down through the effective area `area` (m^2); negative for reverse flow.
  [[nodiscard]] double mass_flow(double area, double p_up, double t_up, double p_down, double t_down) const noexcept {
    if (!(area > 0) || !std::isfinite(area)) return 0.0;
    if (p_up >= p_down) {
      if (!(p_up > 0) || !(t_up > 0)) return 0.0;
      return p_up / std::sqrt(R_ * t_up) * area * psi(p_down / p_up);
    }
    if (!(p_down > 0) || !(t_down > 0)) return 0.0;
    return -p_down / std::sqrt(R_ * t_down) * area * psi(p_up / p_down);
  }
  /// The same with ln(p_down / p_up) given, for a caller that shares it with other models.
  [[nodiscard]] double mass_flow(double area, double p_up, double t_up, double p_down, double t_down,
                                 double log_ratio) const noexcept {
    if (!(area > 0) || !std::isfinite(area) || std::isnan(log_ratio)) return 0.0;
    if (log_ratio <= 0) {
      if (!(p_up > 0) || !(t_up > 0)) return 0.0;
      return p_up / std::sqrt(R_ * t_up) * area * psi_from_log(p_down / p_up, log_ratio);
    }
    if (!(p_down > 0) || !(t_down > 0)) return 0.0;
    return -p_down / std::sqrt(R_ * t_down) * area * psi_from_log(p_up / p_down, -log_ratio);
  }

 private:
  // Psi at x = Pi in (0, 1] with ln x given; below the critical ratio the flow is choked
  [[nodiscard]] double psi_from_log(double x, double log_x) const noexcept {
    if (!(x > critical_)) return exact(critical_, log_critical_);
    if (x <= pi_lin_) return exact(x, log_x);
    return psi_lin_ * (1.0 - std::min(x, 1.0)) / (1.0 - pi_lin_);
  }
  // 2 g/(g-1) (x^(2/g) - x^((g+1)/g)) = 2 g/(g-1) y (y - x) with y = x^(1/g) = exp(ln x / g)
  [[nodiscard]] double exact(double x, double log_x) const noexcept {
    const double y = std::exp(log_x / gamma_);
    const double v = 2.0 * gamma_ / (gamma_ - 1.0) * y * (y - x);
    return std::sqrt(std::max(v, 0.0));
  }

  double gamma_, R_, pi_lin_, critical_, log_critical_, psi_lin_;  // the last three: constants of Psi
};

}  // namespace spool::plant

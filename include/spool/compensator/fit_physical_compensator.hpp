// Fitting the physical compensator (4.28)-(4.32) to steady-state data. Design time.
//
// Each sub-model is fitted on its own measured signals, as section 4.4.1 describes:
//   (4.28) T_0, K_t, h_tot A: Levenberg-Marquardt on the relative T_em error, started from
//          the straight line T_em = T_0 + K_t m_e (h_tot A = 0);
//   (4.29) 1 / C_exh: linear least squares of p_t - p_amb on m_e^2 (through the origin);
//   (4.30) C_Pi, k: a power law of Pi_t - 1 = p_em / p_t - 1 over TSP = N_t / sqrt(T_em);
//   the turbine: given (its TFP model fitted to the turbine map, spool/turbo/fit_turbine.hpp);
//   (4.32) the wastegate area: linear least squares (fit_wastegate) on the wastegate flow of
//          the split (3.29), m_wg = m_e - m_t, at the measured p_em, p_t and T_em.
// The result reports each sub-model's relative error and the mean and maximum absolute
// position error of the assembled inverse over the samples (Fig. 4.14).
#pragma once

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "spool/compensator/compensator.hpp"
#include "spool/compensator/physical_compensator.hpp"
#include "spool/expected.hpp"
#include "spool/turbo/detail/least_squares.hpp"
#include "spool/turbo/fit_turbine.hpp"
#include "spool/units.hpp"

namespace spool {

struct PhysicalCompensatorSample {
  double position;  ///< u_wg, 0 closed, 1 open
  units::MassFlow<double> air_flow, fuel_flow;
  units::AngularVelocity<double> turbo_speed;
  units::Pressure<double> ambient_pressure;
  units::Temperature<double> ambient_temperature;
  units::Temperature<double> t_em;  ///< before the turbine
  units::Pressure<double> p_t;      ///< after the turbine
  units::Pressure<double> p_em;     ///< before the turbine
};

/// A sample's operating point: what f_turb and f_turb^-1 read of it at run time.
[[nodiscard]] inline CompensatorInput<double> compensator_input(const PhysicalCompensatorSample& s) noexcept {
  return {s.air_flow, s.fuel_flow, s.ambient_pressure, s.ambient_temperature};
}

template <class Turbine, std::size_t Degree = 1>
struct PhysicalCompensatorFit {
  PhysicalCompensatorParameters<Turbine, Degree> parameters;
  detail::RelativeError exhaust_temperature;  ///< (4.28)
  detail::RelativeError backpressure;         ///< (4.29), of p_t - p_amb
  detail::RelativeError pressure_ratio;       ///< (4.30), of Pi_t
  PositionError error;                        ///< of the assembled inverse
};

template <std::size_t Degree = 1, class Turbine>
[[nodiscard]] Expected<PhysicalCompensatorFit<Turbine, Degree>> fit_physical_compensator(
    const std::vector<PhysicalCompensatorSample>& samples, const Turbine& turbine, units::AngularVelocity<double> max_speed,
    const Gas<double>& gas = exhaust<double>()) {
  const std::string fn = "fit_physical_compensator: ";
  if (samples.size() < 6) return make_error(Errc::invalid_argument, fn + "at least 6 samples are needed");
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto& s = samples[i];
    const std::string where = fn + "sample " + std::to_string(i) + ": ";
    if (!std::isfinite(s.position) || s.position < 0 || s.position > 1)
      return make_error(Errc::invalid_argument, where + "the position must be within [0, 1]");
    const std::pair<double, const char*> positive[] = {
        {s.air_flow.value(), "air flow"},         {s.turbo_speed.value(), "turbo speed"},
        {s.ambient_pressure.value(), "ambient pressure"}, {s.ambient_temperature.value(), "ambient temperature"},
        {s.t_em.value(), "T_em"},                 {s.p_t.value(), "p_t"},
        {s.p_em.value(), "p_em"}};
    for (const auto& [v, name] : positive)
      if (!(v > 0) || !std::isfinite(v)) return make_error(Errc::invalid_argument, where + "the " + name + " must be positive and finite");
    if (!(s.fuel_flow.value() >= 0) || !std::isfinite(s.fuel_flow.value()))
      return make_error(Errc::invalid_argument, where + "the fuel flow must be finite and >= 0");
    if (!(s.p_em.value() > s.p_t.value())) return make_error(Errc::invalid_argument, where + "p_em must exceed p_t");
  }
  const auto n = static_cast<Eigen::Index>(samples.size());
  auto m_e = [](const PhysicalCompensatorSample& s) { return s.air_flow.value() + s.fuel_flow.value(); };
  PhysicalCompensatorFit<Turbine, Degree> fit{};
  auto& p = fit.parameters;
  p.turbine = turbine;
  p.max_speed = max_speed;

  // (4.28)
  Eigen::MatrixXd A(n, 2);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& s = samples[static_cast<std::size_t>(i)];
    A.row(i) << 1.0, m_e(s);
    y(i) = s.t_em.value();
  }
  const Eigen::Vector2d line = A.colPivHouseholderQr().solve(y);
  const double cp = gas.cp().value();
  auto t_em_model = [&](const Eigen::VectorXd& x, const PhysicalCompensatorSample& s) {
    const double t_amb = s.ambient_temperature.value();
    return t_amb + (x(0) + x(1) * m_e(s) - t_amb) * std::exp(-x(2) * x(2) / (m_e(s) * cp));
  };
  auto r = detail::levenberg_marquardt(
      [&](const Eigen::VectorXd& x, Eigen::VectorXd& res) {
        for (Eigen::Index i = 0; i < n; ++i) {
          const auto& s = samples[static_cast<std::size_t>(i)];
          res(i) = t_em_model(x, s) / s.t_em.value() - 1.0;
        }
      },
      Eigen::Vector3d(line(0), line(1), 1.0), static_cast<int>(n), "fit_physical_compensator (4.28)", detail::LmOptions{4000, 1e-13});
  if (!r) return r.error();
  p.zero_flow_temperature = units::kelvin((*r)(0));
  p.temperature_flow_gain = (*r)(1);
  p.heat_transfer = (*r)(2) * (*r)(2);

  // (4.29)
  double num = 0, den = 0;
  for (const auto& s : samples) {
    const double m2 = m_e(s) * m_e(s);
    num += m2 * (s.p_t.value() - s.ambient_pressure.value());
    den += m2 * m2;
  }
  if (!(num > 0)) return make_error(Errc::invalid_argument, fn + "p_t does not rise above p_amb with the exhaust flow (4.29)");
  p.backpressure_constant = den / num;

  // (4.30)
  std::vector<double> tsp, pi_1;
  for (const auto& s : samples) {
    tsp.push_back(s.turbo_speed.value() / std::sqrt(s.t_em.value()));
    pi_1.push_back(s.p_em.value() / s.p_t.value() - 1.0);
  }
  auto law = detail::fit_power_law(tsp, pi_1, "fit_physical_compensator (4.30)", false);
  if (!law) return law.error();
  p.pressure_ratio_gain = law->b;
  p.pressure_ratio_exponent = law->e;

  // (4.32) with the split (3.29)
  std::vector<WastegateSample> wg;
  for (const auto& s : samples) {
    const double pi_t = s.p_em.value() / s.p_t.value();
    const double m_t = turbine.tfp(pi_t, s.turbo_speed.value() / std::sqrt(s.t_em.value())) * s.p_em.value() / std::sqrt(s.t_em.value());
    wg.push_back({s.position, units::kg_per_s(m_e(s) - m_t), s.p_em, s.p_t, s.t_em});
  }
  auto orifice = fit_wastegate<Degree>(wg, gas);
  if (!orifice) return orifice.error();
  p.wastegate = *orifice;

  // the sub-models' errors and the assembled inverse's position error
  std::vector<double> t_mod, t_dat, dp_mod, dp_dat, pi_mod, pi_dat;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto& s = samples[i];
    t_mod.push_back(t_em_model(*r, s));
    t_dat.push_back(s.t_em.value());
    dp_mod.push_back(m_e(s) * m_e(s) / p.backpressure_constant);
    dp_dat.push_back(s.p_t.value() - s.ambient_pressure.value());
    pi_mod.push_back(p.pressure_ratio_gain * std::pow(tsp[i], p.pressure_ratio_exponent) + 1.0);
    pi_dat.push_back(pi_1[i] + 1.0);
  }
  fit.exhaust_temperature = detail::relative_error(t_mod, t_dat);
  fit.backpressure = detail::relative_error(dp_mod, dp_dat);
  fit.pressure_ratio = detail::relative_error(pi_mod, pi_dat);
  auto comp = design_physical_compensator<double>(p);
  if (!comp) return make_error(comp.error().code, fn + "the fitted parameters are not usable: " + comp.error().message);
  fit.error = position_error(*comp, samples, [](const PhysicalCompensatorSample& s) { return compensator_input(s); });
  return fit;
}

}  // namespace spool

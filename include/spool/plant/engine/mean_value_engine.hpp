// Mean value engine model of a turbocharged SI engine, built along the air path (Fig. 2.1):
// air filter -> compressor (with an optional bypass valve back to its inlet) -> intercooler ->
// throttle -> intake manifold -> cylinders -> exhaust manifold -> turbine and wastegate in
// parallel -> exhaust system, with the turbo shaft joining the two sides.
//
// States (EngineIndex): the pressures of six control volumes (isothermal: each at the
// temperature of the flow that enters it, computed from the components upstream), the turbo
// speed and the throttle opening after its first-order lag. Temperatures are algebraic:
// compressor outlet from its efficiency, intercooler outlet from its effectiveness, engine-out
// from the flow, exhaust-manifold cooling (4.28), turbine outlet from its efficiency.
//
//   dp/dt = R T / V (W_in - W_out)                       each control volume
//   J dw/dt = (P_t - P_c) / max(w, w_min) - xi w         turbo shaft
//   W_ac = eta_vol V_d w_e p_im / (4 pi R T_im)          cylinders (four-stroke)
//
// The compressor flow, turbine flow and turbine efficiency models are type choices
// (BasicMeanValueEngine's parameters, any model of spool/turbo/ that meets the concepts below);
// MeanValueEngine is the VEP4 choice: basic ellipse, square root, blade speed ratio.
//
// Plant simulation code: SI doubles, noexcept, allocation-free, finite for any input.
// The equations and the parameter choices are in docs/plant/engine.md.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <numbers>
#include <type_traits>

#include "spool/plant/engine/engine_parameters.hpp"
#include "spool/plant/engine/restrictions.hpp"
#include "spool/turbo/compressor.hpp"
#include "spool/turbo/turbine.hpp"

namespace spool::plant {

/// Positions in the state vector.
enum EngineIndex : int { p_af = 0, p_c, p_ic, p_im, p_em, p_t, w_tc, throttle_opening, engine_states };

using EngineState = Eigen::Matrix<double, engine_states, 1>;

struct EngineInput {
  double throttle = 100.0;             ///< command, % of opening (0-100)
  double wastegate = 1.0;              ///< valve position, 0 closed, 1 open
  double bypass = 0.0;                 ///< compressor bypass valve, 0 closed, 1 open
  double engine_speed = 314.159;       ///< rad/s (prescribed)
  double lambda = 1.0;
  double ambient_pressure = 101300.0;  ///< Pa
  double ambient_temperature = 293.0;  ///< K
};

/// Every algebraic signal at a state and input: flows (kg/s), temperatures (K), powers (W).
struct EngineSignals {
  double w_air_filter, w_compressor, w_bypass, w_intercooler, w_throttle, w_cylinder_air, w_fuel, w_exhaust;
  double w_turbine, w_wastegate, w_exhaust_system;
  double t_compressor, t_intercooler, t_intake, t_engine_out, t_exhaust_manifold, t_turbine_out;
  double compressor_ratio, compressor_corrected_flow, compressor_efficiency, compressor_power;
  double turbine_ratio, turbine_efficiency, turbine_power, bsr;
  double volumetric_efficiency, throttle_area;
  double torque;  ///< brake torque, N m
  double air_per_rev;  ///< kg of air per engine revolution
};

/// The inputs limited to their ranges (non-finite ones replaced by safe values), with the
/// terms that depend on them alone: what the derivative needs, computed once per input.
struct PreparedEngineInput {
  double throttle, wastegate_area, bypass_area, w_e, lambda, p_amb, t_amb;
};

/// A compressor flow model as the engine uses it: the mass flow at the inlet's pressure and
/// temperature, the speed and the pressure ratio (BasicEllipseCompressor, ExtendedEllipseCompressor).
template <class M>
concept EngineCompressorFlow = requires(const M& m, units::Pressure<double> p, units::Temperature<double> t,
                                        units::AngularVelocity<double> w, double pi) {
  { m.mass_flow(p, t, w, pi) } -> std::same_as<units::MassFlow<double>>;
};
/// A turbine flow model: TFP (3.22) at Pi_t and TSP (SquareRootTurbine, RestrictionTurbine).
template <class M>
concept EngineTurbineFlow = requires(const M& m, double pi, double tsp) {
  { m.tfp(pi, tsp) } -> std::convertible_to<double>;
};
/// A turbine efficiency model: eta at the isentropic head per kelvin, TSP and TFP, with the
/// exhaust gas it was fitted for (BsrTurbineEfficiency, LinearEnthalpyTurbineEfficiency).
template <class M>
concept EngineTurbineEfficiency = requires(const M& m, double head, double tsp, double tfp) {
  { m.efficiency_at_head(head, tsp, tfp) } -> std::convertible_to<double>;
  requires std::same_as<std::remove_cvref_t<decltype(m.gas)>, Gas<double>>;
};

/// What the simulator, the plant, the steady state and the experiments need of an engine model:
/// a BasicMeanValueEngine with any choice of turbo models.
template <class E>
concept MeanValueEngineModel = requires(const E& e, const EngineState& x, const EngineInput& u, const PreparedEngineInput& pu) {
  { e.parameters() } -> std::convertible_to<const EngineParameters&>;
  { e.initial_state(u, 0.0) } -> std::same_as<EngineState>;
  { e.prepare(u) } -> std::same_as<PreparedEngineInput>;
  { e.with_wastegate(pu, 0.0) } -> std::same_as<PreparedEngineInput>;
  { e.derivative(x, pu) } -> std::same_as<EngineState>;
  { e.signals(x, u) } -> std::same_as<EngineSignals>;
  { e.air_filter_flow(x, pu) } -> std::convertible_to<double>;
};

/// The turbocharger's models in the engine. The compressor's efficiency model is the one of
/// (3.19)-(3.20) whichever flow model is chosen.
template <class CompressorFlow, class TurbineFlow, class TurbineEfficiency>
struct TurboModels {
  CompressorFlow compressor;
  CompressorEfficiency<double> compressor_efficiency;
  TurbineFlow turbine;
  TurbineEfficiency turbine_efficiency;
};

using Vep4TurboModels = TurboModels<BasicEllipseCompressor<double>, SquareRootTurbine<double>, BsrTurbineEfficiency<double>>;

/// The models of a parameter struct: basic ellipse (3.10)-(3.11), square root (3.26), blade
/// speed ratio (3.33)-(3.34), and the compressor efficiency (3.19)-(3.20).
[[nodiscard]] inline Vep4TurboModels turbo_models_of(const EngineParameters& p) noexcept {
  return {{p.compressor_k1, p.compressor_k2, units::metres(p.compressor_diameter), Gas<double>{p.air_gamma, units::J_per_kgK(p.air_R)}},
          {p.compressor_eta_flow, p.compressor_eta_ratio, p.compressor_eta_max, p.compressor_eta_min, p.compressor_q11,
           p.compressor_q12, p.compressor_q22},
          {p.turbine_k0, p.turbine_k1},
          {p.turbine_eta_max, p.turbine_bsr_opt, units::metres(p.turbine_diameter / 2), p.turbine_eta_min,
           Gas<double>{p.exhaust_gamma, units::J_per_kgK(p.exhaust_R)}}};
}

template <class CompressorFlow = BasicEllipseCompressor<double>, class TurbineFlow = SquareRootTurbine<double>,
          class TurbineEfficiency = BsrTurbineEfficiency<double>>
class BasicMeanValueEngine {
  static_assert(EngineCompressorFlow<CompressorFlow>,
                "The compressor model must have `units::MassFlow<double> mass_flow(p, T, w, Pi) const` "
                "(BasicEllipseCompressor<double>, ExtendedEllipseCompressor<double>).");
  static_assert(EngineTurbineFlow<TurbineFlow>,
                "The turbine flow model must have `double tfp(Pi_t, TSP) const` (SquareRootTurbine<double>, RestrictionTurbine<double>).");
  static_assert(EngineTurbineEfficiency<TurbineEfficiency>,
                "The turbine efficiency model must have `double efficiency_at_head(head, TSP, TFP) const` and a `gas` "
                "(BsrTurbineEfficiency<double>, LinearEnthalpyTurbineEfficiency<double, N>).");

 public:
  using Models = TurboModels<CompressorFlow, TurbineFlow, TurbineEfficiency>;
  using PreparedInput = PreparedEngineInput;

  /// The engine of `p` with the turbo models of `p` (only for the VEP4 choice of models).
  explicit BasicMeanValueEngine(const EngineParameters& p = vep4()) noexcept
    requires std::same_as<Models, Vep4TurboModels>
      : BasicMeanValueEngine(p, turbo_models_of(p)) {}
  /// The engine of `p` with other turbo models, e.g. fitted to a map (spool/turbo/fit_*.hpp);
  /// the turbo's own parameters in `p` (inertia, friction, speed limit, diameters) still hold.
  BasicMeanValueEngine(const EngineParameters& p, const Models& m) noexcept
      : p_(p),
        compressor_(m.compressor),
        efficiency_(m.compressor_efficiency),
        turbine_(m.turbine),
        turbine_eta_(m.turbine_efficiency),
        throttle_{p.air_gamma, p.air_R, p.throttle_pi_lin},
        valve_{p.exhaust_gamma, p.exhaust_R, p.wastegate_pi_lin},
        bypass_{p.air_gamma, p.air_R, p.throttle_pi_lin} {}

  [[nodiscard]] const EngineParameters& parameters() const noexcept { return p_; }
  /// The compressor's flow and efficiency models, e.g. to draw the map a test cell would measure.
  [[nodiscard]] const CompressorFlow& compressor() const noexcept { return compressor_; }
  [[nodiscard]] const CompressorEfficiency<double>& compressor_efficiency() const noexcept { return efficiency_; }
  [[nodiscard]] const TurbineFlow& turbine() const noexcept { return turbine_; }
  [[nodiscard]] const TurbineEfficiency& turbine_efficiency() const noexcept { return turbine_eta_; }

  /// Ambient pressure in every volume, the turbo at `turbo_speed`, the throttle at its command.
  [[nodiscard]] EngineState initial_state(const EngineInput& u, double turbo_speed = 2000.0) const noexcept {
    EngineState x;
    const double pa = clean(u.ambient_pressure, 101300.0, 5e4, 1.2e5);
    x << pa, pa, pa, pa, pa, pa, turbo_speed, std::clamp(clean(u.throttle, 0.0, 0.0, 100.0), 0.0, 100.0);
    return x;
  }

  /// The inputs limited to their ranges (non-finite ones replaced by safe values), with the
  /// terms that depend on them alone: what derivative() needs, computed once per input.
  [[nodiscard]] PreparedInput prepare(const EngineInput& u) const noexcept {
    return {clean(u.throttle, 0.0, 0.0, 100.0),
            p_.wastegate_area * clean(u.wastegate, 1.0, 0.0, 1.0),
            p_.bypass_area * clean(u.bypass, 0.0, 0.0, 1.0),
            clean(u.engine_speed, 0.0, 0.0, 1500.0),
            clean(u.lambda, 1.0, 0.5, 2.0),
            clean(u.ambient_pressure, 101300.0, 5e4, 1.2e5),
            clean(u.ambient_temperature, 293.0, 230.0, 330.0)};
  }

  /// `u` with the wastegate moved to `wastegate` (limited to [0, 1]; NaN: open).
  [[nodiscard]] PreparedInput with_wastegate(PreparedInput u, double wastegate) const noexcept {
    u.wastegate_area = p_.wastegate_area * clean(wastegate, 1.0, 0.0, 1.0);
    return u;
  }

  /// Every signal, the brake torque included.
  [[nodiscard]] EngineSignals signals(const EngineState& x, const EngineInput& in) const noexcept {
    const PreparedInput u = prepare(in);
    EngineSignals s = air_path(x, u);
    // brake torque: BMEP - FMEP, the mean piston speed S_p = 2 stroke n = w_e stroke / pi
    const double bmep = p_.bmep_c1 + p_.bmep_c2 * pressure(x[p_im]);
    const double sp = u.w_e * p_.stroke / std::numbers::pi;
    const double fmep = p_.fmep_aux * ((0.464 + 0.0072 * std::pow(sp, 1.8)) * p_.fmep_pi_bl * 1e5 + 0.0215 * bmep) *
                        std::sqrt(0.075 / p_.bore);
    s.torque = p_.displacement * (bmep - fmep) / (4.0 * std::numbers::pi);
    s.air_per_rev = u.w_e > 0 ? s.w_cylinder_air * 2.0 * std::numbers::pi / u.w_e : 0.0;
    return s;
  }

  /// The fresh-air flow through the air filter, kg/s: what an air-mass sensor behind it sees.
  [[nodiscard]] double air_filter_flow(const EngineState& x, const PreparedInput& u) const noexcept {
    return p_.air_filter.mass_flow(u.p_amb, u.t_amb, pressure(x[p_af]));
  }

  [[nodiscard]] EngineState derivative(const EngineState& x, const EngineInput& in) const noexcept {
    return derivative(x, prepare(in));
  }
  [[nodiscard]] EngineState derivative(const EngineState& x, const PreparedInput& u) const noexcept {
    const EngineSignals s = air_path(x, u);
    const double w = std::isfinite(x[w_tc]) ? std::clamp(x[w_tc], 0.0, 1e5) : 0.0;
    EngineState d;
    d[p_af] = p_.air_R * u.t_amb / p_.v_air_filter * (s.w_air_filter - s.w_compressor + s.w_bypass);
    d[p_c] = p_.air_R * s.t_compressor / p_.v_compressor * (s.w_compressor - s.w_bypass - s.w_intercooler);
    d[p_ic] = p_.air_R * s.t_intercooler / p_.v_intercooler * (s.w_intercooler - s.w_throttle);
    d[p_im] = p_.air_R * s.t_intake / p_.v_intake * (s.w_throttle - s.w_cylinder_air);
    d[p_em] = p_.exhaust_R * s.t_exhaust_manifold / p_.v_exhaust_manifold * (s.w_exhaust - s.w_turbine - s.w_wastegate);
    d[p_t] = p_.exhaust_R * s.t_turbine_out / p_.v_exhaust_system * (s.w_turbine + s.w_wastegate - s.w_exhaust_system);
    d[w_tc] = (s.turbine_power - s.compressor_power) / (p_.turbo_inertia * std::max(w, p_.turbo_min_speed)) -
              p_.turbo_friction * w / p_.turbo_inertia;
    // (the opening stays in [0, 100] from any start inside; the limits keep a wild state finite)
    const double alpha = std::isfinite(x[throttle_opening]) ? std::clamp(x[throttle_opening], -100.0, 200.0) : 0.0;
    d[throttle_opening] = (u.throttle - alpha) / p_.throttle_time_constant;
    return d;
  }

 private:
  // The algebraic part without the torque, on prepared inputs. The pressure ratios' logarithms
  // are taken once and shared: each power of a ratio is an exp of a multiple of its logarithm
  // (ln(p_em / p_t) serves the turbine flow, its head and efficiency, and the wastegate).
  [[nodiscard]] EngineSignals air_path(const EngineState& x, const PreparedInput& u) const noexcept {
    EngineSignals s;  // every field is set below (the torque and air per revolution by signals())
    s.torque = s.air_per_rev = 0.0;
    const double pa = u.p_amb, ta = u.t_amb;
    const double paf = pressure(x[p_af]), pc = pressure(x[p_c]), pic = pressure(x[p_ic]), pim = pressure(x[p_im]);
    const double pem = pressure(x[p_em]), pt = pressure(x[p_t]);
    const double w = std::isfinite(x[w_tc]) ? std::clamp(x[w_tc], 0.0, 1e5) : 0.0;
    const double alpha = std::isfinite(x[throttle_opening]) ? std::clamp(x[throttle_opening], 0.0, 100.0) : 0.0;
    const double kc = (p_.air_gamma - 1) / p_.air_gamma;

    s.w_air_filter = p_.air_filter.mass_flow(pa, ta, paf);
    // compressor: (3.10)-(3.11) and (3.19)-(3.20); its outlet temperature from the efficiency
    s.compressor_ratio = pc / paf;
    const double rise = std::expm1(kc * std::max(std::log(s.compressor_ratio), 0.0));  // Pi_c^((gamma-1)/gamma) - 1
    if constexpr (requires { compressor_.mass_flow_at_rise(units::Pa(paf), units::kelvin(ta), units::rad_per_s(w), rise); })
      s.w_compressor = compressor_.mass_flow_at_rise(units::Pa(paf), units::kelvin(ta), units::rad_per_s(w), rise).value();
    else
      s.w_compressor = compressor_.mass_flow(units::Pa(paf), units::kelvin(ta), units::rad_per_s(w), s.compressor_ratio).value();
    s.compressor_corrected_flow = s.w_compressor * std::sqrt(ta / p_.compressor_t_ref) / (paf / p_.compressor_p_ref);
    s.compressor_efficiency = efficiency_.efficiency_at(s.compressor_corrected_flow, s.compressor_ratio);
    s.t_compressor = ta * (1.0 + rise / s.compressor_efficiency);
    s.compressor_power = s.w_compressor * p_.air_cp * (s.t_compressor - ta);
    s.w_bypass = bypass_.mass_flow(u.bypass_area, pc, s.t_compressor, paf, ta);
    // intercooler
    s.w_intercooler = p_.intercooler.mass_flow(pc, s.t_compressor, pic);
    const auto& c = p_.intercooler_effectiveness;
    const double eps = std::clamp(c[0] + c[1] * (ta + s.t_compressor) / 2 + c[2] * std::abs(s.w_intercooler), 0.0, 1.0);
    s.t_intercooler = std::max(ta, s.t_compressor - (s.t_compressor - ta) * eps);
    s.t_intake = s.t_intercooler;
    // throttle
    const double phi = (alpha * 0.86 + 4.0) * std::numbers::pi / 180.0;
    const auto& a = p_.throttle_area;
    s.throttle_area = std::max(a[0] + a[1] * phi + a[2] * phi * phi, 0.0);
    s.w_throttle = throttle_.mass_flow(s.throttle_area, pic, s.t_intercooler, pim, s.t_intake, std::log(pim / pic));
    // cylinders
    const auto& v = p_.volumetric_efficiency;
    const double pk = std::clamp(pim / 1000.0, p_.volumetric_efficiency_p_min, p_.volumetric_efficiency_p_max);
    const double cv = (((v[0] * pk + v[1]) * pk + v[2]) * pk + v[3]) * pk + v[4];
    const double rc = p_.compression_ratio;
    s.volumetric_efficiency = std::max(cv * (rc - std::exp(std::log(pem / pim) / p_.exhaust_gamma)) / (rc - 1.0), 0.0);
    s.w_cylinder_air = s.volumetric_efficiency * p_.displacement * u.w_e * pim / (4.0 * std::numbers::pi * p_.air_R * s.t_intake);
    s.w_fuel = s.w_cylinder_air / (u.lambda * p_.stoichiometric_afr);
    s.w_exhaust = s.w_cylinder_air + s.w_fuel;
    // engine-out temperature and the exhaust-manifold cooling (4.28)
    s.t_engine_out = p_.exhaust_t0 + p_.exhaust_t1 * s.w_exhaust;
    const double we = std::max(s.w_exhaust, 1e-5);
    s.t_exhaust_manifold = ta + (s.t_engine_out - ta) * std::exp(-p_.exhaust_h * p_.exhaust_pipe_area / (we * p_.exhaust_cp));
    // turbine (3.22)-(3.23) through its flow and efficiency models (the VEP4 ones: (3.26),
    // (3.33)-(3.34)); wastegate in parallel
    const double tem = s.t_exhaust_manifold;
    const double inv_sqrt_tem = 1.0 / std::sqrt(tem);
    s.turbine_ratio = pem / pt;
    const double log_pi_t = std::log(s.turbine_ratio);
    const double tsp = w * inv_sqrt_tem;
    double tfp;
    if constexpr (requires { turbine_.tfp_from_log(log_pi_t); })
      tfp = turbine_.tfp_from_log(log_pi_t);
    else
      tfp = turbine_.tfp(s.turbine_ratio, tsp);
    s.w_turbine = tfp * pem * inv_sqrt_tem;  // (3.22)
    const double head = expansion_head_per_kelvin_from_log(log_pi_t, turbine_eta_.gas);
    if constexpr (requires { turbine_eta_.bsr_from_head(head, tsp); turbine_eta_.efficiency_at_bsr(head); }) {
      s.bsr = turbine_eta_.bsr_from_head(head, tsp);
      s.turbine_efficiency = s.turbine_ratio > 1.0 ? turbine_eta_.efficiency_at_bsr(s.bsr) : 0.0;
    } else {
      s.bsr = blade_speed_ratio_from_head(head, tsp, units::metres(p_.turbine_diameter / 2));
      s.turbine_efficiency = s.turbine_ratio > 1.0 ? turbine_eta_.efficiency_at_head(head, tsp, tfp) : 0.0;
    }
    const double dh = s.turbine_efficiency * head * tem;
    s.turbine_power = s.w_turbine * dh;
    const double t_out = tem * (1.0 - s.turbine_efficiency * head / turbine_eta_.gas.cp().value());
    s.w_wastegate = valve_.mass_flow(u.wastegate_area, pem, tem, pt, tem, -log_pi_t);
    const double into_t = s.w_turbine + std::max(s.w_wastegate, 0.0);
    s.t_turbine_out = into_t > 1e-9 ? (s.w_turbine * t_out + std::max(s.w_wastegate, 0.0) * tem) / into_t : tem;
    s.w_exhaust_system = p_.exhaust_system.mass_flow(pt, s.t_turbine_out, pa);
    return s;
  }

  /// Non-finite inputs fall back to safe values; each input is limited to its range.
  [[nodiscard]] static double clean(double v, double fallback, double lo, double hi) noexcept {
    return std::isfinite(v) ? std::clamp(v, lo, hi) : fallback;
  }
  /// A pressure state, kept positive (1 kPa at least) and finite for the algebraic part.
  [[nodiscard]] static double pressure(double p) noexcept { return std::isfinite(p) ? std::clamp(p, 1000.0, 1e7) : 1e5; }

  EngineParameters p_;
  CompressorFlow compressor_;
  CompressorEfficiency<double> efficiency_;
  TurbineFlow turbine_;
  TurbineEfficiency turbine_eta_;
  CompressibleRestriction throttle_, valve_, bypass_;
};

/// The VEP4 engine's choice of turbo models.
using MeanValueEngine = BasicMeanValueEngine<>;

}  // namespace spool::plant

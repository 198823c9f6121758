// Parameters of the mean value engine model (mean_value_engine.hpp): one struct per engine.
// SI units throughout (plant simulation code). `vep4()` is the LiU VEP4 2.0 L turbocharged SI
// engine of data/vep4-engine, with the corrections of docs/plant/engine.md: each value that
// differs from the published set says so, and why, beside it.
#pragma once

#include <array>
#include <cmath>

#include "spool/plant/engine/restrictions.hpp"

namespace spool::plant {

struct EngineParameters {
  // ambient and gases
  double air_R = 287.2, air_cp = 1005.2, air_gamma = 1.4;
  double exhaust_R = 290.0, exhaust_cp = 1256.67, exhaust_gamma = 1.3;
  double stoichiometric_afr = 14.7;  ///< published 14; 14.7 is that of petrol (Heywood 1988, Table 3.3 gives 14.6-14.7)

  // geometry
  double displacement = 1.953e-3;  ///< V_d, m^3
  double compression_ratio = 10.8;
  double bore = 0.0817, stroke = 0.0932;  ///< m
  int cylinders = 4;

  // control volumes, m^3
  double v_air_filter = 0.015085, v_compressor = 0.006, v_intercooler = 0.0047, v_intake = 0.0018;
  double v_exhaust_manifold = 0.00159, v_exhaust_system = 0.020;

  // incompressible restrictions
  IncompressibleRestriction air_filter{1.596e8, 1600.0};
  IncompressibleRestriction intercooler{3.468e8, 800.0};
  IncompressibleRestriction exhaust_system{2.1027e8, 100.0};

  // throttle: A = a0 + a1 phi + a2 phi^2, phi = (alpha[%] * 86/100 + 4) * pi/180, first-order lag
  std::array<double, 3> throttle_area{5.18849e-6, -6.38593e-5, 1.23068e-3};  ///< m^2
  double throttle_pi_lin = 0.99;
  double throttle_time_constant = 0.1;  ///< s

  // compressor, the basic ellipse (3.10)-(3.11) in spool's form (converted from the VEP4 K1, K2,
  // see vep4()), and the quadratic efficiency (3.19)-(3.20) on corrected flow at (p_ref, T_ref)
  double compressor_diameter = 0.0394;  ///< m
  double compressor_k1 = 0.0, compressor_k2 = 0.0;
  double compressor_eta_flow = 0.13473, compressor_eta_ratio = 2.09997, compressor_eta_max = 0.736335;
  double compressor_eta_min = 0.3, compressor_q11 = 35.0283, compressor_q12 = -3.31011, compressor_q22 = 0.730446;
  double compressor_p_ref = 101300.0, compressor_t_ref = 293.15;
  /// optional compressor bypass (recirculation) valve, p_c -> p_af: effective area at full opening
  double bypass_area = 0.0028 * 0.9;  ///< m^2 (A_max C_d)

  // intercooler outlet temperature: T = max(T_amb, T_c - (T_c - T_amb) (c1 + c2 (T_amb + T_c)/2 + c3 W))
  std::array<double, 3> intercooler_effectiveness{-0.564164, 0.00465003, -2.99972};

  // cylinders: eta_vol = C(p_im) (r_c - (p_em/p_im)^(1/gamma_e)) / (r_c - 1),
  // C(p) = c0 p^4 + ... + c4 with p in kPa, limited to [p_min, p_max] (the fitted range)
  std::array<double, 5> volumetric_efficiency{1.7338e-9, -8.3904e-7, 1.3625e-4, -7.4009e-3, 0.93581};
  double volumetric_efficiency_p_min = 25.0, volumetric_efficiency_p_max = 200.0;  ///< kPa

  // torque: BMEP = c1 + c2 p_im (at best ignition); the VEP4 friction mean effective pressure
  // FMEP = aux ((0.464 + 0.0072 S_p^1.8) pi_bl 1e5 + 0.0215 BMEP) sqrt(0.075 / bore)
  double bmep_c1 = -2.76952e5, bmep_c2 = 12.5822;  ///< Pa, -
  double fmep_aux = 0.487111, fmep_pi_bl = 1.85;

  // engine-out temperature T_e = t0 + t1 W_e and exhaust-manifold cooling (4.28):
  // T_em = T_amb + (T_e - T_amb) exp(-h A / (W_e c_p))
  double exhaust_t0 = 1146.83, exhaust_t1 = 843.36;  ///< K, K s/kg
  double exhaust_h = 36.46;                          ///< W/(m^2 K)
  double exhaust_pipe_area = 4 * 3.14159265358979 * 0.04 * 0.17;  ///< m^2, four runners of 40 mm x 170 mm

  // turbine: TFP = k0 sqrt(1 - Pi_t^-k1) (3.26), BSR efficiency (3.33)-(3.34)
  double turbine_k0 = 0.015874e-3;  ///< kg sqrt(K) / (s Pa); published per kPa (see vep4())
  double turbine_k1 = 2.3411;
  double turbine_diameter = 0.0383;  ///< m
  double turbine_eta_max = 0.637445, turbine_bsr_opt = 0.41274, turbine_eta_min = 0.05;

  // wastegate: A = A_max C_d u
  double wastegate_area = 4.9087e-4;  ///< m^2
  double wastegate_pi_lin = 0.99;

  // turbo shaft: J dw/dt = (P_t - P_c) / max(w, w_min) - xi w
  double turbo_inertia = 0.6e-5;  ///< kg m^2 (published 1.252e-4, see vep4())
  double turbo_friction = 9.7187e-7;  ///< N m s
  double turbo_speed_limit = 22896.5;  ///< rad/s (218.6 krpm), for the checks; the model has no limit
  double turbo_min_speed = 100.0;  ///< rad/s: the power balance divides by w, guarded here
};

/// The LiU VEP4 engine (data/vep4-engine), corrected where the published set is inconsistent:
/// - compressor: spool's basic ellipse, m = n D^3 p/(R T) k1 sqrt(1 - (Psi/k2)^2) with
///   Psi = dh_is / (n D)^2, equals the published W = p U pi D^2 / (2 R T) sqrt((1 - K1 Psi'^2)/K2)
///   with Psi' = 2 dh_is / U^2 and U = pi n D, for k1 = pi^2 / (2 sqrt(K2)) and
///   k2 = pi^2 / (2 sqrt(K1)): the fitted map is kept as fitted, its pi D^2/2 included;
/// - turbine flow: the published alternative pair k1 = 0.015874, k2 = 2.3411 rather than
///   k1 = 0.0292, k2 = 1.932, a turbine so large that the wastegate-shut engine makes only
///   140 kPa at 3000 rpm (docs/plant/engine.md has both grids);
/// - turbine efficiency: the published a/b tables are 2-4 times out of scale for k1 = 0.0292
///   (eta_t at its clamp); the published BSR alternative (k3 = 0.637, BSR_opt = 0.413) is used;
/// - turbo inertia: 1.252e-4 kg m^2 gives wastegate-to-speed time constants of several seconds,
///   many times the thesis' measured 0.35 s; 0.6e-5 (below MVEMLib's generic 0.87e-5, for
///   wheels of 39 and 38 mm) gives 0.31-0.91 s at 1.2-1.6 g/rev and 2000-4000 rpm;
/// - mean piston speed: 2 stroke n (the published formula is about 30 times too large);
/// - volumetric efficiency: its polynomial only within its fitted 25-200 kPa (it reaches 1.98
///   above);
/// - ignition: best ignition (eta_ign = 1); the published retard table has its axes swapped.
[[nodiscard]] inline EngineParameters vep4() {
  EngineParameters p;
  const double K1 = 0.31972, K2 = 18.1518;
  p.compressor_k1 = 3.14159265358979323846 * 3.14159265358979323846 / (2.0 * std::sqrt(K2));
  p.compressor_k2 = 3.14159265358979323846 * 3.14159265358979323846 / (2.0 * std::sqrt(K1));
  return p;
}

}  // namespace spool::plant

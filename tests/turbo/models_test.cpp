#include "spool/turbo/compressor.hpp"
#include "spool/turbo/corrected.hpp"
#include "spool/turbo/gas.hpp"
#include "spool/turbo/turbine.hpp"
#include "spool/turbo/wastegate.hpp"

#include "support/allocation_guard.hpp"
#include "support/sequences.hpp"
#include "turbo/synthetic_maps.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace spool;
using namespace spool::units;

TEMPLATE_TEST_CASE("the flow function (3.24) has its textbook values and choke limit", "[turbo][gas]", float, double) {
  using T = TestType;
  const auto gas = air<T>();
  // critical ratio (2/2.4)^3.5 = 0.52828; Psi0 at and below it = sqrt(7 (0.52828^(1/0.7) - 0.52828^(2.4/1.4))) = 0.68473
  CHECK(gas.critical_pressure_ratio() == Approx(0.528281787).epsilon(1e-6));
  CHECK(flow_function(T(0.5282817877), gas) == Approx(0.684731).epsilon(1e-5));
  CHECK(flow_function(T(0.2), gas) == Approx(0.684731).epsilon(1e-5));  // choked
  CHECK(flow_function(T(1.0), gas) == T(0));
  CHECK(flow_function(T(1.5), gas) == T(0));  // no reverse flow
  // Pi = 0.8: sqrt(7 (0.8^(10/7) - 0.8^(12/7))) = 0.56808
  CHECK(flow_function(T(0.8), gas) == Approx(std::sqrt(7.0 * (std::pow(0.8, 2 / 1.4) - std::pow(0.8, 2.4 / 1.4)))).epsilon(1e-5));
  CHECK(flow_function(std::numeric_limits<T>::quiet_NaN(), gas) == T(0));
  CHECK(gas.cp().value() == Approx(1004.5).epsilon(1e-6));
}

TEMPLATE_TEST_CASE("corrected quantities (3.5), (3.22), (3.23) and Psi, Phi (3.6)-(3.8)", "[turbo][corrected]", float,
                   double) {
  using T = TestType;
  const auto m = kg_per_s(T(0.2));
  const auto mc = corrected_mass_flow(m, kPa(T(90)), kelvin(T(310)), kPa(T(100)), kelvin(T(298)));
  CHECK(mc.value() == Approx(0.2 * (100.0 / 90.0) * std::sqrt(310.0 / 298.0)).epsilon(1e-6));
  CHECK(actual_mass_flow(mc, kPa(T(90)), kelvin(T(310)), kPa(T(100)), kelvin(T(298))).value() == Approx(0.2).epsilon(1e-6));
  const auto wc = corrected_speed(rpm(T(150000)), kelvin(T(310)), kelvin(T(298)));
  CHECK(to_rpm(wc) == Approx(150000.0 * std::sqrt(298.0 / 310.0)).epsilon(1e-6));
  CHECK(turbine_flow_parameter(kg_per_s(T(0.1)), kelvin(T(1000)), kPa(T(200))) ==
        Approx(0.1 * std::sqrt(1000.0) / 200e3).epsilon(1e-6));
  CHECK(turbine_speed_parameter(rad_per_s(T(15000)), kelvin(T(900))) == Approx(500.0).epsilon(1e-6));
  // Psi = c_p T (Pi^k - 1) / (N D)^2, N in rev/s: 1004.5 * 298 * (2^(2/7) - 1) / (2500 * 0.05)^2
  const auto gas = air<T>();
  const T psi = head_parameter(T(2), kelvin(T(298)), rad_per_s(T(2 * M_PI * 2500)), mm(T(50)), gas);
  CHECK(psi == Approx(1004.5 * 298 * (std::pow(2.0, 2 / 7.0) - 1) / std::pow(2500 * 0.05, 2)).epsilon(1e-5));
  const T phi = flow_parameter(kg_per_s(T(0.1)), kPa(T(100)), kelvin(T(298)), rad_per_s(T(2 * M_PI * 2500)), mm(T(50)), gas);
  CHECK(phi == Approx(0.1 * 287 * 298 / (2500 * 0.05 * 0.05 * 0.05 * 100e3)).epsilon(1e-5));
}

TEST_CASE("the extended ellipse meets its zero-slope and choke lines (3.18)", "[turbo][compressor]") {
  const auto m = test::synthetic_extended_ellipse(3.5);
  const double n = 0.6;
  const auto l = m.lines(n);
  // on the choke line f = 0: the choke flow; below it too
  CHECK(m.corrected_mass_flow_at(n, l.choke_pressure_ratio) == Approx(l.choke_flow).epsilon(1e-14));
  CHECK(m.corrected_mass_flow_at(n, l.choke_pressure_ratio - 0.3) == Approx(l.choke_flow).epsilon(1e-14));
  // on the zero-slope line f = 1: the 0.01 floor of (3.18)
  CHECK(m.corrected_mass_flow_at(n, l.zero_slope_pressure_ratio) ==
        Approx(l.zero_slope_flow + (l.choke_flow - l.zero_slope_flow) * std::pow(0.01, 1 / l.exponent)).epsilon(1e-14));
  // (3.13) is continuous at the kink c5
  CHECK(m.lines(m.c[4] * (1 - 1e-12)).choke_flow == Approx(m.lines(m.c[4] * (1 + 1e-12)).choke_flow).epsilon(1e-9));
  // flow falls as the pressure ratio rises along a speed line
  double previous = INFINITY;
  for (double pi = l.choke_pressure_ratio; pi < l.zero_slope_pressure_ratio; pi += 0.05) {
    const double flow = m.corrected_mass_flow_at(n, pi);
    CHECK(flow <= previous);
    previous = flow;
  }
}

TEST_CASE("the turbine efficiencies from the head per kelvin are (3.33)-(3.34) and (3.37) by hand", "[turbo][turbine]") {
  // head 300 J/(kg K), TSP 500, r_t = 20 mm: BSR = 500 * 0.02 / sqrt(600) = 0.408248290463863
  CHECK(blade_speed_ratio_from_head(300.0, 500.0, units::metres(0.02)) == Approx(0.408248290463863).epsilon(1e-14));
  CHECK(blade_speed_ratio_from_head(0.0, 500.0, units::metres(0.02)) == 0.0);
  // eta_max 0.6, BSR_opt 0.5: 0.6 (1 - ((0.408248 - 0.5) / 0.5)^2) = 0.5797958971132713
  const BsrTurbineEfficiency<double> bsr{0.6, 0.5, units::metres(0.02), 0.05, exhaust<double>()};
  CHECK(bsr.efficiency_at_head(300.0, 500.0, 1e-5) == Approx(0.5797958971132713).epsilon(1e-14));
  // the same from the pressure ratio of that head: (1 - 300 / c_p)^(-gamma / (gamma - 1)) = 3.2608010215112584
  CHECK(bsr.efficiency_at(3.2608010215112584, 500.0) == Approx(0.5797958971132713).epsilon(1e-12));
  // breakpoints TSP 0, 400, 800 with a = 0, 1.4e7, 1.8e7 and b = 0, 12, 4: at TSP 600 halfway,
  // a = 1.6e7, b = 8, so (1.6e7 * 1e-5 + 8) / 300 = 0.56; at TSP 1000 extrapolated, a = 2e7, b = 0
  const LinearEnthalpyTurbineEfficiency<double, 3> le{{0.0, 400.0, 800.0}, {0.0, 1.4e7, 1.8e7}, {0.0, 12.0, 4.0}, 0.05,
                                                      exhaust<double>()};
  CHECK(le.efficiency_at_head(300.0, 600.0, 1e-5) == Approx(0.56).epsilon(1e-14));
  CHECK(le.efficiency_at_head(300.0, 1000.0, 1e-5) == Approx(0.6666666666666667).epsilon(1e-14));
  CHECK(le.efficiency_at(3.2608010215112584, 600.0, 1e-5) == Approx(0.56).epsilon(1e-12));
  // no head: the lowest efficiency
  CHECK(le.efficiency_at_head(0.0, 600.0, 1e-5) == 0.05);
}

TEMPLATE_TEST_CASE("model evaluations are finite and allocation-free for any input", "[turbo][robustness]", float, double) {
  using T = TestType;
  const auto ed = test::synthetic_extended_ellipse(3.5);
  ExtendedEllipseCompressor<T> ext{{}, rad_per_s(T(20000)), T(3.5), kPa(T(100)), kelvin(T(298))};
  for (std::size_t i = 0; i < 15; ++i) ext.c[i] = static_cast<T>(ed.c[i]);
  const BasicEllipseCompressor<T> basic{T(0.25), T(1.6), mm(T(76)), air<T>()};
  const CompressorEfficiency<T> eff{T(0.15), T(2.0), T(0.78), T(0.3), T(8), T(-0.5), T(0.3)};
  const RestrictionTurbine<T> rt{T(-2e-8), T(4e-5), T(1.5e-8), T(2e-5), exhaust<T>()};
  const SquareRootTurbine<T> sq{T(5.2e-5), T(2.1)};
  const BsrTurbineEfficiency<T> bsr{T(0.72), T(0.62), mm(T(22)), T(0.3), exhaust<T>()};
  const LinearEnthalpyTurbineEfficiency<T, 3> le{{T(0), T(400), T(800)}, {T(0), T(1.4e7), T(1.8e7)}, {T(0), T(12), T(4)}, T(0.3), exhaust<T>()};
  const WastegateOrifice<T, 2> wg{{T(3e-4), T(-0.8e-4)}, exhaust<T>()};
  const auto h = test::hostile_values<T>();
  bool ok = true;
  std::size_t counted = 0;
  {
    spool::test::AllocationGuard guard;
    for (T a : h)
      for (T b : h) {
        const T outs[] = {ext.mass_flow(Pa(a), kelvin(b), rad_per_s(a), b).value(),
                          ext.corrected_mass_flow_at(a, b),
                          basic.mass_flow(Pa(b), kelvin(a), rad_per_s(b), a).value(),
                          eff.efficiency_at(a, b),
                          rt.tfp(a, b),
                          sq.tfp(a),
                          bsr.efficiency_at(a, b),
                          le.efficiency_at(a, b, a),
                          wg.mass_flow(ratio(a), Pa(b), kelvin(a), Pa(a)).value()};
        for (T o : outs) ok = ok && std::isfinite(o);
        ok = ok && eff.efficiency_at(a, b) >= T(0.3) && bsr.efficiency_at(a, b) <= T(1) && le.efficiency_at(a, b, b) >= T(0.3);
      }
    counted = guard.allocations();
  }
  CHECK(ok);
  CHECK(counted == 0);
}

TEMPLATE_TEST_CASE("the wastegate passes nothing when closed (3.28) and its split is (3.29)", "[turbo][wastegate]", float,
                   double) {
  using T = TestType;
  const WastegateOrifice<T, 1> wg{{T(4e-4)}, exhaust<T>()};  // (3.30): A = u A_max
  CHECK(wg.mass_flow(ratio(T(0)), kPa(T(200)), kelvin(T(1100)), kPa(T(110))).value() == T(0));
  const T half = wg.mass_flow(ratio(T(0.5)), kPa(T(200)), kelvin(T(1100)), kPa(T(110))).value();
  const T full = wg.mass_flow(ratio(T(1)), kPa(T(200)), kelvin(T(1100)), kPa(T(110))).value();
  CHECK(half == Approx(0.5 * full).epsilon(1e-6));
  // m = p / sqrt(R T) A Psi0: 200e3 / sqrt(290 * 1100) * 4e-4 * Psi0(0.55) for gamma = 1.3
  const double g = 1.3, pr = 0.55;
  const double psi0 = std::sqrt(2 * g / (g - 1) * (std::pow(pr, 2 / g) - std::pow(pr, (g + 1) / g)));
  CHECK(full == Approx(200e3 / std::sqrt(290.0 * 1100.0) * 4e-4 * psi0).epsilon(1e-5));
  CHECK(wastegate_flow_from_split(kg_per_s(T(0.12)), kg_per_s(T(0.09))).value() == Approx(0.03).epsilon(1e-5));
  CHECK(wg.effective_area(ratio(T(1.7))).value() == Approx(4e-4).epsilon(1e-6));  // clamped to open
}

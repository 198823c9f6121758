// The instruction-count cases: every run-time block, float and double, per path class.
// Run through `benchmarks/icount/icount.py run`, which reads the counts. Built with
// SPOOL_STEP_TIMING, it is spool_step_timing: the same cases timed step by step
// (icount/step_timing.hpp).
#include "icount.hpp"

#include "spool/servo/wastegate_servo.hpp"
#include "spool/compensator/empirical_compensator.hpp"
#include "spool/compensator/physical_compensator.hpp"
#include "spool/control/conditional_integrator.hpp"
#include "spool/control/lowpass.hpp"
#include "spool/control/pid.hpp"
#include "spool/control/speed_controller.hpp"
#include "spool/control/state_space.hpp"
#include "spool/detail/limits.hpp"
#include "spool/detect/cusum.hpp"
#include "spool/setpoint/map_setpoint.hpp"
#include "spool/setpoint/physical_setpoint.hpp"
#include "spool/setpoint/zero_slope_setpoint.hpp"
#include "spool/turbo/compressor.hpp"
#include "spool/turbo/turbine.hpp"
#include "spool/turbo/wastegate.hpp"

#include <cmath>
#include <limits>
#include <random>

namespace {

using namespace spool::units;
using spool::icount::count_steps;
using namespace spool;
constexpr std::size_t steps = 100000;

template <class T>
std::vector<T> finite_signal(std::size_t n, double lo, double hi, unsigned seed = 7) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> d(lo, hi);
  std::vector<T> v(n);
  for (auto& x : v) x = static_cast<T>(d(gen));
  return v;
}

template <class T>
std::vector<T> nonfinite_signal(std::size_t n) {
  const T values[] = {std::numeric_limits<T>::quiet_NaN(), std::numeric_limits<T>::infinity(),
                      -std::numeric_limits<T>::infinity()};
  std::vector<T> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = values[i % 3];
  return v;
}

// ---- hand-written raw-scalar versions of the same arithmetic: what the units cost -------

template <class T>
struct HandWrittenLowPass {
  using scalar = T;
  struct input { T u; };
  struct output { T y; };
  T a, y0, y;
  output step(const input& in) noexcept {
    const T next = a * y + (T(1) - a) * in.u;
    if (std::isfinite(next)) y = next;
    return {y};
  }
  void reset() noexcept { y = y0; }
};

template <class T>
struct HandWrittenPid {
  using scalar = T;
  struct input { T r, y; };
  struct output { T u, v; };
  T kp, ki, ad, bd, kb, lo, hi, ilo, ihi;
  bool on_measurement;
  T i, d, dp, vl, ul;
  bool primed;
  output step(const input& in) noexcept {
    if (!std::isfinite(in.r) || !std::isfinite(in.y)) return {ul, vl};
    const T e = in.r - in.y;
    const T din = on_measurement ? -in.y : e;
    const T dprev = primed ? dp : din;
    const T p = kp * e, in_ = i + ki * e, dd = ad * d + bd * (din - dprev), v = p + in_ + dd;
    if (!std::isfinite(v) || !std::isfinite(in_) || !std::isfinite(dd)) {
      dp = din;
      d = T(0);
      primed = true;
      return {ul, vl};
    }
    const T u = spool::detail::clamp(v, lo, hi);
    i = spool::detail::clamp(in_ + kb * (u - v), ilo, ihi);
    d = dd;
    dp = din;
    primed = true;
    vl = v;
    ul = u;
    return {u, v};
  }
  void reset() noexcept { i = d = dp = vl = ul = T(0); primed = false; }
};

// ---- cases --------------------------------------------------------------------------

template <class T>
void lowpass_cases(const std::string& scalar_name) {
  auto filter = spool::design_lowpass<T>(Hz(20.0), ms(1.0)).value();
  const std::string base = "lowpass/" + scalar_name;
  std::vector<typename decltype(filter)::input> tracking, nonfinite;
  for (T x : finite_signal<T>(steps, -1.0, 1.0)) tracking.push_back({ratio(x)});
  for (T x : nonfinite_signal<T>(steps)) nonfinite.push_back({ratio(x)});
  count_steps(base + "/tracking", filter, tracking);
  count_steps(base + "/nonfinite", filter, nonfinite);

  HandWrittenLowPass<T> raw{filter.pole(), T(0), T(0)};
  std::vector<typename HandWrittenLowPass<T>::input> raw_tracking;
  for (T x : finite_signal<T>(steps, -1.0, 1.0)) raw_tracking.push_back({x});
  count_steps(base + "/tracking/hand-written", raw, raw_tracking);
}

template <class T>
void pid_cases(const std::string& scalar_name) {
  // the turbo-speed loop: rad/s in, virtual turbo speed out, within [0, 25000] rad/s
  auto pid = spool::design_pid<T, si::angular_velocity>(
                 {1.2, 0.4, 0.05}, {.sample_time = ms(10.0), .mu = 0.1, .output_min = 0.0, .output_max = 25000.0})
                 .value();
  using In = typename decltype(pid)::input;
  const std::string base = "pid/" + scalar_name;
  std::vector<In> tracking, saturating, nonfinite;
  const auto w = finite_signal<T>(steps, 14000.0, 16000.0);
  for (T x : w) tracking.push_back({rad_per_s(T(15000)), rad_per_s(x)});
  // large errors of alternating sign: both limits and the back-calculation on every step
  for (std::size_t k = 0; k < steps; ++k)
    saturating.push_back({rad_per_s(T(k % 2 ? 25000 : 0)), rad_per_s(w[k] * T(k % 2 ? 0.1 : 1.5))});
  for (T x : nonfinite_signal<T>(steps)) nonfinite.push_back({rad_per_s(x), rad_per_s(T(15000))});
  count_steps(base + "/tracking", pid, tracking);
  count_steps(base + "/saturating", pid, saturating);
  count_steps(base + "/nonfinite", pid, nonfinite);

  const auto& c = pid.coefficients();
  HandWrittenPid<T> raw{c.kp, c.ki, c.ad, c.bd, c.kb, c.u_min, c.u_max, c.i_min, c.i_max, c.derivative_on_measurement,
                        0, 0, 0, 0, 0, false};
  std::vector<typename HandWrittenPid<T>::input> raw_tracking;
  for (T x : w) raw_tracking.push_back({T(15000), x});
  count_steps(base + "/tracking/hand-written", raw, raw_tracking);
}

template <class T>
void conditional_integrator_cases(const std::string& scalar_name) {
  auto ci = spool::design_conditional_integrator<T>({.sample_time = ms(10.0), .integral_gain = 0.05,
                                                     .hold_samples = 5, .output_min = -2000.0, .output_max = 2000.0})
                .value();
  using In = typename decltype(ci)::input;
  const std::string base = "conditional_integrator/" + scalar_name;
  std::vector<In> integrating, blocked, nonfinite;
  const auto p = finite_signal<T>(steps, 145e3, 155e3);
  const auto u = finite_signal<T>(steps, 0.1, 0.9, 11);
  for (std::size_t k = 0; k < steps; ++k) integrating.push_back({Pa(T(150e3)), Pa(p[k]), ratio(u[k])});
  // wastegate closed with too little boost, or open with too much: frozen, then reset
  for (std::size_t k = 0; k < steps; ++k)
    blocked.push_back(k % 2 ? In{Pa(T(150e3)), Pa(T(140e3)), ratio(T(0))} : In{Pa(T(150e3)), Pa(T(160e3)), ratio(T(1))});
  for (T x : nonfinite_signal<T>(steps)) nonfinite.push_back({Pa(T(150e3)), Pa(x), ratio(T(0.5))});
  count_steps(base + "/integrating", ci, integrating);
  count_steps(base + "/blocked", ci, blocked);
  count_steps(base + "/nonfinite", ci, nonfinite);
}

template <class T, int N, int M, int P>
void state_space_cases(const std::string& scalar_name) {
  Eigen::Matrix<T, N, N> F;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) F(i, j) = static_cast<T>(i == j ? 0.9 : 0.01 * (i - j));
  spool::StateSpaceBlock<T, N, M, P> b(F, Eigen::Matrix<T, N, M>::Constant(T(0.1)),
                                       Eigen::Matrix<T, P, N>::Constant(T(0.5)), Eigen::Matrix<T, P, M>::Zero());
  using In = typename decltype(b)::input;
  const std::string base = "state_space_" + std::to_string(N) + "x" + std::to_string(M) + "x" + std::to_string(P) +
                           "/" + scalar_name;
  std::vector<In> tracking, nonfinite;
  const auto u = finite_signal<T>(steps, -1.0, 1.0);
  const auto bad = nonfinite_signal<T>(steps);
  for (std::size_t k = 0; k < steps; ++k) {
    tracking.push_back({Eigen::Matrix<T, M, 1>::Constant(u[k])});
    nonfinite.push_back({Eigen::Matrix<T, M, 1>::Constant(bad[k])});
  }
  count_steps(base + "/tracking", b, tracking);
  count_steps(base + "/nonfinite", b, nonfinite);
}

/// A model evaluation seen as a block, so that the harness counts it like a step.
template <class T, class In, class F>
struct Evaluation {
  using scalar = T;
  using input = In;
  struct output {
    T y;
  };
  F f;
  output step(const input& in) noexcept { return {f(in)}; }
  void reset() noexcept {}
};
template <class T, class In, class F>
Evaluation<T, In, F> evaluation(F f) {
  return {f};
}

template <class T>
struct Operating {  // one operating point of a model: pressure ratio, speed, flow, position...
  T pressure_ratio, speed, flow, position;
};

template <class T>
std::vector<Operating<T>> operating_points(bool hostile) {
  const auto pr = finite_signal<T>(steps, 1.1, 3.5, 1), w = finite_signal<T>(steps, 8000, 22000, 2),
             m = finite_signal<T>(steps, 0.02, 0.3, 3), u = finite_signal<T>(steps, 0.0, 1.0, 4);
  const auto bad = nonfinite_signal<T>(steps);
  std::vector<Operating<T>> v(steps);
  for (std::size_t k = 0; k < steps; ++k)
    v[k] = hostile ? Operating<T>{bad[k], bad[(k + 1) % steps], bad[(k + 2) % steps], bad[k]}
                   : Operating<T>{pr[k], w[k], m[k], u[k]};
  return v;
}

template <class T>
void turbo_cases(const std::string& scalar_name) {
  ExtendedEllipseCompressor<T> ext{{T(0.02), T(0.30), T(1.6), T(0.25), T(0.75), T(1.0), T(0.6), T(2.2), T(0.18), T(1.3),
                                    T(0.7), T(2.0), T(1.5), T(1.0), T(1.5)},
                                   rad_per_s(T(20000)), T(3.5), kPa(T(100)), kelvin(T(298))};
  const BasicEllipseCompressor<T> basic{T(0.4), T(6.1), mm(T(76)), air<T>()};
  const CompressorEfficiency<T> eff{T(0.24), T(2.25), T(0.8), T(0.45), T(8.7), T(-1.4), T(0.47)};
  const RestrictionTurbine<T> rt{T(-5.4e-7), T(2.9e-4), T(7.6e-7), T(8.9e-5), exhaust<T>()};
  const SquareRootTurbine<T> sq{T(2.4e-5), T(2.38)};
  const BsrTurbineEfficiency<T> bsr{T(0.71), T(0.53), mm(T(25)), T(0.3), exhaust<T>()};
  const LinearEnthalpyTurbineEfficiency<T, 8> le{{T(0), T(170), T(217), T(264), T(311), T(358), T(405), T(452)},
                                                 {T(0), T(5.3e6), T(8.2e6), T(9e6), T(1e7), T(1.1e7), T(1.2e7), T(1.3e7)},
                                                 {T(0), T(-41), T(-85), T(-90), T(-95), T(-100), T(-105), T(-110)},
                                                 T(0.3), exhaust<T>()};
  const WastegateOrifice<T, 2> wg{{T(3e-4), T(-0.8e-4)}, exhaust<T>()};
  using O = Operating<T>;
  for (bool hostile : {false, true}) {
    const auto in = operating_points<T>(hostile);
    const std::string path = hostile ? "/nonfinite" : "/normal";
    auto run = [&](const std::string& name, auto f) {
      auto block = evaluation<T, O>(f);
      count_steps(name + "/" + scalar_name + path, block, in);
    };
    run("compressor_extended_ellipse", [ext](const O& o) {
      return ext.mass_flow(kPa(T(100)), kelvin(T(298)), rad_per_s(o.speed), o.pressure_ratio).value();
    });
    run("compressor_basic_ellipse", [basic](const O& o) {
      return basic.mass_flow(kPa(T(100)), kelvin(T(298)), rad_per_s(o.speed), o.pressure_ratio).value();
    });
    run("compressor_efficiency", [eff](const O& o) { return eff.efficiency_at(o.flow, o.pressure_ratio); });
    run("turbine_restriction", [rt](const O& o) { return rt.tfp(o.pressure_ratio, o.speed / T(30)); });
    run("turbine_square_root", [sq](const O& o) { return sq.tfp(o.pressure_ratio); });
    run("turbine_bsr_efficiency", [bsr](const O& o) { return bsr.efficiency_at(o.pressure_ratio, o.speed / T(30)); });
    run("turbine_linear_enthalpy", [le](const O& o) {
      return le.efficiency_at(o.pressure_ratio, o.speed / T(30), o.flow * T(1e-4));
    });
    run("wastegate_orifice", [wg](const O& o) {
      return wg.mass_flow(ratio(o.position), kPa(T(100) + T(60) * o.pressure_ratio), kelvin(T(1100)), kPa(T(105))).value();
    });
  }
}

template <class T, class F1>
void setpoint_case(const std::string& name, F1 f1) {
  std::vector<spool::SetpointInput<T>> normal, hostile;
  const auto p = finite_signal<T>(steps, 110e3, 250e3, 5), m = finite_signal<T>(steps, 0.03, 0.25, 6);
  const auto bad = nonfinite_signal<T>(steps);
  for (std::size_t k = 0; k < steps; ++k) {
    normal.push_back({Pa(p[k]), kg_per_s(m[k]), kPa(T(100)), kelvin(T(298))});
    hostile.push_back({Pa(bad[k]), kg_per_s(m[k]), kPa(T(100)), kelvin(T(298))});
  }
  count_steps(name + "/normal", f1, normal);
  count_steps(name + "/nonfinite", f1, hostile);
}

template <class T>
void setpoint_cases(const std::string& scalar_name) {
  setpoint_case<T>("setpoint_physical/" + scalar_name,
                   spool::PhysicalSetpoint<T>({8.5e-4, 26.0, -1.3e6}, rpm(220000.0)));
  setpoint_case<T>("setpoint_zero_slope/" + scalar_name,
                   spool::ZeroSlopeSetpoint<T>({rpm(200000.0), 4.0, kelvin(298.0), 2.29}, rpm(220000.0)));
  const ExtendedEllipseCompressor<double> ext{{0.02, 0.30, 1.6, 0.25, 0.75, 1.0, 0.6, 2.2, 0.18, 1.3, 0.7, 2.0, 1.5, 1.0, 1.5},
                                              rad_per_s(20000.0), 3.5, kPa(100.0), kelvin(298.0)};
  setpoint_case<T>("setpoint_map_lookup_16x16/" + scalar_name,
                   spool::make_map_setpoint<T, 16, 16>(ext, {1.0, 3.6, 0.0, 0.3}, rpm(220000.0)).value());
}

template <class T>
void cusum_cases(const std::string& scalar_name) {
  auto end_stop = design_cusum<T>({.threshold = 40.0, .drift = 0.1, .residual = CusumResidual::below_threshold,
                                   .signal_threshold = 0.05, .latch = false})
                      .value();
  using In = typename decltype(end_stop)::input;
  std::vector<In> moving_and_resting, nonfinite;
  const auto d = finite_signal<T>(steps, -0.2, 0.2, 8);
  for (T x : d) moving_and_resting.push_back({x});
  for (T x : nonfinite_signal<T>(steps)) nonfinite.push_back({x});
  count_steps("cusum_threshold_test/" + scalar_name + "/tracking", end_stop, moving_and_resting);
  count_steps("cusum_threshold_test/" + scalar_name + "/nonfinite", end_stop, nonfinite);
}

// ---- compensators (4.33)-(4.36), (4.28)-(4.32), and the speed loop through them ----------

inline const EmpiricalCompensatorParameters empirical_compensator{9.0e4, 1500.0, 1.2, 4.0e4, 900.0, kg_per_s(0.03),
                                                                   kg_per_s(0.2)};
inline const PhysicalCompensatorParameters<SquareRootTurbine<double>> physical_compensator{
    kelvin(950.0), 1500.0, 8.0, 1.5e-6, 5.4e-6, 2.0, {2.0e-5, 1.5}, {{4.3e-4}, exhaust<double>()}, rpm(260000.0)};

template <class T, class C>
void compensator_case(const std::string& base, const std::string& scalar_name, const C& comp, std::size_t n) {
  using Op = CompensatorInput<T>;
  struct In {
    T speed, position;
    Op op;
  };
  const auto m = finite_signal<T>(n, 0.04, 0.16, 3), u = finite_signal<T>(n, 0.0, 1.0, 4);
  const auto bad = nonfinite_signal<T>(n);
  std::vector<In> tracking, saturated, nonfinite;
  for (std::size_t k = 0; k < n; ++k) {
    const Op op{kg_per_s(m[k]), kg_per_s(m[k] / T(14.7)), Pa(T(1e5)), kelvin(T(298))};
    const auto r = comp.range(op);
    tracking.push_back({comp.speed(ratio(u[k]), op).value(), u[k], op});
    saturated.push_back({k % 2 ? T(1.5) * r.closed.value() : T(0.5) * r.open.value(), u[k], op});
    nonfinite.push_back({bad[k], bad[(k + 1) % n], Op{kg_per_s(bad[(k + 2) % n]), kg_per_s(T(0)), Pa(T(1e5)), kelvin(T(298))}});
  }
  auto inverse = evaluation<T, In>([comp](const In& in) { return comp.inverse(rad_per_s(in.speed), in.op).position.value(); });
  auto forward = evaluation<T, In>([comp](const In& in) { return comp.speed(ratio(in.position), in.op).value(); });
  count_steps(base + "_inverse/" + scalar_name + "/tracking", inverse, tracking);
  count_steps(base + "_inverse/" + scalar_name + "/saturated", inverse, saturated);
  count_steps(base + "_inverse/" + scalar_name + "/nonfinite", inverse, nonfinite);
  count_steps(base + "_forward/" + scalar_name + "/normal", forward, tracking);
  count_steps(base + "_forward/" + scalar_name + "/nonfinite", forward, nonfinite);

  // the speed loop: PI on 1/(0.25 s + 1) at 10 ms, through this compensator
  const PidParameters pi{2.5, 0.25, 0.0};
  const PidOptions pi_options{seconds(0.01), 0.1, 0.0, 30000.0, false, 1.0};
  auto ctrl = design_speed_controller(pi, pi_options, comp).value();
  using CIn = typename decltype(ctrl)::input;
  std::vector<CIn> c_tracking, c_saturated, c_nonfinite;
  for (std::size_t k = 0; k < n; ++k) {
    const auto& t = tracking[k];
    c_tracking.push_back({rad_per_s(t.speed), rad_per_s(t.speed * T(0.999)), t.op});
    c_saturated.push_back({rad_per_s(saturated[k].speed), rad_per_s(tracking[k].speed), t.op});
    c_nonfinite.push_back({rad_per_s(bad[k]), rad_per_s(bad[(k + 1) % n]), nonfinite[k].op});
  }
  const std::string loop = "speed_controller_" + base.substr(base.find('_') + 1) + "/" + scalar_name;
  count_steps(loop + "/tracking", ctrl, c_tracking);
  count_steps(loop + "/saturated", ctrl, c_saturated);
  count_steps(loop + "/nonfinite", ctrl, c_nonfinite);
  // the same loop with the reference fed forward (the boost controller's structure)
  auto ff = design_speed_controller<SpeedLoopStructure::reference_feedforward>(pi, pi_options, comp).value();
  const std::string ff_loop = "speed_controller_" + base.substr(base.find('_') + 1) + "_feedforward/" + scalar_name;
  using FIn = typename decltype(ff)::input;
  auto as_ff = [](const std::vector<CIn>& v) {
    std::vector<FIn> w;
    for (const auto& i : v) w.push_back({i.reference, i.measurement, i.operating_point});
    return w;
  };
  count_steps(ff_loop + "/tracking", ff, as_ff(c_tracking));
  count_steps(ff_loop + "/saturated", ff, as_ff(c_saturated));
  count_steps(ff_loop + "/nonfinite", ff, as_ff(c_nonfinite));
}

template <class T>
void compensator_cases(const std::string& scalar_name) {
  compensator_case<T>("compensator_empirical", scalar_name, design_empirical_compensator<T>(empirical_compensator).value(),
                      steps);
  compensator_case<T>("compensator_physical", scalar_name, design_physical_compensator<T>(physical_compensator).value(),
                      steps / 50);  // the bisection of f_turb costs ~40k instructions: fewer steps keep CI short
}

// ---- the electric wastegate servo (section 4.5) -------------------------------------------

/// The servo with its end stops known: reset() (which the harness calls first) skips the search.
template <class T>
struct RunningServo {
  using scalar = T;
  using input = typename WastegateServo<T>::input;
  using output = typename WastegateServo<T>::output;
  WastegateServo<T> servo;
  output step(const input& in) noexcept { return servo.step(in); }
  void reset() noexcept { servo.reset(T(0.12), T(0.84)); }
};

template <class T>
void servo_cases(const std::string& scalar_name) {
  const auto base = design_wastegate_servo<T>({16.0, ms(20.0), ms(2.0)}, {}).value();
  using In = typename WastegateServo<T>::input;
  const auto r = finite_signal<T>(steps, 0.05, 0.95, 3), y = finite_signal<T>(steps, 0.12, 0.84, 4);
  const auto bad = nonfinite_signal<T>(steps);
  std::vector<In> tracking, saturating, closed, search, nonfinite;
  for (std::size_t k = 0; k < steps; ++k) {
    // tracking: the set point moves slowly and the reading is near it (sensor units 0.12..0.84)
    const T rk = T(0.5) + T(0.3) * std::sin(T(1e-3) * static_cast<T>(k));
    tracking.push_back({ratio(rk), T(0.12) + T(0.72) * (rk + T(0.002) * (y[k] - T(0.48)))});
    saturating.push_back({ratio(r[k]), y[k]});                       // jumps: limits and soft landing
    closed.push_back({ratio(T(0)), T(0.12) + T(0.0005) * (y[k] - T(0.48))});  // sealing at the closed stop
    if (k < 7000)  // a valve still moving when the search gives up at 8 s: the sweeps themselves
      search.push_back({ratio(r[k]), T(0.12) + T(0.72) * static_cast<T>(k % 2000) / T(2000)});
    nonfinite.push_back({ratio(bad[k]), bad[(k + 1) % steps]});
  }
  RunningServo<T> running{base};
  count_steps("wastegate_servo/" + scalar_name + "/tracking", running, tracking);
  count_steps("wastegate_servo/" + scalar_name + "/saturating", running, saturating);
  count_steps("wastegate_servo/" + scalar_name + "/sealing", running, closed);
  count_steps("wastegate_servo/" + scalar_name + "/nonfinite", running, nonfinite);
  auto searching = base;
  count_steps("wastegate_servo/" + scalar_name + "/searching", searching, search);
}

template <class T>
void all_cases(const std::string& scalar_name) {
  servo_cases<T>(scalar_name);
  compensator_cases<T>(scalar_name);
  cusum_cases<T>(scalar_name);
  turbo_cases<T>(scalar_name);
  setpoint_cases<T>(scalar_name);
  lowpass_cases<T>(scalar_name);
  pid_cases<T>(scalar_name);
  conditional_integrator_cases<T>(scalar_name);
  state_space_cases<T, 2, 1, 1>(scalar_name);
  state_space_cases<T, 4, 2, 2>(scalar_name);
}

}  // namespace

void engine_cases();  // engine_case.cpp: its own translation unit, so that the engine model's
                      // instantiations do not change what the compiler inlines in the cases here
void closed_loop_cases();  // closed_loop_case.cpp: the same, for the closed-loop engine experiment
void boost_controller_cases();  // boost_controller_case.cpp: the composed controller
void supervised_cases();  // supervised_case.cpp: the composed controller with its supervisor

#if defined(SPOOL_STEP_TIMING)
int main(int argc, char** argv) {
  namespace timing = spool::icount::timing;
  if (!timing::parse_options(argc, argv)) return 2;
  timing::print_header();
#else
int main() {
#endif
  all_cases<float>("float");
  all_cases<double>("double");
  engine_cases();
  closed_loop_cases();
  boost_controller_cases();
  supervised_cases();
#if defined(SPOOL_STEP_TIMING)
  if (!timing::finish()) return 1;
#endif
  return 0;
}

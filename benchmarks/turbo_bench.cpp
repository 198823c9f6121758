// Google Benchmark of the run-time model evaluations and the turbo-speed set points, float
// and double. Wall time, for information.
#include "bench_common.hpp"

#include "spool/setpoint/map_setpoint.hpp"
#include "spool/setpoint/physical_setpoint.hpp"
#include "spool/setpoint/zero_slope_setpoint.hpp"
#include "spool/turbo/compressor.hpp"
#include "spool/turbo/turbine.hpp"
#include "spool/turbo/wastegate.hpp"

#include <random>
#include <vector>

namespace {

using namespace spool;
using namespace spool::units;

using spool::bench::values;

template <class T>
void BM_ExtendedEllipse(benchmark::State& state) {
  const ExtendedEllipseCompressor<T> m{{T(0.02), T(0.30), T(1.6), T(0.25), T(0.75), T(1.0), T(0.6), T(2.2), T(0.18),
                                        T(1.3), T(0.7), T(2.0), T(1.5), T(1.0), T(1.5)},
                                       rad_per_s(T(20000)), T(3.5), kPa(T(100)), kelvin(T(298))};
  const auto pi = values<T>(1.1, 3.4, 1), w = values<T>(6000, 20000, 2);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 1023;
    benchmark::DoNotOptimize(m.mass_flow(kPa(T(100)), kelvin(T(298)), rad_per_s(w[k]), pi[k]));
  }
}

template <class T>
void BM_RestrictionTurbine(benchmark::State& state) {
  const RestrictionTurbine<T> m{T(-5.4e-7), T(2.9e-4), T(7.6e-7), T(8.9e-5), exhaust<T>()};
  const auto pi = values<T>(1.1, 3.4, 1), s = values<T>(150, 450, 2);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 1023;
    benchmark::DoNotOptimize(m.tfp(pi[k], s[k]));
  }
}

template <class T>
void BM_Wastegate(benchmark::State& state) {
  const WastegateOrifice<T, 2> wg{{T(3e-4), T(-0.8e-4)}, exhaust<T>()};
  const auto u = values<T>(0, 1, 1), p = values<T>(150e3, 250e3, 2);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 1023;
    benchmark::DoNotOptimize(wg.mass_flow(ratio(u[k]), Pa(p[k]), kelvin(T(1100)), kPa(T(105))));
  }
}

template <class T, class F1>
void run_setpoint(benchmark::State& state, F1 f1) {
  const auto p = values<T>(110e3, 250e3, 1), m = values<T>(0.03, 0.25, 2);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 1023;
    benchmark::DoNotOptimize(f1.step({Pa(p[k]), kg_per_s(m[k]), kPa(T(100)), kelvin(T(298))}));
    benchmark::ClobberMemory();
  }
}

template <class T>
void BM_PhysicalSetpoint(benchmark::State& state) {
  run_setpoint<T>(state, PhysicalSetpoint<T>({8.5e-4, 26.0, -1.3e6}, rpm(220000.0)));
}
template <class T>
void BM_ZeroSlopeSetpoint(benchmark::State& state) {
  run_setpoint<T>(state, ZeroSlopeSetpoint<T>({rpm(200000.0), 4.0, kelvin(298.0), 2.29}, rpm(220000.0)));
}
template <class T>
void BM_MapSetpoint(benchmark::State& state) {
  const ExtendedEllipseCompressor<double> ext{{0.02, 0.30, 1.6, 0.25, 0.75, 1.0, 0.6, 2.2, 0.18, 1.3, 0.7, 2.0, 1.5, 1.0, 1.5},
                                              rad_per_s(20000.0), 3.5, kPa(100.0), kelvin(298.0)};
  run_setpoint<T>(state, make_map_setpoint<T, 16, 16>(ext, {1.0, 3.6, 0.0, 0.3}, rpm(220000.0)).value());
}

}  // namespace

SPOOL_BENCHMARK(BM_ExtendedEllipse<float>)->Name("compressor_extended_ellipse/float");
SPOOL_BENCHMARK(BM_ExtendedEllipse<double>)->Name("compressor_extended_ellipse/double");
SPOOL_BENCHMARK(BM_RestrictionTurbine<float>)->Name("turbine_restriction/float");
SPOOL_BENCHMARK(BM_RestrictionTurbine<double>)->Name("turbine_restriction/double");
SPOOL_BENCHMARK(BM_Wastegate<float>)->Name("wastegate_orifice/float");
SPOOL_BENCHMARK(BM_Wastegate<double>)->Name("wastegate_orifice/double");
SPOOL_BENCHMARK(BM_PhysicalSetpoint<float>)->Name("setpoint_physical/float");
SPOOL_BENCHMARK(BM_PhysicalSetpoint<double>)->Name("setpoint_physical/double");
SPOOL_BENCHMARK(BM_ZeroSlopeSetpoint<float>)->Name("setpoint_zero_slope/float");
SPOOL_BENCHMARK(BM_ZeroSlopeSetpoint<double>)->Name("setpoint_zero_slope/double");
SPOOL_BENCHMARK(BM_MapSetpoint<float>)->Name("setpoint_map_lookup_16x16/float");
SPOOL_BENCHMARK(BM_MapSetpoint<double>)->Name("setpoint_map_lookup_16x16/double");

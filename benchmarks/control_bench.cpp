// Google Benchmark of the control blocks' step() and the CUSUM detector's, float and double. Wall
// time, for information.
#include "bench_common.hpp"

#include "spool/control/conditional_integrator.hpp"
#include "spool/control/lowpass.hpp"
#include "spool/control/pid.hpp"
#include "spool/control/state_space.hpp"
#include "spool/detect/cusum.hpp"

#include <vector>

namespace {

using namespace spool::units;
using spool::bench::values;

template <class T>
void BM_LowPass(benchmark::State& state) {
  auto filter = spool::design_lowpass<T>(Hz(20.0), ms(1.0)).value();
  const auto u = values<T>(-1, 1, 3);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(filter.step({ratio(u[i++ & 1023])}));
    benchmark::ClobberMemory();
  }
}

template <class T>
void BM_Pid(benchmark::State& state) {
  auto pid = spool::design_pid<T, si::angular_velocity>(
                 {1.2, 0.4, 0.05}, {.sample_time = ms(10.0), .output_min = 0.0, .output_max = 25000.0})
                 .value();
  const auto w = values<T>(10000, 20000, 3);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(pid.step({rad_per_s(T(15000)), rad_per_s(w[i++ & 1023])}));
    benchmark::ClobberMemory();
  }
}

template <class T>
void BM_ConditionalIntegrator(benchmark::State& state) {
  auto ci = spool::design_conditional_integrator<T>({.sample_time = ms(10.0), .integral_gain = 0.05,
                                                     .output_min = -2000.0, .output_max = 2000.0})
                .value();
  const auto p = values<T>(140e3, 160e3, 3);
  const auto u = values<T>(0, 1, 3);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 1023;
    benchmark::DoNotOptimize(ci.step({Pa(T(150e3)), Pa(p[k]), ratio(u[k])}));
    benchmark::ClobberMemory();
  }
}

template <class T, int N, int M, int P>
void BM_StateSpace(benchmark::State& state) {
  Eigen::Matrix<T, N, N> F = Eigen::Matrix<T, N, N>::Identity() * T(0.9);
  spool::StateSpaceBlock<T, N, M, P> b(F, Eigen::Matrix<T, N, M>::Ones(), Eigen::Matrix<T, P, N>::Ones(),
                                       Eigen::Matrix<T, P, M>::Zero());
  const auto u = values<T>(-1, 1, 3);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(b.step({Eigen::Matrix<T, M, 1>::Constant(u[i++ & 1023])}));
    benchmark::ClobberMemory();
  }
}

// the end-stop search's test: is the signal at rest? (the instruction counts' case)
template <class T>
void BM_Cusum(benchmark::State& state) {
  auto cusum = spool::design_cusum<T>({.threshold = 40.0, .drift = 0.1, .residual = spool::CusumResidual::below_threshold,
                                       .signal_threshold = 0.05, .latch = false})
                   .value();
  const auto d = values<T>(-0.2, 0.2, 3);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(cusum.step({d[i++ & 1023]}));
    benchmark::ClobberMemory();
  }
}

}  // namespace

SPOOL_BENCHMARK(BM_Cusum<float>)->Name("cusum_threshold_test/float");
SPOOL_BENCHMARK(BM_Cusum<double>)->Name("cusum_threshold_test/double");
SPOOL_BENCHMARK(BM_LowPass<float>)->Name("lowpass/float");
SPOOL_BENCHMARK(BM_LowPass<double>)->Name("lowpass/double");
SPOOL_BENCHMARK(BM_Pid<float>)->Name("pid/float");
SPOOL_BENCHMARK(BM_Pid<double>)->Name("pid/double");
SPOOL_BENCHMARK(BM_ConditionalIntegrator<float>)->Name("conditional_integrator/float");
SPOOL_BENCHMARK(BM_ConditionalIntegrator<double>)->Name("conditional_integrator/double");
SPOOL_BENCHMARK(BM_StateSpace<float, 2, 1, 1>)->Name("state_space_2x1x1/float");
SPOOL_BENCHMARK(BM_StateSpace<double, 2, 1, 1>)->Name("state_space_2x1x1/double");
SPOOL_BENCHMARK(BM_StateSpace<float, 4, 2, 2>)->Name("state_space_4x2x2/float");
SPOOL_BENCHMARK(BM_StateSpace<double, 4, 2, 2>)->Name("state_space_4x2x2/double");

// Google Benchmark of the electric wastegate servo's step (section 4.5), float and double,
// with its end stops known, and of its start-up end-stop search alone. Wall time, for
// information; the gated figures are the instruction counts (benchmarks/icount).
#include "bench_common.hpp"

#include "spool/servo/wastegate_servo.hpp"

namespace {

using namespace spool;
using namespace spool::units;
using spool::bench::values;

template <class T>
void BM_WastegateServo(benchmark::State& state) {
  auto servo = design_wastegate_servo<T>({16.0, ms(20.0), ms(2.0)}, {}).value();
  servo.reset(T(0.12), T(0.84));
  const auto r = values<T>(0.05, 0.95, 1), y = values<T>(0.12, 0.84, 2);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 1023;
    benchmark::DoNotOptimize(servo.step({ratio(r[k]), y[k]}));
    benchmark::ClobberMemory();
  }
}

// the search sweeping a valve that moves (its CUSUM never confirms a stop), restarted every
// 4 096 steps so that it stays within its sweep and before its timeout
template <class T>
void BM_EndStopSearch(benchmark::State& state) {
  auto search = design_end_stop_search<T>({}).value();
  const auto y = values<T>(0.12, 0.84, 3);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++;
    if ((k & 4095) == 0) search.reset();
    benchmark::DoNotOptimize(search.step(y[k & 1023]));
    benchmark::ClobberMemory();
  }
}

}  // namespace

SPOOL_BENCHMARK(BM_EndStopSearch<float>)->Name("end_stop_search/float");
SPOOL_BENCHMARK(BM_EndStopSearch<double>)->Name("end_stop_search/double");
SPOOL_BENCHMARK(BM_WastegateServo<float>)->Name("wastegate_servo/float");
SPOOL_BENCHMARK(BM_WastegateServo<double>)->Name("wastegate_servo/double");

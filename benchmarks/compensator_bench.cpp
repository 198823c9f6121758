// Google Benchmark of the compensators f_turb, f_turb^-1 (section 4.4) and the speed loop
// through them, float and double. Wall time, for information; the gated figures are the
// instruction counts (benchmarks/icount).
#include "bench_common.hpp"

#include "spool/compensator/empirical_compensator.hpp"
#include "spool/compensator/physical_compensator.hpp"
#include "spool/control/speed_controller.hpp"

#include <random>
#include <type_traits>
#include <vector>

namespace {

using namespace spool;
using namespace spool::units;

const EmpiricalCompensatorParameters empirical{9.0e4, 1500.0, 1.2, 4.0e4, 900.0, kg_per_s(0.03), kg_per_s(0.2)};
const PhysicalCompensatorParameters<SquareRootTurbine<double>> physical{
    kelvin(950.0), 1500.0, 8.0, 1.5e-6, 5.4e-6, 2.0, {2.0e-5, 1.5}, {{4.3e-4}, exhaust<double>()}, rpm(260000.0)};

using spool::bench::values;

template <class C>
C make() {
  using T = typename C::scalar;
  if constexpr (std::is_same_v<C, EmpiricalCompensator<T>>)
    return design_empirical_compensator<T>(empirical).value();
  else
    return design_physical_compensator<T>(physical).value();
}

template <class C>
void BM_Inverse(benchmark::State& state) {
  using T = typename C::scalar;
  const C comp = make<C>();
  const auto m = values<T>(0.04, 0.16, 1), u = values<T>(0, 1, 2);
  std::vector<CompensatorInput<T>> op;
  std::vector<T> w;
  for (std::size_t k = 0; k < 1024; ++k) {
    op.push_back({kg_per_s(m[k]), kg_per_s(m[k] / T(14.7)), Pa(T(1e5)), kelvin(T(298))});
    w.push_back(comp.speed(ratio(u[k]), op.back()).value());
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 1023;
    benchmark::DoNotOptimize(comp.inverse(rad_per_s(w[k]), op[k]));
  }
}

template <class C>
void BM_Forward(benchmark::State& state) {
  using T = typename C::scalar;
  const C comp = make<C>();
  const auto m = values<T>(0.04, 0.16, 1), u = values<T>(0, 1, 2);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 1023;
    benchmark::DoNotOptimize(comp.speed(ratio(u[k]), {kg_per_s(m[k]), kg_per_s(m[k] / T(14.7)), Pa(T(1e5)), kelvin(T(298))}));
  }
}

template <class C, SpeedLoopStructure S = SpeedLoopStructure::feedback>
void BM_SpeedController(benchmark::State& state) {
  using T = typename C::scalar;
  auto ctrl = design_speed_controller<S>(PidParameters{2.5, 0.25, 0.0}, PidOptions{seconds(0.01), 0.1, 0.0, 30000.0, false, 1.0},
                                         make<C>())
                  .value();
  const auto r = values<T>(9000, 14000, 1), y = values<T>(9000, 14000, 2);
  const CompensatorInput<T> op{kg_per_s(T(0.1)), kg_per_s(T(0.0068)), Pa(T(1e5)), kelvin(T(298))};
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 1023;
    benchmark::DoNotOptimize(ctrl.step({rad_per_s(r[k]), rad_per_s(y[k]), op}));
    benchmark::ClobberMemory();
  }
}

}  // namespace

SPOOL_BENCHMARK(BM_Inverse<EmpiricalCompensator<float>>)->Name("compensator_empirical_inverse/float");
SPOOL_BENCHMARK(BM_Inverse<EmpiricalCompensator<double>>)->Name("compensator_empirical_inverse/double");
SPOOL_BENCHMARK(BM_Forward<EmpiricalCompensator<float>>)->Name("compensator_empirical_forward/float");
SPOOL_BENCHMARK(BM_Forward<EmpiricalCompensator<double>>)->Name("compensator_empirical_forward/double");
SPOOL_BENCHMARK(BM_Inverse<PhysicalCompensator<float>>)->Name("compensator_physical_inverse/float");
SPOOL_BENCHMARK(BM_Inverse<PhysicalCompensator<double>>)->Name("compensator_physical_inverse/double");
SPOOL_BENCHMARK(BM_Forward<PhysicalCompensator<float>>)->Name("compensator_physical_forward/float");
SPOOL_BENCHMARK(BM_Forward<PhysicalCompensator<double>>)->Name("compensator_physical_forward/double");
SPOOL_BENCHMARK(BM_SpeedController<EmpiricalCompensator<float>>)->Name("speed_controller_empirical/float");
SPOOL_BENCHMARK(BM_SpeedController<EmpiricalCompensator<double>>)->Name("speed_controller_empirical/double");
SPOOL_BENCHMARK(BM_SpeedController<PhysicalCompensator<float>>)->Name("speed_controller_physical/float");
SPOOL_BENCHMARK(BM_SpeedController<PhysicalCompensator<double>>)->Name("speed_controller_physical/double");
// the boost controller's structure: the reference fed forward through f_turb^-1 (compensators.md)
SPOOL_BENCHMARK(BM_SpeedController<EmpiricalCompensator<float>, SpeedLoopStructure::reference_feedforward>)
    ->Name("speed_controller_empirical_feedforward/float");
SPOOL_BENCHMARK(BM_SpeedController<EmpiricalCompensator<double>, SpeedLoopStructure::reference_feedforward>)
    ->Name("speed_controller_empirical_feedforward/double");
SPOOL_BENCHMARK(BM_SpeedController<PhysicalCompensator<float>, SpeedLoopStructure::reference_feedforward>)
    ->Name("speed_controller_physical_feedforward/float");
SPOOL_BENCHMARK(BM_SpeedController<PhysicalCompensator<double>, SpeedLoopStructure::reference_feedforward>)
    ->Name("speed_controller_physical_feedforward/double");

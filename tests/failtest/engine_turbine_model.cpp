// ok: the engine over a restriction turbine. ko: over a turbine model without a TFP.
#include "spool/plant/engine/mean_value_engine.hpp"

#ifndef SPOOL_FAILTEST_KO
using Turbine = spool::RestrictionTurbine<double>;
#else
struct Turbine {
  double k0, k1;  // the coefficients, but no tfp(Pi_t, TSP)
};
#endif

using Engine = spool::plant::BasicMeanValueEngine<spool::BasicEllipseCompressor<double>, Turbine>;

double turbo_derivative(const Engine& engine, const spool::plant::EngineState& x, const spool::plant::EngineInput& u) {
  return engine.derivative(x, u)[spool::plant::w_tc];
}

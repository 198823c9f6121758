// The compensators the tests share: an empirical one with engine-like numbers, and the
// physical one with the parameters of the synthetic engine of
// tests/reference/generate_compensator_data.py.
#pragma once

#include "spool/compensator/empirical_compensator.hpp"
#include "spool/compensator/physical_compensator.hpp"

#include "reference/compensator_reference.hpp"

namespace spool::test {

/// (4.35): N_t in rad/s, air flow in kg/s.
inline const EmpiricalCompensatorParameters empirical_compensator{9.0e4,           1500.0, 1.2, 4.0e4, 900.0,
                                                                   units::kg_per_s(0.03), units::kg_per_s(0.2)};

inline PhysicalCompensatorParameters<SquareRootTurbine<double>> physical_compensator() {
  namespace ref = spool::reference;
  return {units::kelvin(ref::compensator_t0),
          ref::compensator_k_t,
          ref::compensator_h_a,
          ref::compensator_c_exh,
          ref::compensator_c_pi,
          ref::compensator_k_pi,
          {ref::compensator_k0, ref::compensator_k1},
          {{ref::compensator_a_max}, exhaust<double>()},
          units::rpm(260000.0)};
}

}  // namespace spool::test

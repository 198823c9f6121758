// l0 of (4.54) for x' = -x + u, y = x under u = -x + l0 r (l0 = 2: the closed loop
// x' = -2 x + l0 r has unit static gain), computed in main's unit and in gain.cpp. Both units
// include every spool header and both instantiate reference_gain(): the program must still
// link (no header defines a non-inline function, and the templates' instances merge).
#pragma once

#include <spool/spool.hpp>

inline double reference_gain_of_first_order() {
  const Eigen::MatrixXd one = Eigen::MatrixXd::Ones(1, 1);
  auto l0 = spool::reference_gain(-one, one, one, one);
  return l0 ? (*l0)(0, 0) : 0.0;
}

/// The same, compiled in gain.cpp.
double reference_gain_in_other_unit();
